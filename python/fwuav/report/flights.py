"""Figs. 2 and 7 from steps.csv: the 3D orbits of up to six UAVs over one episode, and the
mean orbit radius and height against t per strategy."""

from typing import Any

import numpy as np

from fwuav.report.columns import STEPS_COLS, TRANSIT_COLS, read_csv
from fwuav.report.layout import Layout
from fwuav.strategies import (
    BASELINE,
    ENERGY_SAVING,
    HOVER,
    LEARNED,
    ORACLE,
    RANDOM_WALK,
    is_learner,
    learners,
    order_strategies,
)

ORBIT_U = 6  # Fig. 2 shows 6 UAVs

Tracks = dict[int, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
# Fig. 2 preference after ddqn: these first, then unknown names, the hovering quadcopter last.
_ORBIT_NEXT = [BASELINE, ENERGY_SAVING, RANDOM_WALK, ORACLE]


def _orbit_preference(strategies: list[str]) -> list[str]:
    first = [LEARNED] + [s for s in learners(strategies) if s != LEARNED]
    return (
        first
        + [s for s in _ORBIT_NEXT if s in strategies]
        + [s for s in strategies if s not in first + [HOVER] + _ORBIT_NEXT]
        + ([HOVER] if HOVER in strategies else [])
    )


def load_orbits(layout: Layout) -> tuple[Tracks | None, dict[str, Any] | None]:
    """(tracks, info) for Fig. 2: tracks {uav: (t, x, y, h)} of the first episode of up to 6
    UAVs, from DIR's steps.csv or the fleet folders' (U = 6 first); ddqn preferred, then the
    other learners."""
    files: list[tuple[int | None, str]] = []
    if "steps.csv" in layout.top:
        files.append((None, layout.top["steps.csv"]))
    files += layout.leaves_with("steps.csv", ORBIT_U)
    files += [x for x in layout.leaves_with("steps.csv") if x[0] != ORBIT_U]
    if not files:
        return None, None
    fallback = None
    for u, p in files:
        first_ep: dict[str, str] = {}

        def keep(rec: dict[str, str], first_ep: dict[str, str] = first_ep) -> bool:
            s = rec["strategy"]
            e = rec["episode"]
            if s not in first_ep:
                first_ep[s] = e
            return first_ep[s] == e

        t = read_csv(p, STEPS_COLS, keep=keep)
        if len(t["t"]) == 0:
            continue
        for s in _orbit_preference(order_strategies(first_ep)):
            m = t["strategy"] == s
            if not m.any():
                continue
            uavs = sorted(set(t["uav"][m].astype(int).tolist()))[:ORBIT_U]
            tracks = {}
            for i in uavs:
                mi = m & (t["uav"] == i)
                o = np.argsort(t["t"][mi], kind="stable")
                tracks[i] = tuple(t[c][mi][o] for c in ("t", "x_m", "y_m", "height_m"))
            info: dict[str, Any] = dict(
                path=p,
                strategy=s,
                episode=first_ep[s],
                uavs=u,
                total_uavs=len(set(t["uav"][m].astype(int).tolist())),
            )
            if s == LEARNED:
                return tracks, info
            # Another learner's orbits before any heuristic's.
            if fallback is None or (is_learner(s) and not is_learner(fallback[1]["strategy"])):
                fallback = (tracks, info)
            break
    return fallback if fallback else (None, None)


class Transit:
    """Mean radius and height against t per strategy, over every UAV and logged episode."""

    def __init__(
        self,
        series: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
        uavs: int | None,
        episodes: int,
        path: str,
    ) -> None:
        self.series = series  # strategy -> (t, mean radius_m, mean height_m)
        self.strategies = order_strategies(series)
        self.uavs = uavs
        self.episodes = episodes  # logged episodes of the first strategy
        self.path = path


def load_transit(layout: Layout) -> Transit | None:
    """Fig. 7's data from DIR's steps.csv, else the fleet folders' (U = 6 first): the steps.csv
    files of one fleet size (a sweep's learners each log their own: uNN/steps.csv,
    uNN/ddqn-improved/steps.csv), each strategy from the first file that has it, for the first
    fleet size with rows of a learner. The hovering quadcopter is left out (it has no orbit).
    None if there is no such file."""
    groups: list[tuple[int | None, list[str]]] = []
    if "steps.csv" in layout.top:
        groups.append((None, [layout.top["steps.csv"]]))
    sizes = [ORBIT_U] + sorted(u for u in layout.fleets if u != ORBIT_U)
    for size in sizes:
        files = [p for _, p in layout.leaves_with("steps.csv", size)]
        if files:
            groups.append((size, files))
    for u, files in groups:
        series: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        episodes: dict[str, int] = {}
        uav_ids = set()
        for p in files:
            t = read_csv(p, TRANSIT_COLS)
            for s in order_strategies(t["strategy"].tolist()):
                if s == HOVER or s in series:
                    continue
                m = t["strategy"] == s
                steps, slot = np.unique(t["t"][m], return_inverse=True)
                count = np.bincount(slot)
                radius = np.bincount(slot, weights=t["radius_m"][m]) / count
                height = np.bincount(slot, weights=t["height_m"][m]) / count
                series[s] = (steps, radius, height)
                episodes[s] = len(set(t["episode"][m].tolist()))
                uav_ids.update(t["uav"][m].astype(int).tolist())
        if not any(is_learner(s) for s in series):
            continue
        names = order_strategies(series)
        return Transit(
            {s: series[s] for s in names},
            u if u is not None else len(uav_ids),
            episodes[names[0]],
            ", ".join(files),
        )
    return None

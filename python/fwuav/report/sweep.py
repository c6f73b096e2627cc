"""Figs. 4-6 and the sweep table: mean and 95 % CI per fleet size and strategy, from sweep.csv
or aggregated from episodes.csv files, and the learners' ratios to the oracles per trial."""

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from fwuav.report.columns import EP_COLS, METRICS, SWEEP_COLS, read_csv
from fwuav.report.layout import Layout
from fwuav.report.trials import TrialTable, check_trials, oracle_ratios
from fwuav.stats import MeanCi, finite_mean_ci95
from fwuav.strategies import ORACLES, learners, order_strategies

NO_STATS = MeanCi(math.nan, math.nan, 0)


class SweepStats:
    """stats[(U, strategy)][metric] = MeanCi(mean, ci95, n) per fleet size and strategy."""

    def __init__(self) -> None:
        self.stats: dict[tuple[int, str], dict[str, MeanCi]] = {}
        self.source: str | None = None
        # Strategies absent from sweep.csv, aggregated from the episodes.csv files holding
        # them (a Python learner's evaluation below the sweep): {strategy: [files]}.
        self.extra: dict[str, list[str]] = {}
        # oracle_ratio[reference][learner][U] = MeanCi of EE_learner / EE_reference over the
        # trials that have both, for each oracle strategy and learner in the data (from the
        # episodes.csv files; empty without them).
        self.oracle_ratio: dict[str, dict[str, dict[int, MeanCi]]] = {}
        # The rows of every episodes.csv file, each on its trial, for the claims' paired
        # comparisons (fwuav.report.verdicts); None without episodes.csv files.
        self.trials: TrialTable | None = None

    def fleets(self) -> list[int]:
        return sorted({u for u, _ in self.stats})

    def strategies(self) -> list[str]:
        return order_strategies([s for _, s in self.stats])

    def get(self, u: int, s: str, metric: str) -> MeanCi:
        return self.stats.get((u, s), {}).get(metric, NO_STATS)

    def mean(self, u: int, s: str, metric: str = "norm_ee") -> float:
        return self.get(u, s, metric)[0]

    def has(self, s: str) -> bool:
        return any(k[1] == s for k in self.stats)

    def learners(self) -> list[str]:
        """The learners in the data, the paper's ddqn first."""
        return learners(s for _, s in self.stats)


def _aggregate(files: Sequence[str], keep: Any = None) -> dict[tuple[int, str], dict[str, MeanCi]]:
    """{(U, strategy): {metric: MeanCi}} pooled over the episodes.csv `files` (only the
    strategies `keep(strategy)` accepts, if given)."""
    pooled: dict[tuple[int, str], dict[str, list[float]]] = {}
    for p in files:
        t = read_csv(p, EP_COLS)
        for i in range(len(t["uavs"])):
            if not np.isfinite(t["uavs"][i]):
                continue
            if keep is not None and not keep(t["strategy"][i]):
                continue
            key = (int(t["uavs"][i]), t["strategy"][i])
            d = pooled.setdefault(key, {m: [] for m in METRICS})
            for m in METRICS:
                d[m].append(t[m][i])
    return {key: {m: finite_mean_ci95(d[m]) for m in METRICS} for key, d in pooled.items()}


def _strategies_of(path: str) -> set[str]:
    return set(read_csv(path, ["strategy"])["strategy"].tolist())


def load_sweep(layout: Layout) -> SweepStats:
    """Figs. 4-6 data: sweep.csv if present, else the episodes.csv files aggregated; with
    sweep.csv, the strategies it lacks (a Python learner's evaluation below the sweep) are
    aggregated from the episodes.csv files holding them. The episodes.csv files are checked to
    be on the same trials per fleet size (``check_trials``)."""
    st = SweepStats()
    episode_files = ([layout.top["episodes.csv"]] if "episodes.csv" in layout.top else []) + [
        p for _, p in layout.leaves_with("episodes.csv")
    ]
    check_trials(episode_files)
    if episode_files:
        st.trials = TrialTable(episode_files)
    for reference in ORACLES:
        ratio = oracle_ratios(episode_files, reference)
        if ratio:
            st.oracle_ratio[reference] = ratio
    if "sweep.csv" in layout.top:
        p = layout.top["sweep.csv"]
        t = read_csv(p, SWEEP_COLS)
        for i in range(len(t["uavs"])):
            u = int(t["uavs"][i])
            s = t["strategy"][i]
            n = int(t["episodes"][i]) if np.isfinite(t["episodes"][i]) else 0
            st.stats[(u, s)] = {m: MeanCi(t[m + "_mean"][i], t[m + "_ci95"][i], n) for m in METRICS}
        st.source = p
        in_sweep = {s for _, s in st.stats}
        extra_files = [f for f in episode_files if _strategies_of(f) - in_sweep]
        for key, value in _aggregate(extra_files, lambda s: s not in in_sweep).items():
            st.stats[key] = value
            files = st.extra.setdefault(key[1], [])
            files += [f for f in extra_files if key[1] in _strategies_of(f) and f not in files]
        return st
    # Fallback: aggregate episodes.csv files (top level and/or fleet subfolders).
    if not episode_files:
        return st
    st.stats = _aggregate(episode_files)
    st.source = ", ".join(episode_files)
    return st

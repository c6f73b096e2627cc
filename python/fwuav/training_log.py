"""``fwuav.TrainingLog``: a Python learner's training.csv in the schema ``fwuav train`` writes,
so that ``fwuav report`` draws its training curve in Fig. 3 (and claim 7)."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

from . import _common, _core
from .csvio import TRAINING_COLUMNS, write_text_atomically
from .evaluation import (
    EpisodeRow,
    _integer,
    check_name,
    csv_double,
    fly_strategy,
    normalise,
    run_config_json,
)

HEURISTICS = ("min-radius", "hover", "random-walk", "energy-saving")


def training_row(row: Mapping[str, Any], epsilon: float) -> str:
    """One line of training.csv, formatted as the CLI's TrainingRow."""
    return "%d,%s,%s,%s\n" % (
        row["episode"],
        csv_double(epsilon),
        row["strategy"],
        ",".join(csv_double(row[c]) for c in TRAINING_COLUMNS[3:]),
    )


class TrainingLog:
    """OUT/training.csv of a Python learner named `name`, rows as ``fwuav train`` writes them.

    ``log.add(k, throughput_bits, energy_j, epsilon=eps)`` records training episode k, flown by
    the learner on trial k of `seed` (``env.reset(seed=seed, options={"episode": k})``; with
    ``VectorEnv(N).reset(seed=seed)`` env n flies episodes n, n + N, ...: ``infos["episode"]``),
    with the episode's totals (the sums of the infos of the reset and of every step). The log
    flies min-radius and the other `heuristics` on the same trial, normalises every row to
    min-radius and appends the learner's row, then the heuristics', as ``fwuav train`` does.

    Creating the log writes OUT/training.csv's header (refusing an existing training.csv) and,
    if OUT has none, OUT/config.json (command "train"); ``fwuav.evaluate(..., out=OUT)``
    replaces that config.json with the evaluation's. Rows are appended and flushed per
    episode, as the CLI does.
    """

    def __init__(
        self,
        out: str | os.PathLike[str],
        name: str,
        *,
        uavs: int,
        seed: int,
        config: _common.ConfigLike = None,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        steps: int | None = None,
        heuristics: Sequence[str] = HEURISTICS,
        world: str | None = None,
    ) -> None:
        self.name = check_name(name)
        self.uavs = _integer("uavs", uavs, 1, _core.MAX_UAVS)
        self.seed = _integer("seed", seed, 0, _common.MAX_SEED)
        unknown = [h for h in heuristics if h not in HEURISTICS]
        if unknown:
            raise ValueError(f"heuristics: {unknown[0]!r} is not one of {', '.join(HEURISTICS)}")
        # min-radius first (the baseline), then the others in the CLI's order.
        self.heuristics = [h for h in HEURISTICS if h == "min-radius" or h in heuristics]
        self.config = _common.build_config(steps, config, preset, overrides, world)
        self.folder = os.fspath(out)
        self.path = os.path.join(self.folder, "training.csv")
        if os.path.exists(self.path):
            raise FileExistsError(f"{self.path}: already exists (a finished or running log)")
        self._session = _core.Session(self.config, self.uavs, None, "previous")
        os.makedirs(self.folder, exist_ok=True)
        cfg_path = os.path.join(self.folder, "config.json")
        if not os.path.exists(cfg_path):
            run = {
                "api": "fwuav.TrainingLog",
                "strategies": [self.name],
                "uavs": self.uavs,
                "heuristics": self.heuristics,
                "world": world or "",
            }
            write_text_atomically(cfg_path, run_config_json(self.config, "train", self.seed, run))
        write_text_atomically(self.path, ",".join(TRAINING_COLUMNS) + "\n")
        self.episodes = 0

    def add(
        self,
        episode: int,
        throughput_bits: float,
        energy_j: float,
        *,
        epsilon: float = math.nan,
    ) -> list[EpisodeRow]:
        """Appends training episode `episode` (flown on trial `episode` of the log's seed) with
        the learner's totals, and the heuristics' rows on the same trial; returns the rows
        (normalised to min-radius). `epsilon`: the exploration rate at the episode's start
        (nan if the learner has none)."""
        k = _integer("episode", episode, 0, 2**31 - 1)
        tp, en = float(throughput_bits), float(energy_j)
        if not (math.isfinite(tp) and tp >= 0 and math.isfinite(en) and en > 0):
            raise ValueError(
                f"episode {k}: throughput_bits = {throughput_bits!r}, energy_j = {energy_j!r}: "
                "expected finite totals, energy > 0"
            )
        flown = [fly_strategy(self._session, self.seed, k, h) for h in self.heuristics]
        learner: EpisodeRow = dict(
            flown[0], strategy=self.name, throughput_bits=tp, energy_j=en, ee_bits_per_j=tp / en
        )
        rows = [normalise(r, flown[0]) for r in [learner] + flown]
        with open(self.path, "a", encoding="utf-8", newline="") as f:
            f.write("".join(training_row(r, float(epsilon)) for r in rows))
            f.flush()
        self.episodes += 1
        return rows


__all__ = ["TrainingLog", "TRAINING_COLUMNS", "training_row"]

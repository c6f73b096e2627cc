"""Fig. 3 and claim 7: the training curves (normalised EE per training episode) of a train
folder or of a sweep's fleet nearest U = 10, averaged over training seeds."""

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from fwuav.csvio import read_json
from fwuav.errors import InputError, warn
from fwuav.report.columns import TRAIN_COLS, read_csv
from fwuav.report.layout import Layout, config_uavs
from fwuav.strategies import LEARNED, ORACLES, is_learner, learners, order_strategies

TRAIN_U = 10  # Fig. 3 is for U = 10 (or the nearest fleet size available)
ROLL_FRAC = 0.10  # rolling-mean window = 10 % of the training episodes (min 1)


def rolling_centered(values: Sequence[float] | np.ndarray, w: int) -> np.ndarray:
    """Centered moving average, window w, truncated at the ends; NaNs ignored.
    Element i averages y[i - (w-1)//2 .. i + w//2]."""
    y = np.asarray(values, dtype=float)
    n = len(y)
    ok = np.isfinite(y)
    c = np.concatenate([[0.0], np.cumsum(np.where(ok, y, 0.0))])
    k = np.concatenate([[0], np.cumsum(ok)])
    i = np.arange(n)
    lo = np.clip(i - (w - 1) // 2, 0, n)
    hi = np.clip(i + w // 2 + 1, 0, n)
    cnt = k[hi] - k[lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(cnt > 0, (c[hi] - c[lo]) / np.maximum(cnt, 1), np.nan)


class Overtaking(NamedTuple):
    """Claim 7's numbers for a learner, on the centred rolling means of the training curve."""

    stays_ahead: int | None  # first episode from which it stays above every heuristic
    first_ahead: int | None  # first episode it is above every heuristic
    margin: float | None  # learner - best heuristic at stays_ahead
    share_ahead: float | None  # share of the episodes from first_ahead on with it ahead


class Training:
    """Per-episode normalised EE per strategy (averaged over seeds if several)."""

    def __init__(
        self,
        episodes: np.ndarray,
        series: dict[str, np.ndarray],
        uavs: int | None,
        files: list[str],
        seeds: int = 1,
    ) -> None:
        self.episodes = episodes  # episode numbers
        self.series = series  # {strategy: values aligned with episodes}
        self.uavs = uavs
        self.files = files
        self.seeds = seeds  # training seeds averaged (files with the learner)
        self.window = max(1, int(round(ROLL_FRAC * len(episodes))))
        self.rolling = {s: rolling_centered(y, self.window) for s, y in series.items()}

    def heuristics(self) -> list[str]:
        return [s for s in order_strategies(self.series) if not is_learner(s) and s not in ORACLES]

    def learners(self) -> list[str]:
        """The learners with a training curve, the paper's ddqn first."""
        return learners(self.series)

    def _best_heuristic(self) -> np.ndarray:
        """Per episode, the highest rolling mean of the heuristics (-inf where none is finite)."""
        best: np.ndarray = np.max(
            np.vstack(
                [
                    np.where(np.isfinite(self.rolling[h]), self.rolling[h], -np.inf)
                    for h in self.heuristics()
                ]
            ),
            axis=0,
        )
        return best

    def overtake_episode(self, learner: str = LEARNED) -> int | None:
        """First episode from which `learner`'s rolling mean stays above every heuristic's
        rolling mean up to the end of training; None if it never does (or has no curve)."""
        if learner not in self.rolling or not self.heuristics():
            return None
        best = self._best_heuristic()
        ahead = self.rolling[learner] > best
        if not len(ahead) or not ahead[-1]:
            return None
        behind = np.nonzero(~ahead)[0]
        k = 0 if len(behind) == 0 else behind[-1] + 1
        return int(self.episodes[k])

    def overtaking(self, learner: str = LEARNED) -> Overtaking | None:
        """Claim 7 for `learner` (None without its curve or heuristics), on the rolling means:
        the episode it stays ahead from (``overtake_episode``), the first episode it is above
        every heuristic, the margin (learner minus the best heuristic) at the stays-ahead
        episode, and the share of the episodes from the first crossing on (that one included)
        on which it is ahead."""
        if learner not in self.rolling or not self.heuristics():
            return None
        best = self._best_heuristic()
        ahead = self.rolling[learner] > best
        idx = np.nonzero(ahead)[0]
        if not len(idx):
            return Overtaking(None, None, None, None)
        k0 = int(idx[0])
        share = float(np.mean(ahead[k0:]))
        stays = self.overtake_episode(learner)
        margin = None
        if stays is not None:
            k = int(np.nonzero(self.episodes == stays)[0][0])
            margin = float(self.rolling[learner][k] - best[k])
        return Overtaking(stays, int(self.episodes[k0]), margin, share)


def _training_files(layout: Layout) -> tuple[list[str], int | None]:
    """(training.csv files, U) for Fig. 3: DIR's own, else the fleet nearest U = 10."""
    if "training.csv" in layout.top:
        cfg = None
        if "config.json" in layout.top:
            try:
                cfg = read_json(layout.top["config.json"])
            except InputError as exc:
                warn(str(exc))
        return [layout.top["training.csv"]], config_uavs(cfg)
    cands = sorted(
        {u for u, _ in layout.leaves_with("training.csv")}, key=lambda u: (abs(u - TRAIN_U), -u)
    )
    if not cands:
        return [], None
    return [p for _, p in layout.leaves_with("training.csv", cands[0])], cands[0]


def load_training(layout: Layout) -> Training | None:
    """The Fig. 3 training curves (mean over the seeds' files), or None."""
    files, uavs = _training_files(layout)
    per_file = []
    for p in files:
        t = read_csv(p, TRAIN_COLS)
        if len(t["episode"]) == 0:
            warn("%s has no rows" % p)
            continue
        d = {}
        for s in set(t["strategy"]):
            m = t["strategy"] == s
            ep, y = t["episode"][m], t["norm_ee"][m]
            uniq, inv = np.unique(ep, return_inverse=True)
            sums = np.bincount(inv, weights=np.nan_to_num(y, nan=0.0))
            cnts = np.bincount(inv, weights=np.isfinite(y).astype(float))
            with np.errstate(invalid="ignore", divide="ignore"):
                d[s] = dict(zip(uniq.tolist(), (sums / cnts).tolist(), strict=False))
        per_file.append(d)
    if not per_file:
        return None
    # Each strategy is the mean over the files that have it: the seeds' files (uNN/seedK/) hold
    # the same strategies, a second learner's (uNN/NAME/) its own name beside the heuristics
    # of its training trials. The episodes: those of the first learner (ddqn if present; else
    # the first strategy) present in every file that has it.
    strategies = sorted(set.union(*[set(d) for d in per_file]))
    ranked = learners(strategies) + strategies
    ref = ranked[0] if ranked else None
    if ref is None:
        return None
    with_ref = [d for d in per_file if ref in d]
    eps = sorted(set.intersection(*[set(d[ref]) for d in with_ref]))
    series = {}
    for s in strategies:
        have = [d for d in per_file if s in d]
        mat = np.array([[d[s].get(e, math.nan) for e in eps] for d in have], dtype=float)
        with np.errstate(invalid="ignore"):
            series[s] = np.nanmean(mat, axis=0) if len(have) > 1 else mat[0]
    return Training(np.array(eps, dtype=float), series, uavs, files, len(with_ref))

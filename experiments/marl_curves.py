"""The training curves of the larger-budget runs, as a table for docs/results-marl.md (imported
by marl_summary.py): does a learner get better or worse as it trains past the quick budget?

For every learner with a budget variant (NAME-xK, NAME-xK-TAG) in a run folder, at each fleet
size: the mean normalised EE of its training episodes (training.csv: the policy as it trains,
exploring, on the training trials; a C++ learner's in its job's train/ folder) in consecutive
windows of the quick budget's length (a K-times job's episodes / K: 150 in the full run, so the
quick job is one window and a 10x job ten), per seed the mean over the window's episodes, then
the mean over the seeds; beside it the quick budget's partner (NAME, NAME-TAG) where the folder
has its training.csv, and the peak window. Variants with K <= 1 have nothing past the quick
budget and no row. Descriptive: no interval (the tables' evaluation numbers carry the verdicts).
"""

from __future__ import annotations

import os
from collections.abc import Callable

import numpy as np

from fwuav.errors import InputError
from fwuav.report.columns import TRAIN_COLS, read_csv
from fwuav.stats import sample_mean


def training_file(episodes_csv: str) -> str | None:
    """A job's training.csv: beside its episodes.csv (a Python learner) or in its train/
    folder (a C++ learner: trained by the cpp step, or flown from a sweep whose training
    record the cpp step copied there); None if it has none."""
    seed_dir = os.path.dirname(episodes_csv)
    for p in (
        os.path.join(seed_dir, "training.csv"),
        os.path.join(seed_dir, "train", "training.csv"),
    ):
        if os.path.isfile(p):
            return p
    return None


def learner_curve(path: str, name: str) -> list[float]:
    """Strategy `name`'s normalised EE per training episode, in episode order."""
    t = read_csv(path, TRAIN_COLS)
    mine = t["strategy"] == name
    if not mine.any():
        raise InputError("%s: no rows of strategy '%s' (its folder's name)" % (path, name))
    order = np.argsort(t["episode"][mine], kind="stable")
    return [float(v) for v in t["norm_ee"][mine][order]]


def seed_curves(files: dict[int, str], name: str) -> list[tuple[str, list[float]]]:
    """(training.csv, curve) of each seed's job that has a training.csv."""
    paths = [p for k in sorted(files) if (p := training_file(files[k])) is not None]
    return [(p, learner_curve(p, name)) for p in paths]


def windowed(curves: list[tuple[str, list[float]]], window: int) -> list[float]:
    """Per window of `window` episodes (a last, shorter one not counted) the mean over the
    seeds of each seed's mean over the window. Seeds of different lengths are bad input (a
    partial file)."""
    p0, n = curves[0][0], len(curves[0][1])
    for p, c in curves[1:]:
        if len(c) != n:
            raise InputError("%s: %d training episodes, %s has %d" % (p, len(c), p0, n))
    starts = range(0, n - window + 1, window)
    return [sample_mean([sample_mean(c[i : i + window]) for _, c in curves]) for i in starts]


def curves_table(
    learners_at: dict[int, dict[str, dict[int, str]]],
    budget_variant: Callable[[str], tuple[str, float] | None],
) -> str:
    """The table (or "" without a budget variant): `learners_at` is {U: {learner: {seed:
    episodes.csv}}}, `budget_variant` maps NAME-xK[-TAG] to (NAME[-TAG], K) and any other name
    to None (marl_summary's pairing)."""
    found: list[tuple[int, str, list[tuple[str, list[float]]]]] = []
    windows: dict[int, str] = {}  # the quick budget's length, from each variant: one value
    for u in sorted(learners_at):
        learners = learners_at[u]
        for variant in sorted(learners):
            got = budget_variant(variant)
            if got is None or got[1] <= 1:
                continue
            partner, scale = got
            mine = seed_curves(learners[variant], variant)
            if not mine:  # (no training.csv: nothing to show, its partner's row neither)
                continue
            windows[int(round(len(mine[0][1]) / scale))] = mine[0][0]
            theirs = seed_curves(learners.get(partner, {}), partner)
            for name, curves in ((partner, theirs), (variant, mine)):
                if curves and not any(f[:2] == (u, name) for f in found):
                    found.append((u, name, curves))
    if not found:
        return ""
    if len(windows) != 1:
        (w1, p1), (w2, p2) = sorted(windows.items())[:2]
        raise InputError("%s: a quick budget of %d episodes (its length / K), %s: of %d"
                         % (p2, w2, p1, w1))  # fmt: skip
    [window] = windows
    rows = [(u, name, len(curves), windowed(curves, window)) for u, name, curves in found]
    width = max(len(c) for *_, c in rows)
    heads = ["%d–%d" % (i * window + 1, (i + 1) * window) for i in range(width)]
    lines = [
        "Training curves: mean normalised EE of the training episodes (training.csv: the policy "
        "as it trains, exploring, on the training trials) per window of %d episodes (the quick "
        "budget's length), per seed the mean over the window, then the mean over the seeds; "
        "peak: the window with the highest mean." % window,
        "",
        "| U | learner | seeds | %s | peak |" % " | ".join(heads),
        "|---|---|---|%s---|" % ("---|" * width),
    ]
    for u, name, seeds, curve in rows:
        cells = ["%.3f" % v for v in curve] + ["–"] * (width - len(curve))
        peak = heads[int(np.argmax(curve))] if curve else "–"
        lines.append("| %d | %s | %d | %s | %s |" % (u, name, seeds, " | ".join(cells), peak))
    return "\n".join(lines)

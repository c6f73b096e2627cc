#!/usr/bin/env python3
"""The training curve of one `fwuav train` run in blocks of episodes (docs/results.md §2).

Usage: training_summary.py TRAIN_DIR [BLOCK]   (the venv's python: it imports fwuav)

Reads TRAIN_DIR/training.csv (one row per training episode and strategy: the learner as
trained, with exploration, and the heuristics on the same trials) and prints the mean
normalised EE per block of BLOCK episodes (default 10) with ε at the block's first episode,
then two sentences computed from that table: where the learner first passes the random walk,
and the first block from which it is above every heuristic in every later block. Exit status 2
with a one-line message naming the path on bad input; nothing is printed then.
"""

import os
import sys
from collections.abc import Sequence

from fwuav.csvio import read_records
from fwuav.errors import InputError, summary_main
from fwuav.stats import sample_mean
from fwuav.strategies import HEURISTICS, LEARNED, RANDOM_WALK

PROG = "training_summary"
USAGE = "training_summary.py TRAIN_DIR [BLOCK]"
COLUMNS = (LEARNED, *HEURISTICS)

Block = tuple[int, int, float, dict[str, float]]  # (first, last episode, ε at first, means)


def blocks(train_dir: str, block: int) -> list[Block]:
    """The mean norm EE of every strategy per block of ``block`` training episodes."""
    path = os.path.join(train_dir, "training.csv")
    rows = read_records(
        path, ["episode", "epsilon", "strategy", "norm_ee"], ["episode", "epsilon", "norm_ee"]
    )
    per: dict[int, dict[str, list[float]]] = {}
    eps: dict[int, float] = {}
    for r in rows:
        e = int(r["episode"])
        per.setdefault(e // block, {}).setdefault(str(r["strategy"]), []).append(
            float(r["norm_ee"])
        )
        if r["strategy"] == LEARNED:
            eps.setdefault(e, float(r["epsilon"]))
    if not per:
        raise InputError("%s: no rows" % path)
    out = []
    for b in sorted(per):
        missing = [s for s in COLUMNS if s not in per[b]]
        if missing:
            raise InputError(
                "%s: no '%s' rows in episodes %d-%d"
                % (path, missing[0], b * block, b * block + block - 1)
            )
        first = b * block
        last = first + len(per[b][LEARNED]) - 1
        out.append((first, last, eps[first], {s: sample_mean(per[b][s]) for s in COLUMNS}))
    return out


def summary(train_dir: str, block: str = "10") -> str:
    try:
        size = int(block)
    except ValueError:
        size = 0
    if size < 1:
        raise InputError("BLOCK: expected a positive integer, got '%s'" % block)
    table = blocks(train_dir, size)
    lines = [
        "| episodes | ε at start | %s |" % " | ".join(COLUMNS),
        "|---|---|" + "---|" * len(COLUMNS),
    ]
    for first, last, eps, means in table:
        cells = " | ".join("%.3f" % means[s] for s in COLUMNS)
        lines.append("| %d-%d | %.3f | %s |" % (first, last, eps, cells))
    lines.append("")
    lines.append(reading(table))
    return "\n".join(lines) + "\n"


def reading(table: Sequence[Block]) -> str:
    """The two sentences under the table, from its numbers."""

    def ahead(means: dict[str, float], of: Sequence[str]) -> bool:
        return all(means[LEARNED] > means[s] for s in of)

    passes = next((first for first, _, _, m in table if ahead(m, [RANDOM_WALK])), None)
    stays = None
    for i in range(len(table) - 1, -1, -1):
        if not ahead(table[i][3], HEURISTICS):
            break
        stays = table[i][0]
    text = [
        "The %s is above the random walk first in the block from episode %s"
        % (LEARNED, passes if passes is not None else "(never)")
    ]
    if stays is None:
        text.append("and is not above every heuristic in the last block.")
    else:
        text.append("and above every heuristic in every block from episode %d on." % stays)
    return " ".join(text)


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 2))

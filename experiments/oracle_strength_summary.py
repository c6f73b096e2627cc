#!/usr/bin/env python3
"""The oracle-strength table of experiments/oracle_strength.sh's runs: per fleet size and search
variant, the oracle's EE on the same trials against the default search's (paired per trial), the
share of trials it improves, and its cost against the default's.

Usage: oracle_strength_summary.py OUT_DIR > OUT_DIR/summary.md   (the venv's python)

Per (variant, U): the mean over trials of EE_variant / EE_default - 1 (in %, ± Student-t 95 % CI
over the trials, paired per trial through fwuav.report.trials), the trials where it is higher by
more than 1e-9 (relative), and the wall time of its job over the default's (OUT/times.txt; the
variants of one U ran side by side, one thread each). Exit status 2 with a one-line message
naming the path on bad input; nothing is printed then.
"""

import os
import sys

from fwuav.errors import InputError, summary_main
from fwuav.report.layout import Layout
from fwuav.report.trials import TrialTable
from fwuav.stats import mean_ci95
from fwuav.strategies import ORACLE

PROG = "oracle_strength_summary"
USAGE = "oracle_strength_summary.py OUT_DIR > OUT_DIR/summary.md"
BASE = "default"


def oracle_ee(path: str) -> dict[tuple[object, ...], float]:
    """{trial: EE of the oracle} of one variant's episodes.csv."""
    table = TrialTable([path], ["ee_bits_per_j"])
    rows = table.rows[path].get(ORACLE, [])
    if not rows:
        raise InputError("%s: no '%s' rows" % (path, ORACLE))
    return {trial: values["ee_bits_per_j"] for trial, values in rows}


def read_times(path: str) -> dict[tuple[str, int], float]:
    """{(variant, U): wall seconds} of OUT/times.txt ("VARIANT U sim_s X" lines)."""
    times: dict[tuple[str, int], float] = {}
    if not os.path.isfile(path):
        return times
    with open(path) as f:
        for n, line in enumerate(f, 1):
            w = line.split()
            try:
                if len(w) != 4 or w[2] != "sim_s":
                    raise ValueError
                times[(w[0], int(w[1]))] = float(w[3])
            except ValueError:
                raise InputError("%s:%d: expected 'VARIANT U sim_s SECONDS'" % (path, n))
    return times


def summary(out: str) -> str:
    if not os.path.isdir(os.path.join(out, BASE)):
        raise InputError("%s: no %s/ runs (run experiments/oracle_strength.sh)" % (out, BASE))
    variants = sorted(d for d in os.listdir(out) if os.path.isdir(os.path.join(out, d)))
    variants = [BASE] + [v for v in variants if v != BASE]
    ee = {
        (v, u): oracle_ee(p)
        for v in variants
        for u, p in Layout(os.path.join(out, v)).leaves_with("episodes.csv")
    }
    times = read_times(os.path.join(out, "times.txt"))
    fleets = sorted({u for v, u in ee if v == BASE})
    lines = [
        "| U | search | trials | EE vs default (± 95 % CI over trials) | trials improved "
        "| cost vs default |",
        "|---|---|---|---|---|---|",
    ]
    for u in fleets:
        base = ee[(BASE, u)]
        for v in variants:
            if (v, u) not in ee:
                continue
            mine = ee[(v, u)]
            if set(mine) != set(base):
                raise InputError(
                    "%s: not the trials of %s (another seed or configuration)"
                    % (os.path.join(out, v), os.path.join(out, BASE))
                )
            m, ci, n = mean_ci95(mine[k] / base[k] - 1.0 for k in base)
            better = sum(mine[k] > base[k] * (1 + 1e-9) for k in base)
            t, t0 = times.get((v, u)), times.get((BASE, u))
            cost = "%.2f x" % (t / t0) if t is not None and t0 else "n/a"
            lines.append(
                "| %d | %s | %d | %+.4f %% ± %.4f | %d | %s |"
                % (u, v, n, 100 * m, 100 * ci, better, cost)
            )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 1))

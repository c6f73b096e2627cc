#!/usr/bin/env python3
"""README's "Learning from Python" table: examples/python/independent_dqn.py over training seeds.

Usage: python_dqn_summary.py RUN_DIR   (the venv's python: it imports fwuav)

RUN_DIR (docs/data/python-dqn, written by experiments/python_dqn.sh) holds, per training seed K,
seedK.json: the example's printed JSON line (seed, training seconds, and the learner's and the
energy-saving orbit's normalised EE on each held-out trial, evaluated by the example on the same
trials), beside u02/seedK/independent-dqn/ (its training.csv and episodes.csv, for `fwuav
report`). Prints the table (each seed's mean normalised EE, the energy-saving orbit's, training
seconds; the mean over seeds ± 95 % CI over seeds) and the paired comparison with the
energy-saving orbit: per seed the mean over trials of the difference, then the mean ± CI over
seeds, and on how many trials the mean over seeds of the learner is ahead. Exit status 2 with a
one-line message naming the path on bad input; nothing is printed then.
"""

import json
import os
import sys

from fwuav.errors import InputError, summary_main
from fwuav.stats import mean_ci95, sample_mean

PROG = "python_dqn_summary"
USAGE = "python_dqn_summary.py RUN_DIR"


Run = tuple[int, float, list[float], list[float]]  # seed, seconds, learner, energy-saving


def seed_runs(run_dir: str) -> list[Run]:
    """(seed, training seconds, the learner's and energy-saving's norm EE per trial) per
    seedK.json in RUN_DIR, by seed; every seed on the same trials."""
    runs = []
    for name in sorted(os.listdir(run_dir)):
        if not (name.startswith("seed") and name.endswith(".json")):
            continue
        path = os.path.join(run_dir, name)
        try:
            with open(path, encoding="utf-8") as f:
                result = json.loads(f.read().strip().splitlines()[-1])
            run = (
                int(result["seed"]),
                float(result["train_seconds"]),
                [float(v) for v in result["dqn_per_trial"]],
                [float(v) for v in result["energy_saving_per_trial"]],
            )
        except (OSError, ValueError, KeyError, IndexError, TypeError) as exc:
            raise InputError("%s: not the example's JSON line (%s)" % (path, exc))
        if not run[2] or len(run[2]) != len(run[3]) or (runs and run[3] != runs[0][3]):
            raise InputError("%s: not the trials of the other seeds" % path)
        runs.append(run)
    if not runs:
        raise InputError("%s: no seedK.json" % run_dir)
    return sorted(runs)


def summary(run_dir: str) -> str:
    if not os.path.isdir(run_dir):
        raise InputError("%s: no such folder" % run_dir)
    runs = seed_runs(run_dir)
    energy_saving = runs[0][3]
    lines = [
        "| training seed | independent DQN norm EE | energy-saving norm EE | training time |",
        "|---|---:|---:|---:|",
    ]
    for seed, seconds, dqn, es in runs:
        lines.append(
            "| %d | %.3f | %.3f | %.0f s |" % (seed, sample_mean(dqn), sample_mean(es), seconds)
        )
    m, ci, _ = mean_ci95(sample_mean(dqn) for _, _, dqn, _ in runs)
    es_m, es_ci, _ = mean_ci95(energy_saving)
    lines.append(
        "| **mean ± 95 %% CI** | **%.3f ± %.3f** (over the %d seeds) | %.3f ± %.3f (over the %d "
        "trials) | |" % (m, ci, len(runs), es_m, es_ci, len(energy_saving))
    )
    d, d_ci, _ = mean_ci95(
        sample_mean([a - b for a, b in zip(dqn, es, strict=True)]) for _, _, dqn, es in runs
    )
    per_trial = [sample_mean([r[2][t] for r in runs]) for t in range(len(energy_saving))]
    ahead = sum(v > e for v, e in zip(per_trial, energy_saving, strict=True))
    lines += [
        "",
        "Paired per trial (each seed's mean difference to energy-saving over the trials, then the "
        "mean ± 95 %% CI over the seeds): %+.3f ± %.3f; the mean over seeds of the DQN is ahead "
        "on %d of %d trials." % (d, d_ci, ahead, len(energy_saving)),
    ]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 1))

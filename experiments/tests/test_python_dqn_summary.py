"""experiments/python_dqn_summary.py on hand-made seedK.json lines: the per-seed table, the mean
over seeds with its CI, the paired comparison with the energy-saving orbit, and bad input."""

import json
import os
import sys

from exp_util import REPO, run_cmd

SUMMARY = os.path.join(REPO, "experiments", "python_dqn_summary.py")
ENERGY_SAVING = [1.5, 1.7]


def write(root: str, seed: int, dqn: list[float], es: list[float] = ENERGY_SAVING) -> None:
    line = {"seed": seed, "train_seconds": 30.0 + seed, "dqn_per_trial": dqn,
            "energy_saving_per_trial": es}  # fmt: skip
    with open(os.path.join(root, "seed%d.json" % seed), "w") as f:
        f.write(json.dumps(line) + "\n")


def test_table_and_paired_comparison(tmp_path) -> None:
    root = str(tmp_path)
    write(root, 1, [1.6, 1.6])  # mean 1.6; differences +0.1, -0.1: mean 0
    write(root, 2, [1.7, 1.8])  # mean 1.75; +0.2, +0.1: mean +0.15
    write(root, 3, [1.8, 1.9])  # mean 1.85; +0.3, +0.2: mean +0.25
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 0, err
    assert "| 1 | 1.600 | 1.600 | 31 s |" in out and "| 3 | 1.850 | 1.600 | 33 s |" in out
    # Seed means 1.6, 1.75, 1.85: mean 1.7333, s^2 = (0.01778 + 0.00028 + 0.01361) / 2 =
    # 0.015833, s / sqrt(3) = 0.072648, x t(2) 4.303 = 0.3126. Energy-saving over its two
    # trials: mean 1.6, s = 0.14142, / sqrt(2) = 0.1, x t(1) 12.706 = 1.271.
    assert "| **1.733 ± 0.313** (over the 3 seeds) | 1.600 ± 1.271 (over the 2 trials) |" in out
    # Paired per seed: 0, 0.15, 0.25: mean 0.13333, s^2 = (0.017778 + 0.000278 + 0.013611) / 2
    # = 0.015833: the same CI, 0.313. Per trial the mean over seeds: 1.7 > 1.5, 1.7667 > 1.7.
    assert "+0.133 ± 0.313; the mean over seeds of the DQN is ahead on 2 of 2 trials." in out


def test_other_trials_or_no_json_exit_2(tmp_path) -> None:
    root = str(tmp_path)
    write(root, 1, [1.6, 1.6])
    write(root, 2, [1.6, 1.6], es=[1.5, 1.8])
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    path = os.path.join(root, "seed2.json")
    assert (rc, out, err) == (2, "", "python_dqn_summary: error: %s: not the trials of the "
                              "other seeds\n" % path)  # fmt: skip
    empty = str(tmp_path / "empty")
    os.mkdir(empty)
    rc, out, err = run_cmd([sys.executable, SUMMARY, empty])
    assert (rc, out, err) == (2, "", "python_dqn_summary: error: %s: no seedK.json\n" % empty)

"""experiments/marl_curves.py (through marl_summary, which pairs the budget variants) on
hand-made training.csv files: windows of the quick budget's length (a K-times job's episodes
/ K), the mean over the seeds, the peak window, a C++ learner's train/ folder, and the errors
of partial files and of budgets that disagree."""

from __future__ import annotations

import os

import pytest
from test_doc_numbers import driver

from fwuav.errors import InputError

HEADER = "episode,epsilon,strategy,ee_bits_per_j,throughput_bits,energy_j,norm_ee,"
HEADER += "norm_throughput,norm_energy\n"


def write_job(seed_dir: str, name: str, values: list[float], train_dir: bool = False) -> None:
    """episodes.csv (one row: the job is finished) and training.csv with `values` as `name`'s
    normalised EE per episode, a min-radius row (1.0) beside each, in a shuffled episode order
    (the curve is read in episode order, not file order)."""
    os.makedirs(os.path.join(seed_dir, "train"), exist_ok=True)
    with open(os.path.join(seed_dir, "episodes.csv"), "w", encoding="utf-8") as f:
        f.write("episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,")
        f.write("norm_throughput,norm_energy\n0,%s,2,90,1,1,1,1,1,1\n" % name)
    folder = os.path.join(seed_dir, "train") if train_dir else seed_dir
    with open(os.path.join(folder, "training.csv"), "w", encoding="utf-8") as f:
        f.write(HEADER)
        order = list(range(len(values)))
        order = order[1::2] + order[::2]  # odd episodes first
        for e in order:
            f.write("%d,nan,%s,1,1,1,%r,1,1\n" % (e, name, values[e]))
            f.write("%d,nan,min-radius,1,1,1,1.0,1,1\n" % e)


def test_windows_seeds_and_peak(tmp_path) -> None:
    ms = driver("marl_summary")
    u = tmp_path / "u02"
    # mappo (the quick budget, 150 episodes): seed 0 all 1.5, seed 1 all 1.7 -> 1.6.
    write_job(str(u / "mappo" / "seed0"), "mappo", [1.5] * 150)
    write_job(str(u / "mappo" / "seed1"), "mappo", [1.7] * 150)
    # mappo-x2: seed 0 episodes 1-150 alternate 1.4, 1.6 (mean 1.5), 151-300 all 1.2; seed 1
    # 1.7 then 1.6 -> windows (1.5 + 1.7) / 2 = 1.6 and (1.2 + 1.6) / 2 = 1.4; peak 1-150.
    write_job(str(u / "mappo-x2" / "seed0"), "mappo-x2", [1.4, 1.6] * 75 + [1.2] * 150)
    write_job(str(u / "mappo-x2" / "seed1"), "mappo-x2", [1.7] * 150 + [1.6] * 150)
    # ddqn-x2 (C++: train/training.csv), one seed, 1.1 then 1.3: peak 151-300. Its quick
    # partner, ddqn, has no training.csv (a sweep's job): no row.
    write_job(str(u / "ddqn-x2" / "seed0"), "ddqn-x2", [1.1] * 150 + [1.3] * 150, True)
    write_job(str(u / "ddqn" / "seed0"), "ddqn", [], True)
    os.remove(str(u / "ddqn" / "seed0" / "train" / "training.csv"))
    # a name whose tag only starts like a budget, and a smaller budget (K <= 1): no row.
    write_job(str(u / "mappo-x2init" / "seed0"), "mappo-x2init", [1.0] * 150)
    write_job(str(u / "vdn-x0p5" / "seed0"), "vdn-x0p5", [1.0] * 75)
    text = ms.curves(str(tmp_path), [2])
    assert "| U | learner | seeds | 1–150 | 151–300 | peak |" in text
    rows = [x for x in text.splitlines() if x.startswith("| 2 |")]
    assert rows == [
        "| 2 | ddqn-x2 | 1 | 1.100 | 1.300 | 151–300 |",
        "| 2 | mappo | 2 | 1.600 | – | 1–150 |",
        "| 2 | mappo-x2 | 2 | 1.600 | 1.400 | 1–150 |",
    ]
    assert ms.curves(str(tmp_path), [6]) == ""  # no such fleet: no budget variant, no table
    # A variant without training.csv (evaluated from elsewhere): no row, nor its partner's.
    only = tmp_path / "only" / "u02"
    write_job(str(only / "mappo" / "seed0"), "mappo", [1.5] * 150)
    write_job(str(only / "mappo-x2" / "seed0"), "mappo-x2", [1.5] * 300)
    os.remove(str(only / "mappo-x2" / "seed0" / "training.csv"))
    assert ms.curves(str(tmp_path / "only"), [2]) == ""


def test_the_window_is_the_runs_quick_budget(tmp_path) -> None:
    ms = driver("marl_summary")
    # A smoke-sized run: mappo-x2 of 32 episodes, so the quick budget is 32 / 2 = 16 episodes;
    # 1.0 for 16, then 2.0 for 16: windows 1-16 and 17-32, peak 17-32.
    write_job(str(tmp_path / "u02" / "mappo-x2" / "seed0"), "mappo-x2", [1.0] * 16 + [2.0] * 16)
    rows = ms.curves(str(tmp_path), [2]).splitlines()
    assert "| U | learner | seeds | 1–16 | 17–32 | peak |" in rows
    assert "| 2 | mappo-x2 | 1 | 1.000 | 2.000 | 17–32 |" in rows
    # Another variant of the same folder whose length says another quick budget (30 / 3 = 10):
    write_job(str(tmp_path / "u02" / "vdn-x3" / "seed0"), "vdn-x3", [1.0] * 30)
    with pytest.raises(
        InputError, match="mappo-x2/seed0/training.csv: a quick budget of 16 .*: of 10"
    ):
        ms.curves(str(tmp_path), [2])


def test_partial_files_are_bad_input(tmp_path) -> None:
    ms = driver("marl_summary")
    u = tmp_path / "u02"
    write_job(str(u / "mappo-x2" / "seed0"), "mappo-x2", [1.0] * 300)
    write_job(str(u / "mappo-x2" / "seed1"), "mappo-x2", [1.0] * 200)
    with pytest.raises(InputError, match="seed1/training.csv: 200 training episodes, .*seed0"):
        ms.curves(str(tmp_path), [2])
    write_job(str(u / "mappo-x2" / "seed1"), "vdn", [1.0] * 300)  # another learner's rows
    with pytest.raises(InputError, match="no rows of strategy 'mappo-x2'"):
        ms.curves(str(tmp_path), [2])

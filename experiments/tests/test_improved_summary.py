"""experiments/improved_summary.py on a hand-made improved_eval.sh folder: per-seed ratios paired
per trial with oracle-transit, CIs over training seeds, the cost ratio, and bad input."""

import os
import sys

from exp_util import REPO, run_cmd

SUMMARY = os.path.join(REPO, "experiments", "improved_summary.py")
HEADER = (
    "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
    "norm_throughput,norm_energy\n"
)


def write(path: str, rows: list[str], seed: int = 2027) -> None:
    """An episodes.csv and the config.json beside it (the evaluation seed names the trials)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER + "\n".join(rows) + "\n")
    with open(os.path.join(os.path.dirname(path), "config.json"), "w") as f:
        f.write('{"seed": %d, "flight": {"steps": 250}}\n' % seed)


def make(root: str) -> None:
    # U = 4, two trials: oracle-transit EE 10 and 20.
    write(
        os.path.join(root, "oracle", "u04", "episodes.csv"),
        ["0,oracle-transit,4,9,1,1,10,2,1,1", "1,oracle-transit,4,9,1,1,20,2,1,1"],
    )
    # Per seed, the learner's EE on trials 0 and 1 (min-radius rows are ignored).
    ee = {
        ("quick", 1): (8, 18),
        ("quick", 2): (9, 16),  # 0.85, 0.85
        ("improved", 1): (9.6, 19.6),
        ("improved", 2): (10, 19),
    }  # 0.97, 0.975
    name = {"quick": "ddqn", "improved": "ddqn-improved"}
    for (v, s), (a, b) in ee.items():
        write(
            os.path.join(root, v, "u04", "s%d" % s, "eval", "episodes.csv"),
            [
                "0,%s,4,9,1,1,%g,1.5,1,1" % (name[v], a),
                "0,min-radius,4,9,1,1,5,1,1,1",
                "1,%s,4,9,1,1,%g,1.7,1,1" % (name[v], b),
                "1,min-radius,4,9,1,1,5,1,1,1",
            ],
        )
    with open(os.path.join(root, "times.txt"), "w") as f:
        f.write(
            "oracle 4 - sim_s 3.0\n"
            "quick 4 1 train_s 30 eval_s 1\nimproved 4 1 train_s 33 eval_s 1\n"
            "quick 4 2 train_s 30 eval_s 1\nimproved 4 2 train_s 36 eval_s 1\n"
        )


def test_ratios_cis_over_seeds_and_cost(tmp_path) -> None:
    root = str(tmp_path)
    make(root)
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 0, err
    # ddqn: seed 1 (0.8 + 0.9) / 2 = 0.85, seed 2 (0.9 + 0.8) / 2 = 0.85 -> 85.0 ± 0.0.
    # improved: seed 1 (0.96 + 0.98) / 2 = 0.97, seed 2 (1.0 + 0.95) / 2 = 0.975: mean 97.25,
    # half-width t(1) s / sqrt(2) = 12.706 * 0.0035355 / 1.41421 = 0.031765 (3.2 points).
    # Difference +12.25 points; Welch: only the improved side varies, dof 1, the same 3.2.
    # Cost: 0.20 s/episode (30 / 150) against (33 + 36) / 2 / 150 = 0.23: ratio 1.15.
    # Normalised EE: ddqn (1.5 + 1.7) / 2 = 1.6 for both learners.
    assert (
        "| 4 | 2 / 2 | 85.0 ± 0.0 | 97.2 ± 3.2 | +12.2 ± 3.2 | yes | yes | 1.600 / 1.600 "
        "| 0.20 / 0.23 (1.15) |"
    ) in out
    assert "| 4 | ddqn | 85.0 | 85.0 |" in out
    assert "| 4 | ddqn-improved | 97.0 | 97.5 |" in out


def test_a_trial_without_oracle_row_exits_2(tmp_path) -> None:
    root = str(tmp_path)
    make(root)
    write(
        os.path.join(root, "oracle", "u04", "episodes.csv"), ["0,oracle-transit,4,9,1,1,10,2,1,1"]
    )
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.endswith(
        "trial (episode 1) at U = 4 has a 'ddqn' row but no 'oracle-transit' row\n"
    )


def test_another_evaluation_seed_is_not_paired(tmp_path) -> None:
    """The oracle flown with another seed is on other trials: no learner row pairs with it."""
    root = str(tmp_path)
    make(root)
    write(
        os.path.join(root, "oracle", "u04", "episodes.csv"),
        ["0,oracle-transit,4,9,1,1,10,2,1,1", "1,oracle-transit,4,9,1,1,20,2,1,1"],
        seed=99,
    )
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 2 and out == ""
    assert "trial (episode 0) at U = 4 has a 'ddqn' row but no 'oracle-transit' row" in err


def test_cost_table_from_one_run(tmp_path) -> None:
    root = str(tmp_path)
    make(root)
    with open(os.path.join(root, "cost.txt"), "w") as f:
        f.write(
            "quick 4 threads 2 episodes 20 train_s 4.0\n"  # 0.200 s/episode
            "improved 4 threads 2 episodes 20 train_s 5.2\n"  # 0.260: 1.30 > 1.25
            "quick 4 threads 1 episodes 20 train_s 8.0\n"  # 0.400
            "improved 4 threads 1 episodes 20 train_s 7.2\n"
        )  # 0.360: 0.90
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 0, err
    # Sorted by threads, then U.
    assert ("| 4 | 1 | 0.400 | 0.360 | 0.90 | yes |\n| 4 | 2 | 0.200 | 0.260 | 1.30 | no |") in out


def test_a_malformed_cost_line_exits_2(tmp_path) -> None:
    root = str(tmp_path)
    make(root)
    with open(os.path.join(root, "cost.txt"), "w") as f:
        f.write("quick 4 threads 2 episodes 20 train_s 4.0\nimproved 4 threads two\n")
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and "cost.txt:2: expected 'NAME U threads N episodes E" in err

"""experiments/training_summary.py on a hand-made training.csv: block means, ε at each block's
start, the two generated sentences, and bad input."""

import os
import sys

from exp_util import REPO, run_cmd

SUMMARY = os.path.join(REPO, "experiments", "training_summary.py")
HEURISTICS = {"min-radius": 1.0, "hover": 0.26, "random-walk": 1.25, "energy-saving": 1.5}


def write(root: str, ddqn: list[float], drop: str = "") -> None:
    lines = ["episode,epsilon,strategy,norm_ee"]
    for e, v in enumerate(ddqn):
        lines.append("%d,%r,ddqn,%r" % (e, 0.5**e, v))
        lines += ["%d,%r,%s,%r" % (e, 0.5**e, s, h) for s, h in HEURISTICS.items() if s != drop]
    with open(os.path.join(root, "training.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")


def test_blocks_and_reading(tmp_path) -> None:
    root = str(tmp_path)
    # Blocks of 2: (1.0 + 1.2) / 2 = 1.1 (below the random walk's 1.25); (1.3 + 1.4) / 2 =
    # 1.35 (above it, below energy-saving's 1.5); (1.6 + 1.5) / 2 = 1.55; 1.7 (a block of one
    # episode: 6-6). ε at episodes 0, 2, 4, 6: 1, 0.25, 0.0625, 0.015625.
    write(root, [1.0, 1.2, 1.3, 1.4, 1.6, 1.5, 1.7])
    rc, out, err = run_cmd([sys.executable, SUMMARY, root, "2"])
    assert rc == 0, err
    assert "| 0-1 | 1.000 | 1.100 | 1.000 | 0.260 | 1.250 | 1.500 |" in out
    assert "| 2-3 | 0.250 | 1.350 | 1.000 | 0.260 | 1.250 | 1.500 |" in out
    assert "| 4-5 | 0.062 | 1.550 |" in out and "| 6-6 | 0.016 | 1.700 |" in out
    assert (
        "The ddqn is above the random walk first in the block from episode 2 and above every "
        "heuristic in every block from episode 4 on."
    ) in out


def test_never_ahead_at_the_end(tmp_path) -> None:
    root = str(tmp_path)
    write(root, [1.6, 1.6, 1.4])  # blocks of 2: 1.6 (ahead), 1.4 (behind energy-saving)
    rc, out, _ = run_cmd([sys.executable, SUMMARY, root, "2"])
    assert rc == 0
    assert "from episode 0 and is not above every heuristic in the last block." in out


def test_bad_input_exits_2_with_nothing_printed(tmp_path) -> None:
    root = str(tmp_path)
    write(root, [1.0, 1.1], drop="hover")
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert (rc, out) == (2, "")
    path = os.path.join(root, "training.csv")
    assert err == "training_summary: error: %s: no 'hover' rows in episodes 0-9\n" % path
    rc, out, err = run_cmd([sys.executable, SUMMARY, root, "0"])
    assert (rc, out, err) == (2, "", "training_summary: error: BLOCK: expected a positive "
                              "integer, got '0'\n")  # fmt: skip

"""experiments/oracle_strength_summary.py on a hand-made oracle_strength.sh folder: the paired
per-trial gain over the default search, the trials improved, the cost ratio, and bad input."""

import os
import sys

from exp_util import REPO, run_cmd

SUMMARY = os.path.join(REPO, "experiments", "oracle_strength_summary.py")
HEADER = (
    "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
    "norm_throughput,norm_energy\n"
)


def write(root: str, variant: str, ee: tuple[float, float], seed: int = 5151) -> None:
    d = os.path.join(root, variant, "u04")
    os.makedirs(d)
    with open(os.path.join(d, "episodes.csv"), "w") as f:
        f.write(HEADER + "".join("%d,oracle,4,9,1,1,%g,1,1,1\n" % (k, v) for k, v in enumerate(ee)))
    with open(os.path.join(d, "config.json"), "w") as f:
        f.write('{"seed": %d, "oracle": {"restarts": %d}}\n' % (seed, len(variant)))


def test_gain_trials_and_cost(tmp_path) -> None:
    root = str(tmp_path)
    write(root, "default", (10.0, 20.0))
    write(root, "restarts2", (10.1, 20.0))  # +1 % and 0 %: mean +0.5 %
    with open(os.path.join(root, "times.txt"), "w") as f:
        f.write("default 4 sim_s 2.0\nrestarts2 4 sim_s 3.0\n")
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 0, err
    # Gains 0.01 and 0: mean 0.005, s = 0.0070711, t(1) 12.706 * s / sqrt(2) = 0.0635 (6.35 %).
    assert "| 4 | restarts2 | 2 | +0.5000 % ± 6.3530 | 1 | 1.50 x |" in out
    assert "| 4 | default | 2 | +0.0000 % ± 0.0000 | 0 | 1.00 x |" in out


def test_another_seed_is_refused(tmp_path) -> None:
    root = str(tmp_path)
    write(root, "default", (10.0, 20.0))
    write(root, "climb", (10.0, 20.0), seed=1)
    rc, out, err = run_cmd([sys.executable, SUMMARY, root])
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and "not the trials of" in err

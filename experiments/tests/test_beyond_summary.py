"""experiments/beyond_summary.py on a synthetic beyond_paper.sh folder (make_fake_beyond.py):
the CIs are fwuav.stats' (t from the C++ table / Cornish-Fisher), labelled by what they are
over, and bad input is one line with exit status 2."""

import os
import subprocess
import sys

import pytest
from exp_util import BEYOND, FAKE_BEYOND, run_cmd


@pytest.fixture(scope="module")
def fake(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, str]:
    root = str(tmp_path_factory.mktemp("beyond"))
    subprocess.run([sys.executable, FAKE_BEYOND, root], check=True)
    return os.path.join(root, "beyond"), os.path.join(root, "quick")


@pytest.fixture(scope="module")
def summary(fake: tuple[str, str]) -> str:
    rc, out, err = run_cmd([sys.executable, BEYOND, fake[0], fake[1]])
    assert rc == 0, err
    assert err == ""
    return out


def test_mobility_ci_uses_t39_and_is_labelled_over_episodes(summary: str) -> None:
    # 40 episodes alternating mean +- d: CI = t(39) d / sqrt(39) = 2.022648 d / 6.244998:
    # d = 0.1 -> 0.03239 (the old 1.96 gave 0.03139 -> "0.031"), d = 0.2 -> 0.06478,
    # d = 0.05 -> 0.01619, d = 0.01 -> 0.00324; min-radius is 1 on every episode.
    assert (
        "| static | 1.500 ± 0.032 | 1.000 ± 0.000 | 0.260 ± 0.003 | 1.250 ± 0.016 | 1.450 ± 0.065 |"
    ) in summary
    # The vehicle-trained case: every mean 0.1 lower (min-radius stays 1).
    assert (
        "| vehicle, 10-20 m/s, ddqn trained on them | 1.400 ± 0.032 | 1.000 ± 0.000 | "
        "0.160 ± 0.003 | 1.150 ± 0.016 | 1.350 ± 0.065 |"
    ) in summary
    assert "| users (CI over episodes, one seed) | ddqn |" in summary
    assert "mean ± 95 % CI over the 40 evaluation episodes of one training seed" in summary


def test_oracle_table(summary: str) -> None:
    # U = 2 (one seed), 4 oracle trials, ddqn / oracle 0.8, 0.9, 0.8, 0.9: mean 85 %,
    # s = sqrt(4 x 0.05^2 / 3) = 0.057735, CI = t(3) 3.182 x 0.057735 / 2 = 0.091856 (9.2
    # points); ddqn norm EE = 2 x ratio: 1.700 +- 0.184.
    assert (
        "| 2 | 4 | 1.700 ± 0.184 | 1.000 ± 0.000 | 1.000 ± 0.000 | 2.000 ± 0.000 | 85.0 % ± 9.2 |"
    ) in summary
    # U = 4, seeds 0 and 1 (both number their trials 0..11): 8 trials, ratios 0.8, 0.9 (x2)
    # and 0.82, 0.92 (x2): mean 0.86, sum of squares 0.0208, sqrt(0.0208 / 7 / 8) = 0.019272,
    # x t(7) 2.365 = 0.045579 (4.6 points).
    assert (
        "| 4 | 8 | 1.720 ± 0.091 | 1.000 ± 0.000 | 1.000 ± 0.000 | 2.000 ± 0.000 | 86.0 % ± 4.6 |"
    ) in summary
    assert "| ddqn / oracle (± CI over trials) |" in summary
    assert "over the evaluation episodes of 1 or 2 training seeds pooled" in summary


def test_ablation_table_ci_over_seeds(summary: str) -> None:
    # paper: per-seed means 1.55, 1.56, 1.54, 1.55, 1.55: sum of squares 2e-4,
    # sqrt(2e-4 / 4 / 5) = 0.0031623, x t(4) 2.776 = 0.008778.
    assert (
        "| paper | 5 | 1.550 ± 0.009 | 1.550, 1.560, 1.540, 1.550, 1.550 |  |  | 0.600 | 0.980 |"
    ) in summary
    # fixed-order: 1.50, 1.51, 1.49, 1.50, 1.51: mean 1.502, sum of squares 2.8e-4,
    # s^2 / n = 1.4e-5, CI 2.776 x 0.0037417 = 0.010387. Paired per seed (each seed's trials
    # differ by its mean difference, the +-0.01 pattern cancels): -0.05, -0.05, -0.05, -0.05,
    # -0.04: mean -0.048, sum of squares 8e-5, s^2 / n = 4e-6, 2.776 x 0.002 = 0.005553;
    # -0.048 + 0.006 < 0: lower. (Welch over seeds, unpaired, would give -0.048 +- 0.012.)
    assert (
        "| fixed-order | 5 | 1.502 ± 0.010 | 1.500, 1.510, 1.490, 1.500, 1.510 | "
        "-0.048 ± 0.006 | **lower** | 0.600 | 0.980 |"
    ) in summary


def test_scale_table(summary: str) -> None:
    # users (500 + 520) / 2 = 510; 2000 ms / 2 episodes = 1.00 s; 5000 ms / 2 = 2.50 s.
    assert "| 10 | 510 | 1.00 | 2.50 |" in summary


def test_missing_column_exits_2_with_nothing_printed(tmp_path: "os.PathLike[str]") -> None:
    root = str(tmp_path)
    subprocess.run([sys.executable, FAKE_BEYOND, root], check=True)
    bad = os.path.join(root, "beyond", "mobility", "static", "episodes.csv")
    with open(bad) as f:
        lines = f.read().splitlines()
    with open(bad, "w") as f:  # drop the last column, norm_energy
        f.write("\n".join(",".join(line.split(",")[:-1]) for line in lines) + "\n")
    rc, out, err = run_cmd([sys.executable, BEYOND, os.path.join(root, "beyond")])
    assert rc == 2
    assert out == ""
    assert err == "beyond_summary: error: %s: missing column 'norm_energy'\n" % bad


def test_missing_timings_exits_2(tmp_path: "os.PathLike[str]") -> None:
    root = str(tmp_path)
    subprocess.run([sys.executable, FAKE_BEYOND, root], check=True)
    timings = os.path.join(root, "beyond", "timings.txt")
    os.remove(timings)
    rc, out, err = run_cmd([sys.executable, BEYOND, os.path.join(root, "beyond")])
    assert (rc, out) == (2, "")
    assert len(err.splitlines()) == 1 and "cannot read %s" % timings in err


def test_usage_exits_2() -> None:
    rc, out, err = run_cmd([sys.executable, BEYOND])
    assert rc == 2 and "usage: beyond_summary.py OUT_DIR [QUICK_DIR]" in err

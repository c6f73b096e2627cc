"""The Python 95 % CI (fwuav.stats, and the report's aggregation in fwuav.report.sweep) equals the
C++ one (src/experiments/stats.cc) on the same samples: a tiny real `fwuav sweep`, whose
sweep.csv `*_ci95` columns are compared with the CIs computed here from its per-episode
episodes.csv files. Also runs `fwuav report` on that sweep end to end.

The binary: the CLI under test (conftest.CLI: FWUAV_CLI, else the venv's `fwuav`).
"""

import csv
import os
import shutil
import subprocess

import pytest

from conftest import CLI, run_cmd
from fwuav.stats import mean_ci95

BIN = str(CLI)
needs_binary = pytest.mark.skipif(not os.access(BIN, os.X_OK), reason="no fwuav CLI at %s" % BIN)

FLEETS = (2, 6)  # U = 6 also writes steps.csv (Fig. 2)
SEEDS = 2
EVAL_EPISODES = 16  # x 2 seeds = 32 per cell: 31 dof, the Cornish-Fisher branch
ORACLE_TRIALS = 3  # x 2 seeds = 6 oracle episodes: 5 dof, the table (2.571)
METRICS = ("norm_ee", "norm_throughput", "norm_energy")
REL = 1e-12


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory: pytest.TempPathFactory) -> str:
    out = str(tmp_path_factory.mktemp("cpp_sweep") / "sweep")
    rc, _, err = run_cmd(
        [
            BIN,
            "sweep",
            "--uavs",
            ",".join(map(str, FLEETS)),
            "--train-episodes",
            "2",
            "--eval-episodes",
            str(EVAL_EPISODES),
            "--seeds",
            str(SEEDS),
            "--steps",
            "10",
            "--threads",
            "2",
            "--oracle-trials",
            str(ORACLE_TRIALS),
            "--set",
            "ddqn.batch_size=8",
            "--set",
            "ddqn.warmup_transitions=8",
            "--out",
            out,
        ],
        timeout=600,
    )
    assert rc == 0, err
    return out


def read_dicts(path: str) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pooled_episodes(sweep: str, uavs: int) -> list[dict[str, str]]:
    """episodes.csv rows of every seed of a fleet size, in seed order (as SweepCsv pools)."""
    rows: list[dict[str, str]] = []
    for k in range(SEEDS):
        rows += read_dicts(os.path.join(sweep, "u%02d" % uavs, "seed%d" % k, "episodes.csv"))
    return rows


def close(py: float, cpp: float) -> bool:
    """|py - cpp| <= 1e-12 |cpp| (exact equality when the C++ value is 0)."""
    return abs(py - cpp) <= REL * abs(cpp)


@needs_binary
def test_python_ci_equals_cpp_sweep_csv(sweep_dir: str) -> None:
    table = read_dicts(os.path.join(sweep_dir, "sweep.csv"))
    # 2 fleet sizes x (ddqn + 4 heuristics + oracle-transit + oracle) = 14 cells.
    assert len(table) == len(FLEETS) * 7
    dofs = set()
    for cell in table:
        u, s = int(cell["uavs"]), cell["strategy"]
        rows = [r for r in pooled_episodes(sweep_dir, u) if r["strategy"] == s]
        n = SEEDS * (ORACLE_TRIALS if s in ("oracle", "oracle-transit") else EVAL_EPISODES)
        assert len(rows) == n == int(cell["episodes"]), (u, s)
        dofs.add(n - 1)
        for m in METRICS:
            mean, ci, _ = mean_ci95(float(r[m]) for r in rows)
            cpp_mean, cpp_ci = float(cell[m + "_mean"]), float(cell[m + "_ci95"])
            assert close(mean, cpp_mean), (u, s, m, mean, cpp_mean)
            assert close(ci, cpp_ci), (u, s, m, ci, cpp_ci)
    assert dofs == {31, 5}  # both branches of StudentT975
    # At least one CI that is not 0 in each branch (min-radius is exactly 1 on every trial).
    nonzero = {int(c["episodes"]) for c in table if float(c["norm_ee_ci95"]) > 1e-6}
    assert nonzero == {32, 6}


@needs_binary
def test_report_aggregation_equals_cpp(sweep_dir: str, tmp_path: "os.PathLike[str]") -> None:
    """Without sweep.csv the report aggregates the episodes.csv files itself (fwuav.report.sweep):
    the same means and CIs as the C++ sweep.csv."""
    from fwuav.report.columns import METRICS as RUN_METRICS
    from fwuav.report.layout import Layout
    from fwuav.report.sweep import load_sweep

    copy = os.path.join(str(tmp_path), "nosweep")
    shutil.copytree(
        sweep_dir, copy, ignore=shutil.ignore_patterns("sweep.csv", "*.lock", "*.safetensors")
    )
    stats = load_sweep(Layout(copy))
    assert stats.source and "sweep.csv" not in stats.source
    table = read_dicts(os.path.join(sweep_dir, "sweep.csv"))
    for cell in table:
        key: tuple[int, str] = (int(cell["uavs"]), cell["strategy"])
        for m in RUN_METRICS:
            mean, ci, n = stats.stats[key][m]
            assert n == int(cell["episodes"])
            assert close(mean, float(cell[m + "_mean"])), (key, m)
            assert close(ci, float(cell[m + "_ci95"])), (key, m)


@needs_binary
def test_fwuav_report_end_to_end(sweep_dir: str) -> None:
    """`fwuav report DIR` (the program runs `python -m fwuav.report` in its environment):
    every figure and report.md, with the sweep table taken from sweep.csv."""
    figures = [
        "fig2_orbits",
        "fig3_training",
        "fig4_ee",
        "fig5_throughput",
        "fig6_energy",
        "fig7_transit",
    ]
    env = dict(os.environ)
    env.pop("FWUAV_PYTHON", None)
    p = subprocess.run(
        [BIN, "report", sweep_dir], capture_output=True, text=True, timeout=300, env=env
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [
        os.path.join(sweep_dir, "figures", f + ".png") for f in figures
    ] + [os.path.join(sweep_dir, "report.md")]
    for f in figures:
        for ext in ("png", "pdf"):
            assert os.path.getsize(os.path.join(sweep_dir, "figures", f + "." + ext)) > 1000
    with open(os.path.join(sweep_dir, "report.md")) as f:
        text = f.read()
    assert "source: `sweep.csv`" in text
    assert "Evaluation episodes per cell: 32 (oracle-transit: 6; oracle: 6)." in text
    # The ddqn cell at U = 2 is sweep.csv's mean and CI to 3 decimals.
    cell = [
        c
        for c in read_dicts(os.path.join(sweep_dir, "sweep.csv"))
        if c["uavs"] == "2" and c["strategy"] == "ddqn"
    ][0]
    assert (
        "| 2 | %.3f ± %.3f |" % (float(cell["norm_ee_mean"]), float(cell["norm_ee_ci95"])) in text
    )

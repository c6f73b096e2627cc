"""Shared paths and fixtures of the Python tests: ``bash scripts/test.sh`` runs them with the
venv's interpreter, in which the fwuav wheel of this checkout is installed (scripts/venv.sh).

The package under test is the installed one (``import fwuav``); FWUAV_PYTHON_BUILD=DIR puts a
build tree's package first instead (``build/<preset>/python``, for development). The CLI under
test is FWUAV_CLI, else the ``fwuav`` program beside this interpreter (the venv's bin/), so the
extension and the CLI come from one build.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
if os.environ.get("FWUAV_PYTHON_BUILD"):
    sys.path.insert(1, os.environ["FWUAV_PYTHON_BUILD"])
CLI = Path(os.environ.get("FWUAV_CLI") or Path(sys.executable).parent / "fwuav")

REPORT = [sys.executable, "-m", "fwuav.report"]
FAKE_RUNS = os.path.join(HERE, "make_fake_runs.py")

Result = tuple[int, str, str]


def run_cmd(args: list[str], timeout: float = 300, env: dict | None = None) -> Result:
    """(exit status, stdout, stderr) of a command."""
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


def run_plot(*args: str) -> Result:
    """``python -m fwuav.report ARGS`` under this interpreter."""
    return run_cmd(REPORT + list(args))


@pytest.fixture(scope="session")
def fake_runs(tmp_path_factory: pytest.TempPathFactory) -> str:
    """A folder with make_fake_runs.py's one/ (one seed) and two/ (--seeds 2)."""
    root = str(tmp_path_factory.mktemp("fwuav_plot_test_"))
    subprocess.run([sys.executable, FAKE_RUNS, os.path.join(root, "one")], check=True)
    subprocess.run(
        [sys.executable, FAKE_RUNS, os.path.join(root, "two"), "--seeds", "2"], check=True
    )
    return root


@pytest.fixture(scope="session")
def cli() -> Callable[..., subprocess.CompletedProcess]:
    """Runs the fwuav CLI; fails the test if it exits non-zero (unless check=False)."""
    if not CLI.is_file():
        pytest.skip(f"no CLI binary at {CLI}")

    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
        return subprocess.run([str(CLI), *args], capture_output=True, text=True, check=check)

    return run


def load_example(name: str) -> ModuleType:
    """examples/python/NAME.py imported as the module NAME (registered in sys.modules, so that
    pickling by reference, as RLlib's remote env runners do, finds it)."""
    path = os.path.join(REPO, "examples", "python", name + ".py")
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def read_csv(path: Path) -> list[dict]:
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="session")
def heuristic_rows(cli, tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    """episodes.csv of `fwuav simulate --strategy all --uavs 3 --episodes 2 --seed 4 --steps 20`
    (one thread): the CLI's rows the Python envs' totals are checked against."""
    out = tmp_path_factory.mktemp("heuristic_rows")
    cli(
        "simulate",
        "--strategy",
        "all",
        "--uavs",
        "3",
        "--episodes",
        "2",
        "--seed",
        "4",
        "--steps",
        "20",
        "--out",
        str(out),
        "--threads",
        "1",
    )
    rows = read_csv(out / "episodes.csv")
    import fwuav.policies

    assert {r["strategy"] for r in rows} == set(fwuav.policies.HEURISTICS)
    return rows

"""Shared paths and fixtures of the Python tests: run `python3 -m pytest -q tests/python` from
the repository root (scripts/test.sh does).

sys.path gets, unless they are importable already: fwuav from ``build/release/python`` (the
package with its compiled extension; override with FWUAV_PYTHON_BUILD), else the source
``python/`` folder (the pure-Python modules: report, statistics, figures); PettingZoo and
Gymnasium from the sibling ``shared/python`` folder of the checkout (override with
FWUAV_SHARED_PYTHON).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Callable, List, Optional, Tuple

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PYTHON_DIR = os.path.join(REPO, "python")
SHARED = Path(os.environ.get("FWUAV_SHARED_PYTHON", Path(REPO).parent / "shared" / "python"))
BUILD = Path(os.environ.get("FWUAV_PYTHON_BUILD", Path(REPO) / "build" / "release" / "python"))
CLI = Path(os.environ.get("FWUAV_CLI", Path(REPO) / "build" / "release" / "src" / "cli" / "fwuav"))

# Right after sys.path[0] (this folder), in order of preference: the built package (with its
# extension), the source modules as a fallback, then PettingZoo and Gymnasium.
for folder in reversed([str(BUILD), PYTHON_DIR, str(SHARED)]):
    if os.path.isdir(folder):
        if folder in sys.path:
            sys.path.remove(folder)
        sys.path.insert(1, folder)

PLOT = os.path.join(REPO, "scripts", "fwuav_plot.py")
BEYOND = os.path.join(REPO, "scripts", "beyond_summary.py")
FAKE_RUNS = os.path.join(HERE, "make_fake_runs.py")
FAKE_BEYOND = os.path.join(HERE, "make_fake_beyond.py")

Result = Tuple[int, str, str]


def run_cmd(args: List[str], timeout: float = 300, env: Optional[dict] = None) -> Result:
    """(exit status, stdout, stderr) of a command."""
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


def run_plot(*args: str) -> Result:
    """scripts/fwuav_plot.py ARGS under this interpreter."""
    return run_cmd([sys.executable, PLOT] + list(args))


@pytest.fixture(scope="session")
def fake_runs(tmp_path_factory: pytest.TempPathFactory) -> str:
    """A folder with make_fake_runs.py's one/ (one seed) and two/ (--seeds 2)."""
    root = str(tmp_path_factory.mktemp("fwuav_plot_test_"))
    subprocess.run([sys.executable, FAKE_RUNS, os.path.join(root, "one")], check=True)
    subprocess.run([sys.executable, FAKE_RUNS, os.path.join(root, "two"), "--seeds", "2"],
                   check=True)
    return root


@pytest.fixture(scope="session")
def cli() -> Callable[..., subprocess.CompletedProcess]:
    """Runs the fwuav CLI; fails the test if it exits non-zero (unless check=False)."""
    if not CLI.is_file():
        pytest.skip(f"no CLI binary at {CLI}")

    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
        return subprocess.run([str(CLI), *args], capture_output=True, text=True, check=check)

    return run


def read_csv(path: Path) -> List[dict]:
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))

"""Shared paths and fixtures of the Python tests (run: PYTHONPATH=python python3 -m pytest
-q tests/python from the repository root; this file also puts python/ on sys.path)."""

import os
import subprocess
import sys
from typing import List, Tuple

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PYTHON_DIR = os.path.join(REPO, "python")
if PYTHON_DIR not in sys.path:
    sys.path.insert(0, PYTHON_DIR)

PLOT = os.path.join(REPO, "scripts", "fwuav_plot.py")
BEYOND = os.path.join(REPO, "scripts", "beyond_summary.py")
FAKE_RUNS = os.path.join(HERE, "make_fake_runs.py")
FAKE_BEYOND = os.path.join(HERE, "make_fake_beyond.py")

Result = Tuple[int, str, str]


def run_cmd(args: List[str], timeout: float = 300, env: dict = None) -> Result:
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

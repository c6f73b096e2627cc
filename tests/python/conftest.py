"""pytest set-up for fwuav's Python tests.

Imports PettingZoo and Gymnasium from the sibling ``shared/python`` folder of the checkout
(override with FWUAV_SHARED_PYTHON) and fwuav from ``build/release/python`` (override with
FWUAV_PYTHON_BUILD), unless they are importable already.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Callable, List

import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("FWUAV_SHARED_PYTHON", REPO.parent / "shared" / "python"))
BUILD = Path(os.environ.get("FWUAV_PYTHON_BUILD", REPO / "build" / "release" / "python"))
CLI = Path(os.environ.get("FWUAV_CLI", REPO / "build" / "release" / "src" / "cli" / "fwuav"))

for folder in (SHARED, BUILD):
    if folder.is_dir() and str(folder) not in sys.path:
        sys.path.insert(0, str(folder))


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

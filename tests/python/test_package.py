"""The installed fwuav package: light modules import without numpy/matplotlib, the report is the
installed package's module (no source tree needed), one line naming the extra when matplotlib is
missing, and the CLI's `report` runs in the interpreter of its own environment."""

from __future__ import annotations

import os
import sys
import sysconfig
from pathlib import Path

import pytest

from conftest import CLI, REPORT, run_cmd

LIGHT_MODULES = [
    "fwuav",
    "fwuav.report",
    "fwuav.stats",
    "fwuav.csvio",
    "fwuav.errors",
    "fwuav.strategies",
]


def test_light_modules_import_neither_numpy_nor_matplotlib() -> None:
    code = (
        "import sys\nimport " + ", ".join(LIGHT_MODULES) + "\n"
        "heavy = [m for m in sys.modules if m.split('.')[0] in ('numpy', 'matplotlib')"
        " or m.startswith('fwuav.report.') and m != 'fwuav.report.cli']\nprint(heavy)\n"
    )
    rc, out, err = run_cmd([sys.executable, "-c", code])
    assert (rc, out.strip()) == (0, "[]"), err


@pytest.fixture(scope="module")
def eval_folder(fake_runs: str) -> str:
    return os.path.join(fake_runs, "one", "eval06")


@pytest.mark.skipif(bool(os.environ.get("FWUAV_PYTHON_BUILD")), reason="a build tree's package")
def test_the_package_is_installed_not_the_source_tree() -> None:
    rc, out, err = run_cmd(
        [sys.executable, "-c", "import fwuav.report; print(fwuav.report.__file__)"]
    )
    assert rc == 0, err
    site = Path(sysconfig.get_paths()["purelib"]).resolve()
    package = Path(out.strip()).resolve().parent.parent
    assert package == site / "fwuav"
    assert (package / "py.typed").is_file()
    assert (package / "_core.pyi").is_file()


def test_cli_report_runs_its_environments_interpreter(eval_folder: str, tmp_path: Path) -> None:
    """The venv's `fwuav report`, from a folder outside the checkout and with no PYTHONPATH:
    the same figures as `python -m fwuav.report` of this interpreter."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "FWUAV_PYTHON")}
    a = run_cmd([str(CLI), "plot", eval_folder, "--out", str(tmp_path / "a")], env=env)
    b = run_cmd(REPORT + [eval_folder, "--out", str(tmp_path / "b")])
    assert a[0] == b[0] == 0, (a[2], b[2])
    assert a[1].replace(str(tmp_path / "a"), "OUT") == b[1].replace(str(tmp_path / "b"), "OUT")
    expected = sorted(
        f"{f}.{e}" for f in ("fig4_ee", "fig5_throughput", "fig6_energy") for e in ("png", "pdf")
    )
    assert sorted(os.listdir(tmp_path / "a")) == sorted(os.listdir(tmp_path / "b")) == expected


def test_cli_report_names_a_missing_interpreter(eval_folder: str) -> None:
    env = dict(os.environ, FWUAV_PYTHON="/nonexistent/python3")
    rc, _, err = run_cmd([str(CLI), "report", eval_folder], env=env)
    assert rc == 1
    assert err.strip().endswith(
        "cannot run /nonexistent/python3 for the report: No such file or directory "
        "(set FWUAV_PYTHON to an interpreter with the fwuav package)"
    )


@pytest.mark.parametrize("missing", ["matplotlib", "scipy"])
def test_missing_plotting_or_statistics_names_the_extra(eval_folder: str, missing: str) -> None:
    code = (
        f"import sys; sys.modules[{missing!r}] = None; from fwuav.report import main; "
        f"sys.exit(main([{eval_folder!r}]))"
    )
    rc, out, err = run_cmd([sys.executable, "-c", code])
    assert (rc, out) == (1, "")
    assert err.startswith(
        f"fwuav plot: error: the report needs numpy, matplotlib and scipy (import of {missing} "
    )
    assert err.endswith("install them with pip install 'fwuav[report]'\n")


def test_usage_error_exits_2() -> None:
    rc, out, err = run_cmd(REPORT)
    assert rc == 2 and "usage: fwuav plot" in err


def test_csv_headers_are_the_clis() -> None:
    """fwuav.csvio's column tuples (for modules that import without the extension) are the
    headers the C++ writes (output.h, train.h, sweep_results.h, exported by the extension)."""
    import fwuav._core
    from fwuav import csvio

    headers = fwuav._core.csv_headers()
    assert headers["episodes"].split(",") == list(csvio.EPISODES_COLUMNS)
    assert headers["steps"].split(",") == list(csvio.STEPS_COLUMNS)
    assert headers["training"].split(",") == list(csvio.TRAINING_COLUMNS)
    assert headers["sweep"].split(",") == list(csvio.SWEEP_COLUMNS)

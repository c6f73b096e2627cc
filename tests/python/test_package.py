"""The fwuav package's entry points: importable without numpy/matplotlib (or any compiled
extension), `python3 -m fwuav.report` equals the scripts/fwuav_plot.py shim, and the
re-exec under /usr/bin/python3 for an interpreter that lacks numpy/matplotlib."""

import os
import shutil
import sys

import pytest

from conftest import PLOT, PYTHON_DIR, run_cmd

LIGHT_MODULES = ["fwuav", "fwuav.report", "fwuav.stats", "fwuav.csvio", "fwuav.errors",
                 "fwuav.strategies", "fwuav.bootstrap"]


def env_with_package(**extra: str) -> dict:
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR)
    env.pop("FWUAV_PLOT_REEXEC", None)
    env.update(extra)
    return env


def test_light_modules_import_neither_numpy_nor_matplotlib() -> None:
    code = ("import sys\nimport " + ", ".join(LIGHT_MODULES) + "\n"
            "heavy = [m for m in ('numpy', 'matplotlib', 'fwuav.figures', 'fwuav.runs')"
            " if m in sys.modules]\nprint(heavy)\n")
    rc, out, err = run_cmd([sys.executable, "-c", code], env=env_with_package())
    assert (rc, out.strip()) == (0, "[]"), err


@pytest.fixture(scope="module")
def eval_folder(fake_runs: str) -> str:
    return os.path.join(fake_runs, "one", "eval06")


def test_module_entry_point_equals_shim(eval_folder: str, tmp_path: "os.PathLike[str]") -> None:
    out_a, out_b = os.path.join(str(tmp_path), "a"), os.path.join(str(tmp_path), "b")
    a = run_cmd([sys.executable, PLOT, eval_folder, "--out", out_a])
    b = run_cmd([sys.executable, "-m", "fwuav.report", eval_folder, "--out", out_b],
                env=env_with_package())
    assert a[0] == b[0] == 0, (a[2], b[2])
    assert a[1].replace(out_a, "OUT") == b[1].replace(out_b, "OUT")
    assert a[2] == b[2]
    assert sorted(os.listdir(out_a)) == sorted(os.listdir(out_b)) == sorted(
        "%s.%s" % (f, e) for f in ("fig4_ee", "fig5_throughput", "fig6_energy")
        for e in ("png", "pdf"))


def test_usage_error_exits_2() -> None:
    rc, out, err = run_cmd([sys.executable, "-m", "fwuav.report"], env=env_with_package())
    assert rc == 2 and "usage: fwuav plot" in err


needs_system_python = pytest.mark.skipif(not os.path.exists("/usr/bin/python3"),
                                         reason="no /usr/bin/python3 to re-run under")


def python_without_site(tmp_path: "os.PathLike[str]") -> str:
    """A copy of this interpreter (another path than /usr/bin/python3); with -S it does not
    see dist-packages, so numpy and matplotlib do not import, like a bare venv or pyenv."""
    copy = os.path.join(str(tmp_path), "python3-copy")
    shutil.copy(os.path.realpath(sys.executable), copy)
    rc, _, _ = run_cmd([copy, "-S", "-c", "import numpy"])
    if rc == 0:
        pytest.skip("numpy imports even without site-packages")
    return copy


@needs_system_python
def test_reexec_under_system_python(eval_folder: str, tmp_path: "os.PathLike[str]") -> None:
    py = python_without_site(tmp_path)
    out_dir = os.path.join(str(tmp_path), "figs")
    env = env_with_package()
    env.pop("PYTHONPATH")   # the shim finds the package itself; the re-exec passes it on
    rc, out, err = run_cmd([py, "-S", PLOT, eval_folder, "--out", out_dir], env=env)
    assert rc == 0, err
    assert out.splitlines() == [os.path.join(out_dir, f + ".png")
                                for f in ("fig4_ee", "fig5_throughput", "fig6_energy")]


@needs_system_python
def test_no_second_reexec(eval_folder: str, tmp_path: "os.PathLike[str]") -> None:
    py = python_without_site(tmp_path)
    rc, out, err = run_cmd([py, "-S", PLOT, eval_folder],
                           env=env_with_package(FWUAV_PLOT_REEXEC="1"))
    assert rc == 1
    assert err == ("fwuav plot: error: cannot import numpy/matplotlib (No module named "
                   "'numpy'); install the Debian packages python3-numpy and "
                   "python3-matplotlib\n")

"""Run the plotting commands under a Python that has numpy and matplotlib.

The Debian matplotlib/numpy live in /usr/lib/python3/dist-packages; a python3 from pyenv/venv
earlier in PATH does not see them. ``ensure_plotting_python`` re-runs the command as
``/usr/bin/python3 -m fwuav.report ARGS`` then (once: FWUAV_PLOT_REEXEC guards against a loop).
Standard library only.
"""

import os
import sys
from typing import List, Optional

from fwuav.errors import PROG

SYSTEM_PYTHON = "/usr/bin/python3"
REEXEC_ENV = "FWUAV_PLOT_REEXEC"


def _package_parent() -> str:
    """The folder holding the fwuav package (python/ in the source tree)."""
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def ensure_plotting_python(args: Optional[List[str]] = None) -> None:
    """Return if numpy and matplotlib import; else exec SYSTEM_PYTHON -m fwuav.report ``args``
    (default sys.argv[1:]) with the package on PYTHONPATH, or exit 1 with a one-line message
    if that is not possible (no SYSTEM_PYTHON, already it, or already re-executed)."""
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
        return
    except ImportError as exc:
        err = exc
    if (os.environ.get(REEXEC_ENV) != "1" and os.path.exists(SYSTEM_PYTHON)
            and os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON)):
        os.environ[REEXEC_ENV] = "1"
        path = os.environ.get("PYTHONPATH")
        os.environ["PYTHONPATH"] = _package_parent() + (os.pathsep + path if path else "")
        argv = sys.argv[1:] if args is None else args
        sys.stdout.flush()
        sys.stderr.flush()
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, "-m", "fwuav.report"] + argv)
    sys.stderr.write("%s: error: cannot import numpy/matplotlib (%s); install the Debian "
                     "packages python3-numpy and python3-matplotlib\n" % (PROG, err))
    sys.exit(1)

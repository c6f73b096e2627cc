#!/usr/bin/env python3
"""fwuav figure and report generator (paper Figs. 2-6, SPEC §8): a shim for fwuav.report.

Usage: python3 scripts/fwuav_plot.py DIR [--out OUTDIR] [--report]
The code is the package python/fwuav (``python3 -m fwuav.report``, see its docstring); the
fwuav binary's ``plot`` and ``report`` commands run this file.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))

from fwuav.report import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())

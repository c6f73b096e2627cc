"""``python -m fwuav.report DIR [--out OUTDIR] [--report]``: see ``fwuav.report.cli``."""

import sys

from fwuav.report.cli import main

sys.exit(main())

"""The command line of ``fwuav plot`` / ``fwuav report``: figures and report of a fwuav run folder.

Usage: python3 -m fwuav.report DIR [--out OUTDIR] [--report]
       (or the fwuav program's ``plot`` and ``report`` commands, which run this module in the
       interpreter of the environment fwuav is installed in)

DIR is a train folder (training.csv), an evaluation folder (episodes.csv, steps.csv) or a
sweep folder (sweep.csv plus u02/, u04/, ... subfolders, optionally with seed*/ below, and
further learners' folders below those: uNN/ddqn-improved/, or a Python learner's uNN/NAME/
written by fwuav.evaluate and fwuav.TrainingLog). Every strategy that is neither a heuristic
nor an oracle is a learner: drawn in the figures, a column of the sweep table, and in the claims
check the paper's claims about DDQN for ddqn, its own rows "N (NAME)" for any other.
Figures go to OUTDIR (default DIR/figures) as PNG (200 dpi) and PDF:
  fig2_orbits      3D orbits of 6 UAVs over one episode (ddqn) from steps.csv
  fig3_training    normalised EE per training episode (U = 10 or nearest)
  fig4_ee, fig5_throughput, fig6_energy
                   normalised EE / throughput / energy vs fleet size, mean +- 95 % CI
  fig7_transit     mean radius and height against t per strategy (steps.csv with ddqn rows)
--report writes DIR/report.md: configuration, figures, sweep table, claims check.

A figure whose input is absent is skipped with a warning on stderr. Exit status: 0 success;
2 bad input (DIR has none of the known files, a file is unreadable or malformed, or rows of a
fleet size are not on the same trials as the others': another evaluation seed or
configuration), with a one-line message naming the path; 1 other failure.

Importing this module needs neither numpy nor matplotlib: ``main`` first makes sure they (and
scipy, for the claims' t-tests) import (exit 1 with the pip command that installs them, the
``report`` extra), then loads the modules that use them.
"""

import argparse
import os
import sys

from fwuav.errors import PROG, InputError, error_line, warn


def parse_args(argv: list[str]) -> argparse.Namespace:
    """The command line (argparse exits 2 on a usage error)."""
    ap = argparse.ArgumentParser(prog=PROG, description="Figures and report for fwuav runs.")
    ap.add_argument("dir", metavar="DIR", help="train, evaluation or sweep folder")
    ap.add_argument("--out", metavar="OUTDIR", help="figure folder (default DIR/figures)")
    ap.add_argument("--report", action="store_true", help="also write DIR/report.md")
    return ap.parse_args(argv)


def run(argv: list[str]) -> int:
    """Read DIR, write the figures (and report.md); raises InputError on bad input."""
    from fwuav.report import figures as fg
    from fwuav.report.flights import ORBIT_U, load_orbits, load_transit
    from fwuav.report.layout import Layout
    from fwuav.report.markdown import write_report
    from fwuav.report.sweep import load_sweep
    from fwuav.report.training import TRAIN_U, load_training
    from fwuav.strategies import LEARNED

    a = parse_args(argv)
    root = a.dir
    if not os.path.isdir(root):
        raise InputError("%s: not a directory" % root)
    layout = Layout(root)
    if layout.empty():
        raise InputError("%s: no training.csv, episodes.csv, steps.csv or sweep.csv found" % root)
    outdir = a.out or os.path.join(root, "figures")
    fg.setup_matplotlib()
    figures = {}

    # Read everything first, so that bad input fails before any file is written.
    tracks, orbit_info = load_orbits(layout)
    tr = load_training(layout)
    if tr is not None and not len(tr.episodes):
        tr = None
    stats = load_sweep(layout)
    transit = load_transit(layout)

    if tracks and orbit_info:
        if orbit_info["strategy"] != LEARNED:
            warn(
                "fig2_orbits: no ddqn rows in any steps.csv; showing strategy '%s' from %s"
                % (orbit_info["strategy"], orbit_info["path"])
            )
        if orbit_info["total_uavs"] < ORBIT_U:
            warn("fig2_orbits: only %d UAVs in %s" % (orbit_info["total_uavs"], orbit_info["path"]))
        figures["fig2_orbits"] = fg.fig_orbits(tracks, orbit_info, outdir)
    else:
        warn("fig2_orbits skipped: no steps.csv with rows under %s" % root)

    if tr is not None:
        if tr.uavs is not None and tr.uavs != TRAIN_U:
            warn("fig3_training: no U = %d training run; using U = %d" % (TRAIN_U, tr.uavs))
        figures["fig3_training"] = fg.fig_training(tr, outdir)
    else:
        warn("fig3_training skipped: no training.csv with rows under %s" % root)

    if stats.stats:
        if "sweep.csv" not in layout.top:
            warn("no sweep.csv in %s; figs 4-6 aggregate episodes.csv" % root)
        for metric, name in (
            ("norm_ee", "fig4_ee"),
            ("norm_throughput", "fig5_throughput"),
            ("norm_energy", "fig6_energy"),
        ):
            figures[name] = fg.fig_sweep(stats, metric, outdir, name)
    else:
        warn(
            "fig4_ee, fig5_throughput, fig6_energy skipped: no sweep.csv or episodes.csv "
            "under %s" % root
        )

    if transit is not None:
        figures["fig7_transit"] = fg.fig_transit(transit, outdir)
    else:
        warn("fig7_transit skipped: no steps.csv with ddqn rows under %s" % root)

    for name in figures:
        print(os.path.join(outdir, name + ".png"))
    if a.report:
        print(write_report(root, layout, stats, tr, orbit_info, figures, outdir))
    return 0


def require_plotting() -> None:
    """Exit 1 with one line naming the fix when numpy, matplotlib or scipy does not import."""
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
        import scipy  # noqa: F401
    except ImportError as exc:
        sys.stderr.write(
            "%s: error: the report needs numpy, matplotlib and scipy (%s) in %s; install them with "
            "pip install 'fwuav[report]'\n" % (PROG, exc, sys.executable)
        )
        sys.exit(1)


def main(argv: list[str] | None = None) -> int:
    """Entry point: exit status 0, 1 (other failure) or 2 (bad input, one line on stderr)."""
    args = sys.argv[1:] if argv is None else argv
    require_plotting()
    try:
        return run(args)
    except InputError as exc:
        sys.stderr.write(error_line(exc))
        return 2
    except KeyboardInterrupt:
        return 1

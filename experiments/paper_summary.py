#!/usr/bin/env python3
"""Markdown tables of the paper-protocol run (issue 13; docs/results-paper.md): the cost of
every job, the oracles on their trials, and the paper run beside the quick preset's.

Usage: paper_summary.py PAPER_DIR [QUICK_DIR] > summary.md

PAPER_DIR: a `fwuav sweep --preset paper` folder (docs/data/paper: uNN/ jobs with timing.json,
optionally oracle/uNN/ from `experiments/paper_run.sh oracle`). QUICK_DIR: a quick-preset sweep
(runs/quick) for the side-by-side table. Runs on partial data (the fleet sizes finished so
far). Exit status 2 with a one-line message naming the path on bad input; nothing is printed
then.
"""

import glob
import os
import sys
from typing import Any

from fwuav.csvio import read_json
from fwuav.errors import InputError, summary_main
from fwuav.report.layout import Layout
from fwuav.report.sweep import SweepStats, load_sweep
from fwuav.report.trials import oracle_ratios
from fwuav.strategies import ENERGY_SAVING, IMPROVED, LEARNED, ORACLE, ORACLE_TRANSIT, RANDOM_WALK

PROG = "paper_summary"
USAGE = "paper_summary.py PAPER_DIR [QUICK_DIR] > summary.md"
TIMING_KEYS = (
    "cpu",
    "threads",
    "train_s",
    "train_s_per_episode",
    "eval_s",
    "train_episodes_run",
    "resumed_from_episode",
    "peak_rss_kib",
)


def timings(root: str) -> list[tuple[int, str, dict[str, Any]]]:
    """(U, job folder relative to root, timing.json) of every job, by U."""
    out = []
    for u, p in Layout(root).leaves_with("timing.json"):
        t = read_json(p)
        missing = [k for k in TIMING_KEYS if not isinstance(t, dict) or k not in t]
        if missing:
            raise InputError("%s: missing %s" % (p, ", ".join(missing)))
        out.append((u, os.path.relpath(os.path.dirname(p), root), t))
    return sorted(out, key=lambda x: (x[0], x[1]))


def cost_table(root: str) -> list[str]:
    rows = timings(root)
    if not rows:
        return ["No job has a timing.json yet."]
    lines = [
        "| U | job | CPU | threads | episodes trained here (resumed from) | training s | "
        "s / episode | evaluation s | peak RSS MiB |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for u, job, t in rows:
        lines.append(
            "| %d | %s | %s | %d | %d (%d) | %.0f | %.2f | %.0f | %.0f |"
            % (
                u,
                job,
                t["cpu"],
                t["threads"],
                t["train_episodes_run"],
                t["resumed_from_episode"],
                t["train_s"],
                t["train_s_per_episode"],
                t["eval_s"],
                t["peak_rss_kib"] / 1024.0,
            )
        )
    lines.append(
        "| all | %d jobs | | | | %.0f | | %.0f | %.0f (max) |"
        % (
            len(rows),
            sum(t["train_s"] for _, _, t in rows),
            sum(t["eval_s"] for _, _, t in rows),
            max(t["peak_rss_kib"] for _, _, t in rows) / 1024.0,
        )
    )
    return lines


def oracle_table(root: str) -> list[str]:
    oracle_files = sorted(glob.glob(os.path.join(root, "oracle", "u[0-9]*", "episodes.csv")))
    if not oracle_files:
        return []
    jobs = sorted(glob.glob(os.path.join(root, "u[0-9]*", "episodes.csv")))
    lines = ["| U | trials | ddqn % of oracle-transit | ddqn % of oracle |", "|---|---|---|---|"]
    by_ref = {
        ref: oracle_ratios(jobs + oracle_files, ref).get(LEARNED, {})
        for ref in (ORACLE_TRANSIT, ORACLE)
    }
    fleets = sorted(set(by_ref[ORACLE_TRANSIT]) | set(by_ref[ORACLE]))
    if not fleets:
        return [
            "No trial of %s matches a job's (evaluation seed, configuration): run "
            "`experiments/paper_run.sh oracle`, which takes the jobs' evaluation seeds."
            % os.path.join(root, "oracle")
        ]
    for u in fleets:
        cells = []
        for ref in (ORACLE_TRANSIT, ORACLE):
            m = by_ref[ref].get(u)
            cells.append("%.1f ± %.1f" % (100 * m.mean, 100 * m.ci95) if m else "n/a")
        n = max(by_ref[r][u].n for r in by_ref if u in by_ref[r])
        lines.append("| %d | %d | %s | %s |" % (u, n, cells[0], cells[1]))
    return lines


def _cell(st: SweepStats, u: int, s: str) -> str:
    m, ci, n = st.get(u, s, "norm_ee")
    return "%.3f ± %.3f" % (m, ci) if n else "–"


def side_by_side(paper: SweepStats, quick: SweepStats | None) -> list[str]:
    cols: list[tuple[str, SweepStats, str]] = [
        ("paper run: ddqn", paper, LEARNED),
        ("paper run: energy-saving", paper, ENERGY_SAVING),
        ("paper run: random-walk", paper, RANDOM_WALK),
    ]
    if quick is not None:
        cols += [
            ("quick: ddqn", quick, LEARNED),
            ("quick: ddqn-improved", quick, IMPROVED),
            ("quick: energy-saving", quick, ENERGY_SAVING),
        ]
    cols = [c for c in cols if c[1].has(c[2])]
    fleets = paper.fleets()
    lines = ["| U | " + " | ".join(c[0] for c in cols) + " |", "|---|" + "---|" * len(cols)]
    for u in fleets:
        lines.append("| %d | %s |" % (u, " | ".join(_cell(st, u, s) for _, st, s in cols)))
    return lines


def quick_cost(quick_dir: str) -> list[str]:
    """Training seconds of the quick sweep's jobs per learner (from their timing.json)."""
    per: dict[str, list[float]] = {}
    for _u, job, t in timings(quick_dir):
        learner = job.split(os.sep)[1] if os.sep in job else "ddqn"
        per.setdefault(learner, []).append(float(t["train_s"]))
    return [
        "- quick sweep, learner `%s`: %.0f s of training over %d jobs" % (k, sum(v), len(v))
        for k, v in sorted(per.items())
    ]


def summary(paper_dir: str, quick_dir: str | None = None) -> str:
    for d in [paper_dir] + ([quick_dir] if quick_dir else []):
        if not os.path.isdir(d):
            raise InputError("%s: no such folder" % d)
    layout = Layout(paper_dir)
    if not layout.fleets:
        raise InputError("%s: no finished uNN/ job" % paper_dir)
    paper = load_sweep(layout)
    quick = load_sweep(Layout(quick_dir)) if quick_dir else None
    text = ["## Cost of every job", ""] + cost_table(paper_dir)
    orc = oracle_table(paper_dir)
    if orc:
        text += [
            "",
            "## The ddqn against the oracles (their trials, per-trial ratio ± 95 % CI over trials)",
            "",
        ] + orc
    text += [
        "",
        "## Normalised EE: the paper's protocol beside the quick preset "
        "(mean ± 95 % CI over evaluation trials)",
        "",
    ] + side_by_side(paper, quick)
    if quick_dir:
        text += [""] + quick_cost(quick_dir)
    return "\n".join(text) + "\n"


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 2))

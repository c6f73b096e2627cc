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
from fwuav.report.trials import TrialTable, oracle_ratios
from fwuav.report.verdicts import Paired, grade_per_u, paired_test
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


def episode_files(root: str) -> list[str]:
    """The episodes.csv of every job of a sweep folder (uNN/, its seedK/ and learners' folders)."""
    return [p for _, p in Layout(root).leaves_with("episodes.csv")]


def paired_presets(paper_dir: str, quick_dir: str) -> list[str]:
    """Per U, the paper run's ddqn minus the quick sweep's ddqn and ddqn-improved on the trials
    both flew (the quick sweep's evaluation trials are the first of the paper run's: same seed,
    same world; ``fwuav.report.trials``), paired per trial, ± 95 % CI over those trials, with
    the verdict Holm-corrected over the fleet sizes (``fwuav.report.verdicts``): one trained
    policy per preset and U, so a CI over trials, not over training seeds."""
    paper = TrialTable(episode_files(paper_dir), ["norm_ee"])
    quick = TrialTable(episode_files(quick_dir), ["norm_ee"])
    cols = [s for s in (LEARNED, IMPROVED) if s in quick.strategies()]
    tests: dict[str, dict[int, Paired]] = {}
    for s in cols:
        diffs: dict[int, list[float]] = {}
        for per in quick.rows.values():
            for trial, values in per.get(s, []):
                other = paper.value(LEARNED, trial, "norm_ee")
                if other is not None:
                    diffs.setdefault(trial[-2], []).append(other - values["norm_ee"])
        tests[s] = {u: paired_test(d) for u, d in sorted(diffs.items())}
    if not any(tests.values()):
        return ["No trial of %s is one of %s's." % (quick_dir, paper_dir)]
    graded = {s: grade_per_u(t) for s, t in tests.items()}
    head = " | ".join("paper ddqn − quick %s (verdict)" % s for s in cols)
    lines = ["| U | shared trials | %s |" % head, "|---|---|" + "---|" * len(cols)]
    for u in sorted({u for t in tests.values() for u in t}):
        cells = []
        for s in cols:
            g = graded[s].get(u)
            cells.append(
                "%+.3f ± %.3f (%s)" % (g.test.mean, g.test.ci95, VERDICT_WORD[g.verdict])
                if g
                else "–"
            )
        n = max(t[u].n for t in tests.values() if u in t)
        lines.append("| %d | %d | %s |" % (u, n, " | ".join(cells)))
    return lines


# A paired difference paper - quick that is significantly > 0 means the paper run is higher.
VERDICT_WORD = {"yes": "paper higher", "no": "paper lower", "tied": "tied"}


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
        text += [
            "",
            "## The paper's protocol against the quick preset, paired on their shared trials",
            "",
        ] + paired_presets(paper_dir, quick_dir)
        text += [""] + quick_cost(quick_dir)
    return "\n".join(text) + "\n"


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 2))

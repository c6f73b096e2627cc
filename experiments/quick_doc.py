#!/usr/bin/env python3
"""Regenerates the generated parts of docs/results.md from the committed data.

Usage: quick_doc.py DOC DATA_DIR

DATA_DIR (docs/data) holds the small files of the runs below, each in the layout its command
wrote: quick/ (the quick sweep, §1; run `fwuav report DATA_DIR/quick --out docs/figures` first:
it writes quick/report.md), paper/ (the paper-protocol sweep, whose U = 10 training curve is
§2), beyond/ (experiments/beyond_paper.sh, §3), oracle-strength/ (experiments/
oracle_strength.sh, §3), energy-saving-radius/ (§4) and improved/eval/
(experiments/improved_eval.sh, §5). This script writes into DOC, between the markers
``<!-- generated: NAME -->`` ... ``<!-- end generated: NAME -->`` (as
experiments/paper_doc.py does for docs/results-paper.md):

- figures, sweep-table, claims: quick/report.md's sections; cost: the quick sweep's jobs'
  timing.json (experiments/paper_summary.py's cost table);
- training-curve: experiments/training_summary.py's table and sentences of paper/u10/ in blocks of
  50 episodes;
- beyond-oracle, mobility, ablation, scale: experiments/beyond_summary.py's tables (the oracle
  rows from the quick sweep);
- oracle-strength: experiments/oracle_strength_summary.py's table;
- improved-main, improved-seeds, improved-ablation, improved-cost: experiments/
  improved_summary.py's tables;
- energy-saving-radius: the energy-saving orbit's radius per fleet size (§4) from
  energy-saving-radius/uNN/steps.csv (`fwuav simulate --strategy energy-saving --steps 1
  --log-steps`);
- transit: the mean orbit radius and height of the learners and oracle-transit at a few t in
  the quick sweep's logged evaluation episode (Fig. 7's data).

A run not committed in full (no quick/sweep.csv, no beyond/summary.md) leaves its sections as DOC
has them. Everything outside the markers is DOC's own prose. DOC is replaced atomically; exit
status 2 with a one-line message on bad input, DOC untouched then.
"""

import os
import sys

import beyond_summary
import improved_summary
import oracle_strength_summary
import paper_summary
import training_summary
from paper_doc import report_sections, splice

from fwuav.csvio import read_records, write_text_atomically
from fwuav.errors import InputError, summary_main
from fwuav.report.flights import load_transit
from fwuav.report.layout import Layout
from fwuav.stats import sample_mean
from fwuav.strategies import ENERGY_SAVING, LEARNED, ORACLE_TRANSIT

PROG = "quick_doc"
USAGE = "quick_doc.py DOC DATA_DIR"
RUNS = (
    "paper",
    "oracle-strength",
    os.path.join("improved", "eval"),
    "energy-saving-radius",
)
TRANSIT_T = (35, 50, 100, 250)  # the timesteps of the transit table


def without_heading(lines: list[str]) -> str:
    """A beyond_summary table without its ``## `` heading (DOC has its own)."""
    text = "\n".join(line for line in lines if not line.lstrip("\n").startswith("## "))
    return text.strip("\n")


def transit_table(quick: str) -> str:
    """Radius / height (m) at TRANSIT_T of every learner and oracle-transit (Fig. 7's data)."""
    transit = load_transit(Layout(quick))
    if transit is None:
        raise InputError("%s: no steps.csv with a learner's rows" % quick)
    names = [s for s in transit.strategies if s.startswith(LEARNED) or s == ORACLE_TRANSIT]
    lines = [
        "U = %d, %d logged evaluation episode(s), mean over the UAVs (%s):"
        % (transit.uavs or 0, transit.episodes, os.path.relpath(transit.path)),
        "",
        "| t | %s |" % " | ".join("%s radius / height (m)" % s for s in names),
        "|---|" + "---|" * len(names),
    ]
    for t in TRANSIT_T:
        cells = []
        for s in names:
            steps, radius, height = transit.series[s]
            i = [int(x) for x in steps].index(t) if t in steps else -1
            if i < 0:
                raise InputError("%s: no t = %d rows of '%s'" % (transit.path, t, s))
            cells.append("%.0f / %.0f" % (radius[i], height[i]))
        lines.append("| %d | %s |" % (t, " | ".join(cells)))
    return "\n".join(lines)


def radius_table(root: str) -> str:
    """The energy-saving orbit's radius per fleet size: mean, min and max over every UAV and
    trial of root/uNN/steps.csv (its first timestep: the rule sets the radius once)."""
    lines = ["| U | trials | mean radius (m) | min (m) | max (m) |", "|---|---|---|---|---|"]
    for u, path in Layout(root).leaves_with("steps.csv"):
        rows = read_records(
            path, ["episode", "strategy", "t", "radius_m"], ["episode", "t", "radius_m"]
        )
        radii = [
            float(r["radius_m"]) for r in rows if r["strategy"] == ENERGY_SAVING and r["t"] == 1
        ]
        if not radii:
            raise InputError("%s: no '%s' rows at t = 1" % (path, ENERGY_SAVING))
        trials = len({r["episode"] for r in rows})
        lines.append(
            "| %d | %d | %.0f | %.0f | %.0f |"
            % (u, trials, sample_mean(radii), min(radii), max(radii))
        )
    return "\n".join(lines)


QUICK_PARTS = ("figures", "sweep-table", "claims", "cost", "beyond-oracle", "transit")
BEYOND_PARTS = ("mobility", "ablation", "scale")


def finished(run: str, marker: str) -> bool:
    """Whether a run's committed folder is complete (its command's last file is there)."""
    return os.path.isfile(os.path.join(run, marker))


def sections(data_dir: str, doc_dir: str) -> dict[str, str]:
    """The generated sections of docs/results.md whose runs are committed in full, by marker
    name: without quick/sweep.csv (the quick sweep still running, its finished jobs committed as
    they come) the QUICK_PARTS are left out, without beyond/summary.md the BEYOND_PARTS; DOC
    keeps what it has there (main says which)."""
    for run in RUNS:
        if not os.path.isdir(os.path.join(data_dir, run)):
            raise InputError("%s: no such folder" % os.path.join(data_dir, run))
    quick = os.path.join(data_dir, "quick")
    beyond = os.path.join(data_dir, "beyond")
    parts: dict[str, str] = {}
    if finished(quick, "sweep.csv"):
        parts = report_sections(os.path.join(quick, "report.md"), os.path.abspath(quick), doc_dir)
        parts["cost"] = "\n".join(paper_summary.cost_table(quick))
        parts["beyond-oracle"] = without_heading(beyond_summary.oracle_table(beyond, quick))
        parts["transit"] = transit_table(quick)
    if finished(beyond, "summary.md"):
        parts["mobility"] = without_heading(beyond_summary.mobility_table(beyond))
        parts["ablation"] = without_heading(beyond_summary.ablation_table(beyond))
        parts["scale"] = without_heading(beyond_summary.scale_table(beyond))
    parts["training-curve"] = training_summary.summary(
        os.path.join(data_dir, "paper", "u10"), "50"
    ).rstrip("\n")
    strength = os.path.join(data_dir, "oracle-strength")
    parts["oracle-strength"] = oracle_strength_summary.summary(strength).rstrip("\n")
    improved = improved_summary.sections(os.path.join(data_dir, "improved", "eval"))
    parts.update({"improved-" + k: v for k, v in improved.items()})
    parts["energy-saving-radius"] = radius_table(os.path.join(data_dir, "energy-saving-radius"))
    return parts


def main(doc_path: str, data_dir: str) -> str:
    if not os.path.isfile(doc_path):
        raise InputError("%s: no such file" % doc_path)
    with open(doc_path, encoding="utf-8") as f:
        doc = f.read()
    parts = sections(data_dir, os.path.dirname(os.path.abspath(doc_path)))
    write_text_atomically(doc_path, splice(doc, parts))
    kept = [p for p in QUICK_PARTS + BEYOND_PARTS if p not in parts]
    return "%s: %d generated sections written%s\n" % (
        doc_path,
        len(parts),
        "; kept (their run is not committed in full): " + ", ".join(kept) if kept else "",
    )


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, main, sys.argv[1:], 2, 2))

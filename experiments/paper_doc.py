#!/usr/bin/env python3
"""Regenerates the generated parts of docs/results-paper.md from the paper-protocol run.

Usage: paper_doc.py DOC PAPER_DIR [QUICK_DIR]

Run `fwuav report PAPER_DIR --out <figures>` first: it writes PAPER_DIR/report.md (figures,
sweep table, claims check of model.md §8). This script copies those three sections of report.md,
and the tables of experiments/paper_summary.py (cost of every job, the ddqn against the oracles),
into DOC between the markers

    <!-- generated: NAME -->  ...  <!-- end generated: NAME -->

(NAME: figures, sweep-table, claims, cost, oracle, and with QUICK_DIR presets: the paper run
against the quick preset paired on their shared trials), one heading level down and with figure
links made relative to DOC's folder. Everything outside the markers is DOC's own prose, kept as is.
DOC is replaced atomically; exit status 2 with a one-line message on bad input (a missing
file, section or marker), and DOC is left untouched then.
"""

import os
import re
import sys

import paper_summary

from fwuav.csvio import write_text_atomically
from fwuav.errors import InputError, summary_main
from fwuav.report.layout import rel

PROG = "paper_doc"
USAGE = "paper_doc.py DOC PAPER_DIR [QUICK_DIR]"
REPORT_SECTIONS = {
    "figures": "## Figures",
    "sweep-table": "## Sweep table",
    "claims": "## Claims check (model.md §8)",
}


def report_sections(report_md: str, paper_dir: str, doc_dir: str) -> dict[str, str]:
    """The report's sections by NAME, headings one level down, links relative to doc_dir."""
    if not os.path.isfile(report_md):
        raise InputError("%s: no such file (run `fwuav report %s` first)" % (report_md, paper_dir))
    with open(report_md, encoding="utf-8") as f:
        text = f.read()
    starts = [m.start() for m in re.finditer(r"^## ", text, re.M)] + [len(text)]
    out = {}
    for name, heading in REPORT_SECTIONS.items():
        i = text.find("\n" + heading + "\n")
        if i < 0:
            raise InputError("%s: no section '%s'" % (report_md, heading))
        end = min(s for s in starts if s > i + 1)
        body = text[i + 1 + len(heading) : end].strip("\n")
        body = re.sub(r"^(#+) ", r"#\1 ", body, flags=re.M)

        def relink(m: "re.Match[str]") -> str:
            target = os.path.normpath(os.path.join(paper_dir, m.group(2)))
            return "%s%s)" % (m.group(1), rel(target, doc_dir))

        out[name] = re.sub(r"(\]\()([^)\s]+\.(?:png|pdf))\)", relink, body)
    return out


def splice(doc: str, parts: dict[str, str]) -> str:
    for name, body in parts.items():
        pat = re.compile(
            r"(<!-- generated: %s -->\n).*?(<!-- end generated: %s -->)"
            % (re.escape(name), re.escape(name)),
            re.S,
        )
        if not pat.search(doc):
            raise InputError(
                "DOC: no '<!-- generated: %s -->' ... "
                "'<!-- end generated: %s -->' markers" % (name, name)
            )
        doc = pat.sub(lambda m: m.group(1) + body + "\n" + m.group(2), doc)  # noqa: B023 (called in the loop)
    return doc


def summary_tables(paper_dir: str, quick_dir: str | None = None) -> dict[str, str]:
    parts = {"cost": "\n".join(paper_summary.cost_table(paper_dir))}
    orc: list[str] = paper_summary.oracle_table(paper_dir)
    parts["oracle"] = "\n".join(orc) if orc else "No oracle run yet."
    if quick_dir is not None:
        parts["presets"] = "\n".join(paper_summary.paired_presets(paper_dir, quick_dir))
    return parts


def main(doc_path: str, paper_dir: str, quick_dir: str | None = None) -> str:
    if not os.path.isfile(doc_path):
        raise InputError("%s: no such file" % doc_path)
    with open(doc_path, encoding="utf-8") as f:
        doc = f.read()
    doc_dir = os.path.dirname(os.path.abspath(doc_path))
    parts = report_sections(
        os.path.join(paper_dir, "report.md"), os.path.abspath(paper_dir), doc_dir
    )
    parts.update(summary_tables(paper_dir, quick_dir))
    write_text_atomically(doc_path, splice(doc, parts))
    return "%s: %d generated sections written\n" % (doc_path, len(parts))


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, main, sys.argv[1:], 2, 3))

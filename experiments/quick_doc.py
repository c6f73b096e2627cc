#!/usr/bin/env python3
"""Regenerates the generated parts of docs/results.md from the committed data.

Usage: quick_doc.py DOC QUICK_DIR [ORACLE_STRENGTH_DIR]

Run `fwuav report QUICK_DIR --out docs/figures` first: it writes QUICK_DIR/report.md. This
script copies its figures, sweep-table and claims sections into DOC between the markers
``<!-- generated: NAME -->`` ... ``<!-- end generated: NAME -->`` (as experiments/paper_doc.py
does for docs/results-paper.md), and with ORACLE_STRENGTH_DIR the table of
experiments/oracle_strength_summary.py into the oracle-strength markers. Everything outside the
markers is DOC's own prose. DOC is replaced atomically; exit status 2 with a one-line message on
bad input, DOC untouched then.
"""

import os
import sys

import oracle_strength_summary
from paper_doc import report_sections, splice

from fwuav.csvio import write_text_atomically
from fwuav.errors import InputError, summary_main

PROG = "quick_doc"
USAGE = "quick_doc.py DOC QUICK_DIR [ORACLE_STRENGTH_DIR]"


def main(doc_path: str, quick_dir: str, strength_dir: str | None = None) -> str:
    if not os.path.isfile(doc_path):
        raise InputError("%s: no such file" % doc_path)
    with open(doc_path, encoding="utf-8") as f:
        doc = f.read()
    doc_dir = os.path.dirname(os.path.abspath(doc_path))
    parts = report_sections(
        os.path.join(quick_dir, "report.md"), os.path.abspath(quick_dir), doc_dir
    )
    if strength_dir is not None:
        parts["oracle-strength"] = oracle_strength_summary.summary(strength_dir).rstrip("\n")
    write_text_atomically(doc_path, splice(doc, parts))
    return "%s: %d generated sections written\n" % (doc_path, len(parts))


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, main, sys.argv[1:], 2, 3))

"""The report pipeline: ``fwuav report DIR`` (``python -m fwuav.report DIR``) turns a run folder
into figures and report.md. One job per module:

  cli        the command line: read everything first, then write the figures and report.md
  layout     what a run folder holds: its known files, fleet folders and config.json
  columns    the CSV columns read and the reader into numpy arrays
  trials     per-trial rows: the same-trials check, pairing two strategies trial by trial,
             the learners' ratios to the oracles
  sweep      Figs. 4-6 and the sweep table: statistics per fleet size and strategy
  training   Fig. 3 and claim 7: the training curves
  flights    Figs. 2 and 7 from steps.csv: orbits, and radius and height against t
  figures    the figures (matplotlib)
  claims     the paper's claims check
  markdown   report.md

Importing this package needs neither numpy nor matplotlib (``main`` checks that they import);
the modules below ``cli`` need numpy, ``figures`` matplotlib too.
"""

from fwuav.report.cli import main, run

__all__ = ["main", "run"]

"""fwuav: Python tools for the fixed-wing UAV cellular access point simulator.

Modules (none needs a compiled extension; only ``figures``, ``runs``, ``claims`` and
``report_md`` need numpy/matplotlib):

  stats      the 95 % confidence interval (Student t, as src/experiments/stats.cc)
  errors     InputError and the warning/error lines of the command-line tools
  csvio      CSV/JSON reading with validation (standard library only)
  strategies strategy names and their order in figures and tables
  runs       reading train, evaluation and sweep folders
  figures    paper Figs. 2-6
  claims     the paper's claims check (SPEC §8)
  report_md  the report.md writer
  report     the ``fwuav report`` / ``fwuav plot`` command line
             (``python3 -m fwuav.report DIR [--out OUTDIR] [--report]``)
  bootstrap  re-runs the command under /usr/bin/python3 when numpy/matplotlib are missing
"""

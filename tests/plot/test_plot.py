#!/usr/bin/env python3
"""Tests for scripts/fwuav_plot.py on synthetic runs (tests/plot/make_fake_runs.py).

Run: python3 tests/plot/test_plot.py   (standard library only; the plot script itself
needs the Debian python3-matplotlib and python3-numpy and finds them on its own).
"""

import csv
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PLOT = os.path.join(REPO, "scripts", "fwuav_plot.py")
FAKE = os.path.join(HERE, "make_fake_runs.py")
FIGURES = ["fig2_orbits", "fig3_training", "fig4_ee", "fig5_throughput", "fig6_energy"]


def run_plot(*args):
    p = subprocess.run([sys.executable, PLOT] + list(args), capture_output=True, text=True,
                       timeout=300)
    return p.returncode, p.stdout, p.stderr


def claims_table(report_text):
    """{'1': (claim, ours, threshold, holds), ...} from the claims-check table."""
    sec = report_text.split("## Claims check", 1)[1]
    rows = {}
    for line in sec.splitlines():
        m = re.match(r"^\| (\w+) \| (.*) \| (.*) \| (.*) \| (\S+) \|$", line)
        if m and m.group(1) != "#":
            rows[m.group(1)] = (m.group(2), m.group(3), m.group(4), m.group(5))
    return rows


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


def overtake_by_hand(training_csv):
    """Independent re-computation of claim 7: centred rolling mean (window 10 % of the
    episodes, truncated at the ends), first episode from which ddqn stays above every
    heuristic (every strategy except ddqn and oracle)."""
    series = {}
    with open(training_csv) as f:
        for r in csv.DictReader(f):
            series.setdefault(r["strategy"], {})[int(r["episode"])] = float(r["norm_ee"])
    eps = sorted(series["ddqn"])
    n = len(eps)
    w = max(1, int(round(0.1 * n)))

    def roll(s):
        y = [series[s][e] for e in eps]
        out = []
        for i in range(n):
            lo, hi = max(0, i - (w - 1) // 2), min(n, i + w // 2 + 1)
            out.append(sum(y[lo:hi]) / (hi - lo))
        return out
    dd = roll("ddqn")
    heur = [roll(s) for s in series if s not in ("ddqn", "oracle")]
    ahead = [dd[i] > max(h[i] for h in heur) for i in range(n)]
    if not ahead[-1]:
        return None, n, w
    k = n - 1
    while k > 0 and ahead[k - 1]:
        k -= 1
    return eps[k], n, w


class PlotTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="fwuav_plot_test_")
        subprocess.run([sys.executable, FAKE, os.path.join(cls.tmp, "one")], check=True)
        subprocess.run([sys.executable, FAKE, os.path.join(cls.tmp, "two"), "--seeds", "2"],
                       check=True)
        cls.sweep = os.path.join(cls.tmp, "one", "sweep")
        cls.res = run_plot(cls.sweep, "--report")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assertFigures(self, outdir, names):
        for name in names:
            for ext in ("png", "pdf"):
                p = os.path.join(outdir, "%s.%s" % (name, ext))
                self.assertTrue(os.path.isfile(p), p)
                self.assertGreater(os.path.getsize(p), 1000, p)
            with open(os.path.join(outdir, name + ".pdf"), "rb") as f:
                self.assertEqual(f.read(5), b"%PDF-")
            w, h = png_size(os.path.join(outdir, name + ".png"))
            self.assertEqual(w, 700, name)          # 3.5 in at 200 dpi
            self.assertTrue(500 <= h <= 600, (name, h))  # 2.5 .. 3 in high
        leftovers = [f for f in os.listdir(outdir) if ".tmp" in f]
        self.assertEqual(leftovers, [])

    # -- full sweep ------------------------------------------------------------------
    def test_sweep_all_figures(self):
        rc, out, err = self.res
        self.assertEqual(rc, 0, err)
        self.assertFigures(os.path.join(self.sweep, "figures"), FIGURES)
        self.assertTrue(os.path.isfile(os.path.join(self.sweep, "report.md")))
        # Only the expected warning: no U = 10 training run in this sweep.
        self.assertIn("using U = 6", err)
        self.assertNotIn("skipped", err)

    def report(self, root=None):
        with open(os.path.join(root or self.sweep, "report.md")) as f:
            return f.read()

    def test_report_sections(self):
        text = self.report()
        self.assertIn("seed **7**", text)
        self.assertIn("version **0.0.0-fake**", text)
        for name in FIGURES:
            self.assertIn("](figures/%s.png)" % name, text)
        # Sweep table: mean +- CI per strategy per U (design values of make_fake_runs).
        self.assertRegex(text, r"\| 2 \| 1\.700 ± 0\.0\d\d \| 1\.000 ± 0\.000 \| 0\.270 ± ")
        self.assertRegex(text, r"\| 6 \| 0\.620 ± 0\.00\d \| 1\.000 ± 0\.000 \| 3\.830 ± ")

    def test_claims_numbers(self):
        c = claims_table(self.report())
        # (1) energy-saving 1.75 > ddqn 1.70 at U = 2.
        self.assertIn("best at 2 of 3 U", c["1"][1])
        self.assertIn("not at U = 2 (energy-saving 1.750 vs 1.700)", c["1"][1])
        self.assertEqual(c["1"][3], "no")
        # (2) gains 70, 62, 56 % -> max +70 % at U = 2.
        self.assertIn("max +70.0 % at U = 2", c["2"][1])
        self.assertEqual(c["2"][3], "yes")
        # (3) 70 - 56 = 14 points.
        self.assertIn("drop 14.0 points", c["3"][1])
        self.assertEqual(c["3"][3], "yes")
        # (4a) energies 0.58, 0.60, 0.62 -> -40 %; (4b) 0.98, 0.975, 0.97 -> -2.5 %.
        self.assertIn("= -40.0 %", c["4a"][1])
        self.assertEqual(c["4a"][3], "yes")
        self.assertIn("= -2.5 %", c["4b"][1])
        self.assertEqual(c["4b"][3], "yes")
        # (5) hover 0.26..0.27; worst ratio 0.26 / 0.93 (energy-saving at U = 6) = 0.28.
        self.assertIn("hover EE 0.260..0.270", c["5"][1])
        self.assertIn("at most 0.28 x", c["5"][1])
        self.assertEqual(c["5"][3], "yes")
        # (6) energy-saving 1.75 at U = 2 (beats), 0.93 at U = 6 (does not).
        self.assertIn("EE 1.750 at U = 2, 0.930 at U = 6", c["6"][1])
        self.assertEqual(c["6"][3], "yes")
        # (7) from u06/training.csv (nearest to U = 10).
        ep, n, w = overtake_by_hand(os.path.join(self.sweep, "u06", "training.csv"))
        self.assertIsNotNone(ep)
        self.assertIn("from episode %d of %d (U = 6, rolling window %d)" % (ep, n, w),
                      c["7"][1])
        self.assertEqual(c["7"][3], "yes" if ep <= 150 else "no")
        self.assertNotIn("8", c)  # no oracle in the data

    # -- oracle: claim 8 pairs ddqn and oracle on the same trials -----------------------
    def test_oracle_ratio_is_per_trial_on_the_oracle_trials(self):
        root = os.path.join(self.tmp, "oracle_sweep")
        os.makedirs(os.path.join(root, "u02"), exist_ok=True)
        header = ("episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
                  "norm_throughput,norm_energy\n")
        # EE [bits/J] per trial: min-radius 1, ddqn 3 / 4 / 9, oracle 4 / 5 on trials 0 and 1
        # only. Per trial ddqn / oracle = 0.75 and 0.8: mean 77.5 %, CI half-width
        # t(1) * s / sqrt(2) = 12.706 * 0.035355 / 1.41421 = 0.31765 (31.8 points). The ratio of
        # the mean normalised EEs would be (16 / 3) / 4.5 = 118.5 %, trial 2 included.
        rows = []
        for e, (d, o) in enumerate([(3, 4), (4, 5), (9, None)]):
            rows.append("%d,ddqn,2,10,1,1,%g,%g,1,1" % (e, d, d))
            rows.append("%d,min-radius,2,10,1,1,1,1,1,1" % e)
            if o is not None:
                rows.append("%d,oracle,2,10,1,1,%g,%g,1,1" % (e, o, o))
        with open(os.path.join(root, "u02", "episodes.csv"), "w") as f:
            f.write(header + "\n".join(rows) + "\n")
        rc, out, err = run_plot(root, "--report")
        self.assertEqual(rc, 0, err)
        c = claims_table(self.report(root))
        self.assertIn("U = 2: 77.5 % ± 31.8", c["8"][1])
        self.assertIn("on the 2 trials with an oracle run", c["8"][2])
        self.assertIn("Evaluation episodes per cell: 3 (oracle: 2).", self.report(root))

    # -- train folder only -------------------------------------------------------------
    def test_train_folder(self):
        root = os.path.join(self.tmp, "one", "train10")
        rc, out, err = run_plot(root, "--report")
        self.assertEqual(rc, 0, err)
        self.assertFigures(os.path.join(root, "figures"), ["fig3_training"])
        for name in ["fig2_orbits", "fig4_ee"]:
            self.assertFalse(os.path.exists(os.path.join(root, "figures", name + ".png")))
        self.assertIn("warning: fig2_orbits skipped", err)
        self.assertIn("warning: fig4_ee, fig5_throughput, fig6_energy skipped", err)
        c = claims_table(self.report(root))
        ep, n, w = overtake_by_hand(os.path.join(root, "training.csv"))
        self.assertEqual((n, w), (500, 50))
        # Designed to cross at about episode 100 (logistic learning curve).
        self.assertTrue(60 <= ep <= 110, ep)
        self.assertIn("from episode %d of 500 (U = 10, rolling window 50)" % ep, c["7"][1])
        self.assertEqual(c["7"][3], "yes")
        for k in ("1", "2", "3", "4a", "4b", "5", "6"):
            self.assertEqual(c[k][3], "n/a", k)

    # -- evaluation folder without steps.csv / training.csv -----------------------------
    def test_eval_folder(self):
        root = os.path.join(self.tmp, "one", "eval06")
        out_dir = os.path.join(self.tmp, "eval06_figs")
        rc, out, err = run_plot(root, "--out", out_dir)
        self.assertEqual(rc, 0, err)
        self.assertFigures(out_dir, ["fig4_ee", "fig5_throughput", "fig6_energy"])
        self.assertIn("warning: fig2_orbits skipped", err)
        self.assertIn("warning: fig3_training skipped", err)
        self.assertFalse(os.path.exists(os.path.join(root, "figures")))
        self.assertFalse(os.path.exists(os.path.join(root, "report.md")))

    # -- sweep with seed subfolders ------------------------------------------------------
    def test_multi_seed_sweep(self):
        root = os.path.join(self.tmp, "two", "sweep")
        rc, out, err = run_plot(root, "--report")
        self.assertEqual(rc, 0, err)
        self.assertFigures(os.path.join(root, "figures"), FIGURES)
        c = claims_table(self.report(root))
        self.assertIn("U = 6, mean of 2 seeds", c["7"][1])
        self.assertIn("max +70.0 % at U = 2", c["2"][1])

    # -- fig2 fallback when steps.csv has no ddqn rows ------------------------------------
    def test_orbits_fallback_strategy(self):
        root = os.path.join(self.tmp, "nodqn")
        os.makedirs(root, exist_ok=True)
        src = os.path.join(self.sweep, "u06", "steps.csv")
        with open(src) as f, open(os.path.join(root, "steps.csv"), "w") as g:
            for i, line in enumerate(f):
                if i == 0 or ",min-radius," in line:
                    g.write(line)
        rc, out, err = run_plot(root)
        self.assertEqual(rc, 0, err)
        self.assertFigures(os.path.join(root, "figures"), ["fig2_orbits"])
        self.assertIn("showing strategy 'min-radius'", err)

    # -- bad input -------------------------------------------------------------------------
    def test_empty_dir_exits_2(self):
        root = os.path.join(self.tmp, "empty")
        os.makedirs(root, exist_ok=True)
        rc, out, err = run_plot(root)
        self.assertEqual(rc, 2)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertIn(root, err)
        self.assertFalse(os.path.exists(os.path.join(root, "figures")))

    def test_missing_dir_exits_2(self):
        root = os.path.join(self.tmp, "does-not-exist")
        rc, out, err = run_plot(root)
        self.assertEqual(rc, 2)
        self.assertIn(root, err)

    def test_malformed_csv_exits_2(self):
        root = os.path.join(self.tmp, "bad")
        os.makedirs(root, exist_ok=True)
        with open(os.path.join(root, "training.csv"), "w") as f:
            f.write("episode,strategy,foo\n1,ddqn,2\n")
        rc, out, err = run_plot(root)
        self.assertEqual(rc, 2)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertIn(os.path.join(root, "training.csv"), err)
        self.assertIn("missing column 'norm_ee'", err)


if __name__ == "__main__":
    unittest.main(verbosity=2)

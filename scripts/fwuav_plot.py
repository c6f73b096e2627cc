#!/usr/bin/env python3
"""fwuav figure and report generator (paper Figs. 2-6, SPEC §8).

Usage: python3 scripts/fwuav_plot.py DIR [--out OUTDIR] [--report]

DIR is a train folder (training.csv), an evaluation folder (episodes.csv, steps.csv) or a
sweep folder (sweep.csv plus u02/, u04/, ... subfolders, optionally with seed*/ below).
Figures go to OUTDIR (default DIR/figures) as PNG (200 dpi) and PDF:
  fig2_orbits      3D orbits of 6 UAVs over one episode (ddqn) from steps.csv
  fig3_training    normalised EE per training episode (U = 10 or nearest)
  fig4_ee, fig5_throughput, fig6_energy
                   normalised EE / throughput / energy vs fleet size, mean +- 95 % CI
--report writes DIR/report.md: configuration, figures, sweep table, claims check.

A figure whose input is absent is skipped with a warning on stderr. Exit status: 0 success;
2 bad input (DIR has none of the known files, or a file is unreadable or malformed), with a
one-line message naming the path; 1 other failure.
"""

import os
import sys

PROG = "fwuav plot"


def _bootstrap():
    """The Debian matplotlib/numpy live in /usr/lib/python3/dist-packages; a python3 from
    pyenv/venv earlier in PATH does not see them. Re-run under /usr/bin/python3 then."""
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
        return
    except ImportError as exc:
        err = exc
    syspy = "/usr/bin/python3"
    if (os.environ.get("FWUAV_PLOT_REEXEC") != "1" and os.path.exists(syspy)
            and os.path.realpath(sys.executable) != os.path.realpath(syspy)):
        os.environ["FWUAV_PLOT_REEXEC"] = "1"
        os.execv(syspy, [syspy] + sys.argv)
    sys.stderr.write("%s: error: cannot import numpy/matplotlib (%s); install the Debian "
                     "packages python3-numpy and python3-matplotlib\n" % (PROG, err))
    sys.exit(1)


_bootstrap()

import argparse  # noqa: E402
import csv  # noqa: E402
import glob  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import re  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

# --------------------------------------------------------------------------------------
# Constants, thresholds and style
# --------------------------------------------------------------------------------------

# Columns this script needs (the files may hold more; see SPEC §10 for the full headers).
TRAIN_COLS = ["episode", "strategy", "norm_ee"]
EP_COLS = ["strategy", "uavs", "norm_ee", "norm_throughput", "norm_energy"]
STEPS_COLS = ["episode", "strategy", "t", "uav", "x_m", "y_m", "height_m"]
SWEEP_COLS = ["uavs", "strategy", "episodes", "norm_ee_mean", "norm_ee_ci95",
              "norm_throughput_mean", "norm_throughput_ci95", "norm_energy_mean",
              "norm_energy_ci95"]
METRICS = ["norm_ee", "norm_throughput", "norm_energy"]
METRIC_LABEL = {"norm_ee": "Normalised EE",
                "norm_throughput": "Normalised throughput",
                "norm_energy": "Normalised energy"}

BASELINE = "min-radius"
LEARNED = "ddqn"
ORACLE = "oracle"
HOVER = "hover"
ENERGY_SAVING = "energy-saving"
TRAIN_U = 10          # Fig. 3 is for U = 10 (or the nearest fleet size available)
ORBIT_U = 6           # Fig. 2 shows 6 UAVs
ROLL_FRAC = 0.10      # rolling-mean window = 10 % of the training episodes (min 1)

# Claims-check thresholds (stated in the report).
TH_GAIN = (60.0, 80.0)        # (2) max EE gain over min-radius, % ("up to ~+70 %")
TH_DROP = 20.0                # (3) gain drop smallest -> largest U, points ("~10")
TH_ENERGY = (-50.0, -30.0)    # (4a) mean ddqn norm_energy - 1, % ("~-40 %")
TH_THR = -5.0                 # (4b) mean ddqn norm_throughput - 1 >= this, % ("a couple")
TH_HOVER = 0.5                # (5) hover EE < this x the weakest fixed-wing EE at every U
TH_OVERTAKE = 150             # (7) overtaking episode <= this ("~100 episodes")

STYLE = {
    "ddqn": dict(color="#d62728", marker="o", ls="-", lw=1.6, ms=4.5, mfc=None,
                 label="DDQN (ours)", z=10),
    "min-radius": dict(color="#000000", marker="s", ls="--", lw=1.0, ms=3.8, mfc="white",
                       label="Min-radius", z=5),
    "hover": dict(color="#707070", marker="^", ls=":", lw=1.1, ms=4.2, mfc="white",
                  label="Hovering quad.", z=4),
    "random-walk": dict(color="#1f5fbf", marker="v", ls="-.", lw=1.0, ms=4.2, mfc="white",
                        label="Random walk", z=6),
    "energy-saving": dict(color="#2a9d3a", marker="D", ls=(0, (5, 1.5, 1, 1.5, 1, 1.5)),
                          lw=1.0, ms=3.5, mfc="white", label="Energy-saving", z=7),
    "oracle": dict(color="#7b3fa0", marker="*", ls=(0, (1, 1)), lw=1.0, ms=5.5, mfc=None,
                   label="Oracle", z=8),
}
_EXTRA_COLORS = ["#e08a00", "#8c564b", "#17becf", "#bcbd22", "#e377c2"]
_EXTRA_MARKERS = ["P", "X", "h", "p", "<"]
STRATEGY_ORDER = ["ddqn", "min-radius", "hover", "random-walk", "energy-saving", "oracle"]

FIG_W, FIG_H = 3.5, 2.6
FONT_PT = 8


class InputError(Exception):
    """Bad input: exit status 2, one line on stderr."""


def warn(msg):
    sys.stderr.write("%s: warning: %s\n" % (PROG, msg))


def style_for(strategy):
    if strategy in STYLE:
        return STYLE[strategy]
    extras = sorted(s for s in _seen_strategies if s not in STYLE)
    k = extras.index(strategy) if strategy in extras else 0
    st = dict(color=_EXTRA_COLORS[k % len(_EXTRA_COLORS)],
              marker=_EXTRA_MARKERS[k % len(_EXTRA_MARKERS)], ls="-", lw=1.0, ms=4.0,
              mfc="white", label=strategy, z=3)
    STYLE[strategy] = st
    return st


_seen_strategies = set()


def order_strategies(names):
    names = list(dict.fromkeys(names))
    _seen_strategies.update(names)
    known = [s for s in STRATEGY_ORDER if s in names]
    return known + sorted(s for s in names if s not in STRATEGY_ORDER)


def setup_matplotlib():
    plt.rcParams.update({
        "font.family": "serif",
        "font.serif": ["STIXGeneral", "Times New Roman", "Times", "DejaVu Serif"],
        "mathtext.fontset": "stix",
        "font.size": FONT_PT,
        "axes.labelsize": FONT_PT,
        "axes.titlesize": FONT_PT,
        "xtick.labelsize": FONT_PT,
        "ytick.labelsize": FONT_PT,
        "legend.fontsize": FONT_PT,
        "legend.title_fontsize": FONT_PT,
        "axes.linewidth": 0.6,
        "xtick.major.width": 0.6,
        "ytick.major.width": 0.6,
        "xtick.direction": "in",
        "ytick.direction": "in",
        "xtick.top": True,
        "ytick.right": True,
        "grid.linewidth": 0.4,
        "grid.color": "#d0d0d0",
        "legend.handlelength": 2.6,
        "legend.borderaxespad": 0.3,
        "legend.columnspacing": 1.0,
        "legend.handletextpad": 0.4,
        "legend.labelspacing": 0.25,
        "pdf.fonttype": 42,
        "ps.fonttype": 42,
        "savefig.dpi": 200,
        "figure.dpi": 100,
    })


# --------------------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------------------

def _to_float(s):
    try:
        return float(s)
    except ValueError:
        return math.nan


def read_csv(path, required, text_cols=("strategy",), keep=None):
    """Read a CSV with a header into {column: np.array}. Text columns stay strings.
    `keep(row_dict) -> bool` filters rows while streaming. Raises InputError."""
    try:
        f = open(path, newline="")
    except OSError as exc:
        raise InputError("cannot read %s: %s" % (path, exc.strerror or exc))
    with f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError("%s: empty file (no header row)" % path)
        except (csv.Error, UnicodeDecodeError) as exc:
            raise InputError("%s: malformed CSV: %s" % (path, exc))
        header = [h.strip() for h in header]
        missing = [c for c in required if c not in header]
        if missing:
            raise InputError("%s: missing column '%s'" % (path, missing[0]))
        idx = {c: header.index(c) for c in required}
        cols = {c: [] for c in required}
        try:
            for lineno, row in enumerate(reader, start=2):
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue
                if len(row) < len(header):
                    raise InputError("%s:%d: expected %d fields, got %d"
                                     % (path, lineno, len(header), len(row)))
                rec = {c: row[i].strip() for c, i in idx.items()}
                if keep is not None and not keep(rec):
                    continue
                for c in required:
                    cols[c].append(rec[c])
        except (csv.Error, UnicodeDecodeError) as exc:
            raise InputError("%s: malformed CSV: %s" % (path, exc))
    out = {}
    for c in required:
        if c in text_cols:
            out[c] = np.array(cols[c], dtype=object)
        else:
            out[c] = np.array([_to_float(v) for v in cols[c]], dtype=float)
            if len(cols[c]) and np.isnan(out[c]).all() and any(v not in ("nan", "NaN", "")
                                                                 for v in cols[c]):
                raise InputError("%s: column '%s' is not numeric" % (path, c))
    return out


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as exc:
        raise InputError("cannot read %s: %s" % (path, exc.strerror or exc))
    except ValueError as exc:
        raise InputError("%s: malformed JSON: %s" % (path, exc))


def _natural_key(s):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", s)]


KNOWN_FILES = ("training.csv", "episodes.csv", "steps.csv", "sweep.csv")


class Layout:
    """What DIR contains."""

    def __init__(self, root):
        self.root = root
        self.top = {f: os.path.join(root, f) for f in KNOWN_FILES + ("config.json",)
                    if os.path.isfile(os.path.join(root, f))}
        # Fleet subfolders u%02d -> list of leaf dirs (the folder itself or seed*/ below).
        self.fleets = {}
        for d in sorted(glob.glob(os.path.join(root, "u[0-9]*"))):
            m = re.fullmatch(r"u(\d+)", os.path.basename(d))
            if not m or not os.path.isdir(d):
                continue
            leaves = set()
            for f in ("training.csv", "episodes.csv", "steps.csv"):
                for p in glob.glob(os.path.join(d, "**", f), recursive=True):
                    leaves.add(os.path.dirname(p))
            if leaves:
                self.fleets[int(m.group(1))] = sorted(leaves, key=_natural_key)

    def empty(self):
        return not any(f in self.top for f in KNOWN_FILES) and not self.fleets

    def leaves_with(self, fname, uavs=None):
        fl = self.fleets if uavs is None else {uavs: self.fleets.get(uavs, [])}
        out = []
        for u in sorted(fl):
            out += [(u, os.path.join(d, fname)) for d in fl[u]
                    if os.path.isfile(os.path.join(d, fname))]
        return out

    def config(self):
        if "config.json" in self.top:
            return self.top["config.json"], read_json(self.top["config.json"])
        for u in sorted(self.fleets):
            for d in self.fleets[u]:
                p = os.path.join(d, "config.json")
                if os.path.isfile(p):
                    return p, read_json(p)
        return None, None


def flatten(obj, prefix=""):
    out = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            out += flatten(v, "%s.%s" % (prefix, k) if prefix else str(k))
    else:
        out.append((prefix, obj))
    return out


def config_uavs(cfg):
    """U from a config.json, if it holds a single integer 'uavs' (or 'U') anywhere."""
    if not isinstance(cfg, dict):
        return None
    for key, val in flatten(cfg):
        leaf = key.split(".")[-1]
        if leaf in ("uavs", "U", "num_uavs", "n_uavs") and isinstance(val, int) \
                and not isinstance(val, bool):
            return val
    return None


def rel(path, root):
    try:
        return os.path.relpath(path, root)
    except ValueError:
        return path


# --------------------------------------------------------------------------------------
# Statistics
# --------------------------------------------------------------------------------------

# Two-sided 95 % Student-t quantiles for 1..30 degrees of freedom, as src/experiments/stats.cc.
T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def student_t975(dof):
    if dof <= 30:
        return T975[dof - 1]
    z = 1.959963984540054  # Cornish-Fisher, as stats.cc
    return z + (z ** 3 + z) / (4 * dof) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * dof * dof)


def mean_ci95(x):
    """(mean, half-width of the Student-t 95 % CI, n) of the finite values of x."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return math.nan, math.nan, 0
    if n == 1:
        return float(x[0]), 0.0, 1
    return float(x.mean()), float(student_t975(n - 1) * x.std(ddof=1) / math.sqrt(n)), n


def rolling_centered(y, w):
    """Centered moving average, window w, truncated at the ends; NaNs ignored.
    Element i averages y[i - (w-1)//2 .. i + w//2]."""
    y = np.asarray(y, dtype=float)
    n = len(y)
    ok = np.isfinite(y)
    c = np.concatenate([[0.0], np.cumsum(np.where(ok, y, 0.0))])
    k = np.concatenate([[0], np.cumsum(ok)])
    i = np.arange(n)
    lo = np.clip(i - (w - 1) // 2, 0, n)
    hi = np.clip(i + w // 2 + 1, 0, n)
    cnt = k[hi] - k[lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(cnt > 0, (c[hi] - c[lo]) / np.maximum(cnt, 1), np.nan)


class SweepStats:
    """stats[(U, strategy)][metric] = (mean, ci95, n)."""

    def __init__(self):
        self.stats = {}
        self.source = None
        # oracle_ratio[U] = (mean, ci95, n) of EE_ddqn / EE_oracle over the trials that have
        # both (from the episodes.csv files; empty without them).
        self.oracle_ratio = {}

    def fleets(self):
        return sorted({u for u, _ in self.stats})

    def strategies(self):
        return order_strategies([s for _, s in self.stats])

    def get(self, u, s, metric):
        return self.stats.get((u, s), {}).get(metric, (math.nan, math.nan, 0))

    def mean(self, u, s, metric="norm_ee"):
        return self.get(u, s, metric)[0]

    def has(self, s):
        return any(k[1] == s for k in self.stats)


def oracle_ratios(files):
    """{U: (mean, ci95, n)} of EE_ddqn / EE_oracle per trial, pairing the two strategies'
    rows of the same episode in the same file (the oracle runs on the first K trials only)."""
    ratios = {}
    for p in files:
        t = read_csv(p, ["episode", "strategy", "uavs", "ee_bits_per_j"])
        ee = {}
        for i in range(len(t["strategy"])):
            if t["strategy"][i] in (LEARNED, ORACLE) and np.isfinite(t["uavs"][i]):
                ee[(int(t["uavs"][i]), t["episode"][i], t["strategy"][i])] = t["ee_bits_per_j"][i]
        for (u, e, s), v in ee.items():
            o = ee.get((u, e, ORACLE))
            if s == LEARNED and o is not None and o > 0:
                ratios.setdefault(u, []).append(v / o)
    return {u: mean_ci95(r) for u, r in ratios.items()}


def load_sweep(layout):
    st = SweepStats()
    episode_files = ([layout.top["episodes.csv"]] if "episodes.csv" in layout.top else []) + \
        [p for _, p in layout.leaves_with("episodes.csv")]
    st.oracle_ratio = oracle_ratios(episode_files)
    if "sweep.csv" in layout.top:
        p = layout.top["sweep.csv"]
        t = read_csv(p, SWEEP_COLS)
        for i in range(len(t["uavs"])):
            u = int(t["uavs"][i])
            s = t["strategy"][i]
            st.stats[(u, s)] = {m: (t[m + "_mean"][i], t[m + "_ci95"][i],
                                    int(t["episodes"][i]) if np.isfinite(t["episodes"][i])
                                    else 0) for m in METRICS}
        st.source = p
        return st
    # Fallback: aggregate episodes.csv files (top level and/or fleet subfolders).
    files = episode_files
    if not files:
        return st
    pooled = {}
    for p in files:
        t = read_csv(p, EP_COLS)
        for i in range(len(t["uavs"])):
            if not np.isfinite(t["uavs"][i]):
                continue
            key = (int(t["uavs"][i]), t["strategy"][i])
            d = pooled.setdefault(key, {m: [] for m in METRICS})
            for m in METRICS:
                d[m].append(t[m][i])
    for key, d in pooled.items():
        st.stats[key] = {m: mean_ci95(d[m]) for m in METRICS}
    st.source = ", ".join(files)
    return st


class Training:
    """Per-episode normalised EE per strategy (averaged over seeds if several)."""

    def __init__(self, episodes, series, uavs, files):
        self.episodes = episodes          # np.array of episode numbers
        self.series = series              # {strategy: np.array aligned with episodes}
        self.uavs = uavs
        self.files = files
        n = len(episodes)
        self.window = max(1, int(round(ROLL_FRAC * n)))
        self.rolling = {s: rolling_centered(y, self.window) for s, y in series.items()}

    def heuristics(self):
        return [s for s in order_strategies(self.series) if s not in (LEARNED, ORACLE)]

    def overtake_episode(self):
        """First episode from which the ddqn rolling mean stays above every heuristic's
        rolling mean up to the end of training; None if it never does."""
        if LEARNED not in self.rolling or not self.heuristics():
            return None
        best = np.max(np.vstack([np.where(np.isfinite(self.rolling[h]), self.rolling[h],
                                          -np.inf) for h in self.heuristics()]), axis=0)
        ahead = self.rolling[LEARNED] > best
        if not len(ahead) or not ahead[-1]:
            return None
        behind = np.nonzero(~ahead)[0]
        k = 0 if len(behind) == 0 else behind[-1] + 1
        return int(self.episodes[k])


def load_training(layout):
    """training.csv for Fig. 3: DIR's own, else the fleet nearest U = 10."""
    if "training.csv" in layout.top:
        files = [layout.top["training.csv"]]
        cfg = None
        if "config.json" in layout.top:
            try:
                cfg = read_json(layout.top["config.json"])
            except InputError as exc:
                warn(str(exc))
        uavs = config_uavs(cfg)
    else:
        cands = sorted({u for u, _ in layout.leaves_with("training.csv")},
                       key=lambda u: (abs(u - TRAIN_U), -u))
        if not cands:
            return None
        uavs = cands[0]
        files = [p for _, p in layout.leaves_with("training.csv", uavs)]
    per_file = []
    for p in files:
        t = read_csv(p, TRAIN_COLS)
        if len(t["episode"]) == 0:
            warn("%s has no rows" % p)
            continue
        d = {}
        for s in set(t["strategy"]):
            m = t["strategy"] == s
            ep, y = t["episode"][m], t["norm_ee"][m]
            uniq, inv = np.unique(ep, return_inverse=True)
            sums = np.bincount(inv, weights=np.nan_to_num(y, nan=0.0))
            cnts = np.bincount(inv, weights=np.isfinite(y).astype(float))
            with np.errstate(invalid="ignore", divide="ignore"):
                d[s] = dict(zip(uniq.tolist(), (sums / cnts).tolist()))
        per_file.append(d)
    if not per_file:
        return None
    # Episodes present for ddqn (or any strategy) in every file.
    strategies = set.intersection(*[set(d) for d in per_file])
    ref = LEARNED if LEARNED in strategies else sorted(strategies)[0] if strategies else None
    if ref is None:
        return None
    eps = sorted(set.intersection(*[set(d[ref]) for d in per_file]))
    series = {}
    for s in strategies:
        mat = np.array([[d[s].get(e, math.nan) for e in eps] for d in per_file], dtype=float)
        with np.errstate(invalid="ignore"):
            series[s] = np.nanmean(mat, axis=0) if len(per_file) > 1 else mat[0]
    return Training(np.array(eps, dtype=float), series, uavs, files)


def load_orbits(layout):
    """(rows, info) for Fig. 2: rows {uav: (t, x, y, h)} of one episode, 6 UAVs."""
    files = []
    if "steps.csv" in layout.top:
        files.append((None, layout.top["steps.csv"]))
    files += layout.leaves_with("steps.csv", ORBIT_U)
    files += [x for x in layout.leaves_with("steps.csv") if x[0] != ORBIT_U]
    if not files:
        return None, None
    fallback = None
    for u, p in files:
        first_ep = {}

        def keep(rec, first_ep=first_ep):
            s = rec["strategy"]
            e = rec["episode"]
            if s not in first_ep:
                first_ep[s] = e
            return first_ep[s] == e

        t = read_csv(p, STEPS_COLS, keep=keep)
        if len(t["t"]) == 0:
            continue
        strategies = order_strategies(first_ep)
        pref = [LEARNED] + [s for s in ["min-radius", "energy-saving", "random-walk", ORACLE]
                            if s in strategies] + \
            [s for s in strategies if s not in (LEARNED, HOVER, "min-radius", "energy-saving",
                                                 "random-walk", ORACLE)] + \
            ([HOVER] if HOVER in strategies else [])
        for s in pref:
            m = t["strategy"] == s
            if not m.any():
                continue
            uavs = sorted(set(t["uav"][m].astype(int).tolist()))[:ORBIT_U]
            tracks = {}
            for i in uavs:
                mi = m & (t["uav"] == i)
                o = np.argsort(t["t"][mi], kind="stable")
                tracks[i] = tuple(t[c][mi][o] for c in ("t", "x_m", "y_m", "height_m"))
            info = dict(path=p, strategy=s, episode=first_ep[s], uavs=u,
                        total_uavs=len(set(t["uav"][m].astype(int).tolist())))
            if s == LEARNED:
                return tracks, info
            if fallback is None:
                fallback = (tracks, info)
            break
    return fallback if fallback else (None, None)


# --------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------

def save(fig, outdir, name):
    os.makedirs(outdir, exist_ok=True)
    written = []
    for ext in ("png", "pdf"):
        final = os.path.join(outdir, "%s.%s" % (name, ext))
        tmp = os.path.join(outdir, ".%s.%d.tmp.%s" % (name, os.getpid(), ext))
        try:
            fig.savefig(tmp, format=ext, dpi=200)
            os.replace(tmp, final)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        written.append(final)
    plt.close(fig)
    return written


def fig_orbits(tracks, info, outdir):
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the projection)
    fig = plt.figure(figsize=(FIG_W, 2.9))
    ax = fig.add_axes([-0.02, 0.0, 0.98, 1.0], projection="3d")
    cmap = plt.get_cmap("tab10")
    ls_cycle = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1))]
    allx, ally, allh = [], [], []
    for k, (i, (t, x, y, h)) in enumerate(sorted(tracks.items())):
        xk, yk = x / 1000.0, y / 1000.0
        ax.plot(xk, yk, h, color=cmap(k % 10), lw=0.8, ls=ls_cycle[k % len(ls_cycle)],
                label="UAV %d" % i)
        ax.scatter([xk[0]], [yk[0]], [h[0]], color=cmap(k % 10), marker="o", s=14,
                   edgecolors="black", linewidths=0.5, depthshade=False, zorder=10)
        allx.append(xk)
        ally.append(yk)
        allh.append(h)
    allx, ally, allh = np.concatenate(allx), np.concatenate(ally), np.concatenate(allh)
    # Same span on x and y so that circular orbits look circular.
    half = 0.5 * 1.08 * max(np.ptp(allx), np.ptp(ally), 0.1)
    cx, cy = 0.5 * (allx.min() + allx.max()), 0.5 * (ally.min() + ally.max())
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_zlim(0.0, max(50.0, math.ceil(allh.max() / 50.0) * 50.0))
    ax.set_xlabel("x (km)", labelpad=-4)
    ax.set_ylabel("y (km)", labelpad=-4)
    ax.set_zlabel("Height (m)", labelpad=-3)
    ax.tick_params(axis="both", which="major", pad=-2)
    ax.tick_params(axis="z", pad=0)
    ax.view_init(elev=24, azim=-60)
    ax.set_box_aspect((1.0, 1.0, 0.55))
    for a in (ax.xaxis, ax.yaxis, ax.zaxis):
        a.pane.set_facecolor((1, 1, 1, 0))
        a.pane.set_edgecolor("#b0b0b0")
        a._axinfo["grid"]["linewidth"] = 0.3
        a._axinfo["grid"]["color"] = "#dddddd"
    handles = [Line2D([], [], color="#555555", lw=0.8, label="Trajectory"),
               Line2D([], [], ls="none", marker="o", mfc="#bbbbbb", mec="black", mew=0.5,
                      ms=4, label="Start")]
    title = None
    if info["strategy"] != LEARNED:
        title = "strategy: %s (no ddqn steps)" % info["strategy"]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.02, 0.98), ncol=2,
              frameon=False, title=title)
    return save(fig, outdir, "fig2_orbits")


def _plot_kw(s, markers=True):
    st = style_for(s)
    kw = dict(color=st["color"], ls=st["ls"], lw=st["lw"], label=st["label"],
              zorder=st["z"])
    if markers:
        kw.update(marker=st["marker"], ms=st["ms"], mec=st["color"], mew=0.8,
                  mfc=st["mfc"] if st["mfc"] else st["color"])
    return kw


def fig_training(tr, outdir):
    fig, ax = plt.subplots(figsize=(FIG_W, FIG_H), layout="constrained")
    ep = tr.episodes
    n = len(ep)
    mark_every = max(1, n // 8)
    ax.axhline(1.0, **{k: v for k, v in _plot_kw(BASELINE, markers=False).items()
                       if k != "label"}, label=style_for(BASELINE)["label"])
    for s in tr.heuristics():
        if s == BASELINE:
            continue
        kw = _plot_kw(s)
        ax.plot(ep, tr.rolling[s], markevery=(mark_every // 2, mark_every), **kw)
    for s in (ORACLE,):
        if s in tr.rolling:
            ax.plot(ep, tr.rolling[s], markevery=(mark_every // 2, mark_every), **_plot_kw(s))
    if LEARNED in tr.series:
        st = style_for(LEARNED)
        ax.plot(ep, tr.series[LEARNED], color=st["color"], lw=0.5, alpha=0.3, zorder=1,
                label="DDQN (per episode)")
        ax.plot(ep, tr.rolling[LEARNED], markevery=(0, mark_every), **_plot_kw(LEARNED))
    ov = tr.overtake_episode()
    if ov is not None:
        ax.axvline(ov, color="#999999", lw=0.6, ls=(0, (2, 2)), zorder=0)
    ax.set_xlim(0 if ep.min() >= 0 else ep.min(), ep.max() + (0.5 if n == 1 else 0))
    ax.set_xlabel("Training episode")
    ax.set_ylabel("Normalised EE (ratio to min-radius)")
    _nice_ylim(ax, [tr.series[s] for s in tr.series] + [np.array([1.0])])
    ax.grid(True, axis="y")
    handles, labels = ax.get_legend_handles_labels()
    order = _legend_order(labels, extra_first=["DDQN (ours)", "DDQN (per episode)"])
    uu = "U = %d" % tr.uavs if tr.uavs is not None else "U = ?"
    if len(tr.files) > 1:
        uu += ", mean of %d seeds" % len(tr.files)
    note = "%s, rolling mean of %d episodes" % (uu, tr.window)
    if ov is not None:
        note += "\nDDQN ahead of all heuristics from episode %d" % ov
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="lower center",
              bbox_to_anchor=(0.5, 1.01), ncol=3, frameon=False, fontsize=FONT_PT - 0.5,
              handlelength=2.4, columnspacing=0.8)
    place_text(ax, note, [(ep, y) for y in tr.series.values()] +
               [(ep, y) for y in tr.rolling.values()] + [(ep, np.ones_like(ep))])
    return save(fig, outdir, "fig3_training")


def place_text(ax, text, series):
    """Put a small note in the axes corner that covers the fewest data points."""
    fig = ax.figure
    fig.canvas.draw()  # settle the layout so that the extents below are final
    renderer = fig.canvas.get_renderer()
    pts = np.vstack([np.column_stack([np.asarray(x, float), np.asarray(y, float)])
                     for x, y in series]) if series else np.zeros((0, 2))
    pts = pts[np.isfinite(pts).all(axis=1)]
    disp = ax.transData.transform(pts) if len(pts) else pts
    best = None
    cands = [(0.02, 0.97, "left", "top"), (0.98, 0.97, "right", "top"),
             (0.02, 0.03, "left", "bottom"), (0.98, 0.03, "right", "bottom")]
    for yy in np.arange(0.9, 0.1, -0.05):
        cands += [(0.02, yy, "left", "center"), (0.98, yy, "right", "center")]
    for x, y, ha, va in cands:
        t = ax.text(x, y, text, transform=ax.transAxes, ha=ha, va=va,
                    fontsize=FONT_PT - 1, color="#333333", zorder=20,
                    bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none",
                              alpha=0.85))
        bb = t.get_window_extent(renderer).expanded(1.05, 1.15)
        inside = 0
        if len(disp):
            inside = int(((disp[:, 0] >= bb.x0) & (disp[:, 0] <= bb.x1) &
                          (disp[:, 1] >= bb.y0) & (disp[:, 1] <= bb.y1)).sum())
        t.remove()
        if best is None or inside < best[0]:
            best = (inside, (x, y, ha, va))
    x, y, ha, va = best[1]
    ax.text(x, y, text, transform=ax.transAxes, ha=ha, va=va, fontsize=FONT_PT - 1,
            color="#333333", zorder=20,
            bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.85))


def _legend_order(labels, extra_first=()):
    pri = list(extra_first) + [style_for(s)["label"] for s in STRATEGY_ORDER]

    def key(i):
        lab = labels[i]
        return (pri.index(lab) if lab in pri else len(pri), i)
    return sorted(range(len(labels)), key=key)


def _nice_ylim(ax, arrays, lo_q=0.0, hi_q=1.0):
    vals = np.concatenate([np.asarray(a, dtype=float).ravel() for a in arrays])
    vals = vals[np.isfinite(vals)]
    if not len(vals):
        return
    lo, hi = np.quantile(vals, lo_q), np.quantile(vals, hi_q)
    span = max(hi - lo, 0.1)
    ax.set_ylim(max(0.0, lo - 0.06 * span) if lo >= 0 else lo - 0.06 * span,
                hi + 0.06 * span)


def fig_sweep(stats, metric, outdir, name):
    fleets = stats.fleets()
    strategies = stats.strategies()
    fig, ax = plt.subplots(figsize=(FIG_W, FIG_H), layout="constrained")
    step = min(np.diff(fleets)) if len(fleets) > 1 else 2.0
    dodge = 0.055 * step
    k_mid = (len(strategies) - 1) / 2.0
    ax.axhline(1.0, color="#bbbbbb", lw=0.5, zorder=0)
    lows, highs = [], []
    for k, s in enumerate(strategies):
        x = np.array(fleets, dtype=float) + (k - k_mid) * dodge
        m = np.array([stats.get(u, s, metric)[0] for u in fleets], dtype=float)
        ci = np.array([stats.get(u, s, metric)[1] for u in fleets], dtype=float)
        ci = np.where(np.isfinite(ci), ci, 0.0)
        ok = np.isfinite(m)
        if not ok.any():
            continue
        kw = _plot_kw(s)
        ax.errorbar(x[ok], m[ok], yerr=ci[ok], capsize=1.8, elinewidth=0.7, capthick=0.7,
                    **kw)
        lows.append(m[ok] - ci[ok])
        highs.append(m[ok] + ci[ok])
    ax.set_xticks(fleets)
    if len(fleets) > 1:
        ax.set_xlim(fleets[0] - 0.5 * step, fleets[-1] + 0.5 * step)
    else:
        ax.set_xlim(fleets[0] - 1, fleets[0] + 1)
    ax.set_xlabel("Number of UAVs $U$")
    ax.set_ylabel("%s (ratio to min-radius)" % METRIC_LABEL[metric])
    lo = min(a.min() for a in lows)
    hi = max(a.max() for a in highs)
    if metric == "norm_energy" and lo > 0 and hi / lo > 3.0:
        # One strategy (typically the hovering quadcopter's energy) is far away: a log
        # axis keeps the fixed-wing strategies distinguishable.
        ax.set_yscale("log")
        ax.set_ylim(lo / 1.12, hi * 1.12)
        ticks = [t for t in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0,
                             4.0, 5.0, 6.0, 8.0, 10.0) if lo / 1.12 <= t <= hi * 1.12]
        ax.yaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    else:
        span = max(hi - lo, 0.1)
        ax.set_ylim(max(0.0, lo - 0.08 * span), hi + 0.08 * span)
    ax.grid(True, axis="y")
    handles, labels = ax.get_legend_handles_labels()
    order = _legend_order(labels)
    ncol = 3 if len(labels) > 4 else 2
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="lower center",
              bbox_to_anchor=(0.5, 1.01), ncol=ncol, frameon=False, fontsize=FONT_PT - 0.5,
              handlelength=2.4, columnspacing=0.8)
    return save(fig, outdir, name)


# --------------------------------------------------------------------------------------
# Report
# --------------------------------------------------------------------------------------

def pct(x, signed=True):
    if x is None or not np.isfinite(x):
        return "n/a"
    return ("%+.1f %%" if signed else "%.1f %%") % x


def f3(x):
    return "n/a" if x is None or not np.isfinite(x) else "%.3f" % x


def claims(stats, tr):
    """List of (number, claim, our number, threshold, holds)."""
    rows = []
    fleets = stats.fleets()
    have = stats.has(LEARNED) and fleets
    others = [s for s in stats.strategies() if s not in (LEARNED, ORACLE)]

    # (1) best EE at every U
    c = "DDQN has the best normalised EE of all strategies at every U"
    th = "DDQN mean > every other strategy's mean (oracle excluded)"
    if have and others:
        bad, weak = [], []
        for u in fleets:
            d = stats.get(u, LEARNED, "norm_ee")
            if not np.isfinite(d[0]):
                continue
            rivals = [(stats.mean(u, s), s) for s in others if np.isfinite(stats.mean(u, s))]
            if not rivals:
                continue
            best_v, best_s = max(rivals)
            if d[0] <= best_v:
                bad.append("U = %d (%s %s vs %s)" % (u, best_s, f3(best_v), f3(d[0])))
            elif d[0] - d[1] <= best_v + stats.get(u, best_s, "norm_ee")[1]:
                weak.append(u)
        n_ok = len(fleets) - len(bad)
        num = "best at %d of %d U" % (n_ok, len(fleets))
        if bad:
            num += "; not at " + ", ".join(bad)
        if weak:
            num += "; CIs overlap the runner-up at U = " + ", ".join(map(str, weak))
        rows.append((1, c, num, th, "yes" if not bad else "no"))
    else:
        rows.append((1, c, "n/a (no sweep data with ddqn)", th, "n/a"))

    # (2) max gain
    c = "DDQN EE gain over min-radius up to ~+70 %"
    th = "max gain within %g..%g %% (above: exceeds)" % TH_GAIN
    gains = [(100.0 * (stats.mean(u, LEARNED) - 1.0), u) for u in fleets
             if np.isfinite(stats.mean(u, LEARNED))] if have else []
    if gains:
        g, gu = max(gains)
        holds = "yes" if TH_GAIN[0] <= g <= TH_GAIN[1] else \
            ("exceeds" if g > TH_GAIN[1] else "no")
        rows.append((2, c, "max %s at U = %d" % (pct(g), gu), th, holds))
    else:
        rows.append((2, c, "n/a", th, "n/a"))

    # (3) gain drop smallest -> largest U
    c = "the gain falls by only ~10 points from the smallest to the largest fleet"
    th = "drop <= %g points" % TH_DROP
    gmap = {u: g for g, u in gains}
    if len(gmap) >= 2:
        u0, u1 = min(gmap), max(gmap)
        drop = gmap[u0] - gmap[u1]
        num = "%s at U = %d -> %s at U = %d: drop %.1f points" % (
            pct(gmap[u0]), u0, pct(gmap[u1]), u1, drop)
        rows.append((3, c, num, th, "yes" if drop <= TH_DROP else "no"))
    else:
        rows.append((3, c, "n/a (needs ddqn at >= 2 fleet sizes)", th, "n/a"))

    # (4a) energy, (4b) throughput
    c = "DDQN energy ~-40 % vs min-radius"
    th = "mean over U within %g..%g %%" % TH_ENERGY
    en = [(u, 100.0 * (stats.mean(u, LEARNED, "norm_energy") - 1.0)) for u in fleets] \
        if have else []
    en = [ue for ue in en if np.isfinite(ue[1])]
    if en:
        m = float(np.mean([e for _, e in en]))
        num = "mean norm energy - 1 = %s (per U: %s)" % (
            pct(m), ", ".join("%d: %+.1f" % ue for ue in en))
        rows.append(("4a", c, num, th, "yes" if TH_ENERGY[0] <= m <= TH_ENERGY[1] else "no"))
    else:
        rows.append(("4a", c, "n/a", th, "n/a"))
    c = "... with throughput only a couple of percent lower"
    th = "mean over U >= %g %%" % TH_THR
    tp = [(u, 100.0 * (stats.mean(u, LEARNED, "norm_throughput") - 1.0)) for u in fleets] \
        if have else []
    tp = [ue for ue in tp if np.isfinite(ue[1])]
    if tp:
        m = float(np.mean([e for _, e in tp]))
        num = "mean norm throughput - 1 = %s (per U: %s)" % (
            pct(m), ", ".join("%d: %+.1f" % ue for ue in tp))
        rows.append(("4b", c, num, th, "yes" if m >= TH_THR else "no"))
    else:
        rows.append(("4b", c, "n/a", th, "n/a"))

    # (5) hover far below every fixed-wing strategy
    c = "the hovering quadcopter has far lower EE than every fixed-wing strategy at every U"
    th = "hover EE < %g x the weakest fixed-wing EE at every U" % TH_HOVER
    fixed = [s for s in stats.strategies() if s not in (HOVER, ORACLE)]
    if stats.has(HOVER) and fixed:
        ratios, hov, bad = [], [], []
        for u in fleets:
            h = stats.mean(u, HOVER)
            fw = [stats.mean(u, s) for s in fixed if np.isfinite(stats.mean(u, s))]
            if not np.isfinite(h) or not fw:
                continue
            r = h / min(fw)
            ratios.append(r)
            hov.append(h)
            if not r < TH_HOVER:
                bad.append(u)
        if ratios:
            num = "hover EE %s..%s; at most %.2f x the weakest fixed-wing" % (
                f3(min(hov)), f3(max(hov)), max(ratios))
            if bad:
                num += "; not far lower at U = " + ", ".join(map(str, bad))
            rows.append((5, c, num, th, "yes" if not bad else "no"))
        else:
            rows.append((5, c, "n/a", th, "n/a"))
    else:
        rows.append((5, c, "n/a (no hover data)", th, "n/a"))

    # (6) energy-saving good only for small fleets
    c = "the energy-saving orbit is good only for small fleets"
    th = "beats min-radius (EE > 1) at the smallest U but not at the largest"
    if stats.has(ENERGY_SAVING) and len(fleets) >= 2:
        es = {u: stats.mean(u, ENERGY_SAVING) for u in fleets
              if np.isfinite(stats.mean(u, ENERGY_SAVING))}
        if len(es) >= 2:
            u0, u1 = min(es), max(es)
            b0, b1 = es[u0] > 1.0, es[u1] > 1.0
            num = "EE %s at U = %d, %s at U = %d; beats min-radius at U = %d: %s, at U = %d: %s" \
                % (f3(es[u0]), u0, f3(es[u1]), u1, u0, "yes" if b0 else "no",
                   u1, "yes" if b1 else "no")
            holds = "yes" if b0 and not b1 else ("partly" if es[u0] > es[u1] and b0 else "no")
            rows.append((6, c, num, th, holds))
        else:
            rows.append((6, c, "n/a", th, "n/a"))
    else:
        rows.append((6, c, "n/a (needs energy-saving at >= 2 fleet sizes)", th, "n/a"))

    # (7) overtaking episode
    c = "DDQN overtakes all heuristics after ~100 training episodes"
    th = "overtaking episode <= %d" % TH_OVERTAKE
    if tr is not None and LEARNED in tr.series and tr.heuristics():
        ov = tr.overtake_episode()
        uu = "U = %d" % tr.uavs if tr.uavs is not None else "U = ?"
        if len(tr.files) > 1:
            uu += ", mean of %d seeds" % len(tr.files)
        if ov is None:
            num = "never stays ahead (%s, %d episodes, rolling window %d)" % (
                uu, len(tr.episodes), tr.window)
            rows.append((7, c, num, th, "no"))
        else:
            num = "ahead of all heuristics from episode %d of %d (%s, rolling window %d)" % (
                ov, len(tr.episodes), uu, tr.window)
            rows.append((7, c, num, th, "yes" if ov <= TH_OVERTAKE else "no"))
    else:
        rows.append((7, c, "n/a (no training.csv with ddqn)", th, "n/a"))

    # (8) oracle: per trial EE_ddqn / EE_oracle on the trials that have both, where the
    # episodes.csv files are at hand; else the ratio of the sweep's means (whose ddqn mean also
    # covers trials without an oracle run).
    if stats.has(ORACLE) and have:
        parts = []
        if stats.oracle_ratio:
            for u in sorted(stats.oracle_ratio):
                m, ci, n = stats.oracle_ratio[u]
                parts.append("U = %d: %.1f %% ± %.1f" % (u, 100.0 * m, 100.0 * ci))
            n = sum(v[2] for v in stats.oracle_ratio.values())
            how = ("mean over trials of EE_ddqn / EE_oracle on the %d trials with an oracle "
                   "run, ± 95 %% CI" % n)
        else:
            for u in fleets:
                o, d = stats.mean(u, ORACLE), stats.mean(u, LEARNED)
                if np.isfinite(o) and np.isfinite(d) and o > 0:
                    parts.append("U = %d: %.1f %%" % (u, 100.0 * d / o))
            how = "ratio of the sweep's mean normalised EEs"
        rows.append((8, "DDQN reaches X % of the oracle's EE (beyond the paper)",
                     "; ".join(parts) if parts else "n/a", how, "n/a"))
    return rows


def md_escape(s):
    return str(s).replace("|", "\\|")


KEY_PARAM = re.compile(r"(^|\.)(seed|version|uavs|episodes|train_episodes|eval_episodes|"
                       r"steps|timestep_s|learning_rate|discount|gamma|batch_size|"
                       r"replay_capacity|epsilon_\w+|target_period|loss|seeds|strategy|"
                       r"\w*density\w*|radius_(min|max)_m|height_(min|max)_m|"
                       r"initial_height_m|shared_parameters|communication|"
                       r"decision_order)$")


def write_report(root, layout, stats, tr, orbit_info, figures, outdir):
    lines = []
    title_dir = os.path.basename(os.path.abspath(root)) or root
    lines.append("# fwuav results: %s" % title_dir)
    lines.append("")
    kinds = []
    if stats.source and "sweep.csv" in layout.top:
        kinds.append("sweep")
    if "training.csv" in layout.top:
        kinds.append("train")
    if "episodes.csv" in layout.top or "steps.csv" in layout.top:
        kinds.append("evaluation")
    if layout.fleets and "sweep" not in kinds:
        kinds.append("per-fleet folders")
    lines.append("Run folder `%s` (%s). Generated by `scripts/fwuav_plot.py`; normalised "
                 "metrics are ratios to the min-radius orbit on the same trial (SPEC §5)."
                 % (os.path.abspath(root), ", ".join(kinds) or "unknown"))
    lines.append("")

    # Configuration
    lines.append("## Configuration")
    lines.append("")
    cpath, cfg = None, None
    try:
        cpath, cfg = layout.config()
    except InputError as exc:
        warn(str(exc))
    if cfg is None:
        lines.append("No config.json found.")
    else:
        flat = flatten(cfg) if isinstance(cfg, dict) else [("(value)", cfg)]
        seed = cfg.get("seed", "n/a") if isinstance(cfg, dict) else "n/a"
        version = cfg.get("version", "n/a") if isinstance(cfg, dict) else "n/a"
        lines.append("From `%s`: seed **%s**, version **%s**." % (
            rel(cpath, root), md_escape(seed), md_escape(version)))
        lines.append("")
        key = [(k, v) for k, v in flat if KEY_PARAM.search(k) and k not in ("seed", "version")]
        if key:
            lines.append("| parameter | value |")
            lines.append("|---|---|")
            for k, v in key:
                lines.append("| `%s` | %s |" % (k, md_escape(json.dumps(v))))
            lines.append("")
        lines.append("<details><summary>All parameters (%d)</summary>" % len(flat))
        lines.append("")
        lines.append("| parameter | value |")
        lines.append("|---|---|")
        for k, v in flat:
            lines.append("| `%s` | %s |" % (k, md_escape(json.dumps(v))))
        lines.append("")
        lines.append("</details>")
    lines.append("")

    # Figures
    lines.append("## Figures")
    lines.append("")
    captions = {
        "fig2_orbits": "Fig. 2 - 3D orbits of %s" % (
            "6 UAVs over one episode" if not orbit_info else
            "%d UAVs, episode %s, strategy %s, from `%s`" % (
                min(ORBIT_U, orbit_info["total_uavs"]), orbit_info["episode"],
                orbit_info["strategy"], rel(orbit_info["path"], root))),
        "fig3_training": "Fig. 3 - normalised EE per training episode%s" % (
            "" if tr is None else " (U = %s, rolling mean over %d episodes, centred; from %s)"
            % (tr.uavs if tr.uavs is not None else "?", tr.window,
               ", ".join("`%s`" % rel(p, root) for p in tr.files))),
        "fig4_ee": "Fig. 4 - normalised EE vs fleet size (mean and 95 % CI)",
        "fig5_throughput": "Fig. 5 - normalised throughput vs fleet size (mean and 95 % CI)",
        "fig6_energy": "Fig. 6 - normalised energy vs fleet size (mean and 95 % CI)",
    }
    for name in ["fig2_orbits", "fig3_training", "fig4_ee", "fig5_throughput", "fig6_energy"]:
        if name in figures:
            png = rel(os.path.join(outdir, name + ".png"), root)
            lines.append("**%s** ([PDF](%s))" % (captions[name],
                                                  rel(os.path.join(outdir, name + ".pdf"),
                                                      root)))
            lines.append("")
            lines.append("![%s](%s)" % (name, png))
        else:
            lines.append("**%s**: not produced (input absent)." % captions[name].split(" - ")[0])
        lines.append("")

    # Sweep table
    lines.append("## Sweep table")
    lines.append("")
    if stats.stats:
        src = stats.source if "sweep.csv" in layout.top else \
            "aggregated from episodes.csv (mean, Student-t 95 % CI)"
        if "sweep.csv" in layout.top:
            src = "`%s`" % rel(stats.source, root)
        lines.append("Mean ± 95 %% CI per strategy and fleet size; source: %s." % src)
        lines.append("")
        strategies = stats.strategies()
        for metric in METRICS:
            lines.append("**%s**" % METRIC_LABEL[metric])
            lines.append("")
            lines.append("| U | " + " | ".join(strategies) + " |")
            lines.append("|---:|" + "---:|" * len(strategies))
            for u in stats.fleets():
                cells = []
                for s in strategies:
                    m, ci, n = stats.get(u, s, metric)
                    cells.append("n/a" if not np.isfinite(m) else
                                 "%.3f ± %.3f" % (m, ci) if np.isfinite(ci) else "%.3f" % m)
                lines.append("| %d | %s |" % (u, " | ".join(cells)))
            lines.append("")
        # Per strategy: the oracle usually runs on the first K trials only.
        per = {}
        for u, s in stats.stats:
            per.setdefault(s, set()).add(stats.get(u, s, "norm_ee")[2])
        common = max((tuple(sorted(v)) for v in per.values()),
                     key=lambda t: sum(tuple(sorted(v)) == t for v in per.values()))
        text = ", ".join(map(str, common))
        odd = ["%s: %s" % (s, ", ".join(map(str, sorted(per[s]))))
               for s in order_strategies(list(per)) if tuple(sorted(per[s])) != common]
        if odd:
            text += " (" + "; ".join(odd) + ")"
        lines.append("Evaluation episodes per cell: %s." % text)
    else:
        lines.append("No sweep.csv or episodes.csv found.")
    lines.append("")

    # Claims
    lines.append("## Claims check (SPEC §8)")
    lines.append("")
    lines.append("Numbers come from the sweep table above (means over evaluation episodes) "
                 "and, for claim 7, from the training curve of Fig. 3: the first episode "
                 "from which DDQN's centred rolling-mean normalised EE stays above every "
                 "heuristic's rolling mean to the end of training. Gains are "
                 "100 × (normalised value − 1).")
    lines.append("")
    lines.append("| # | claim (paper) | our number | threshold | holds? |")
    lines.append("|---|---|---|---|---|")
    for num, c, ours, th, holds in claims(stats, tr):
        lines.append("| %s | %s | %s | %s | %s |" % (num, md_escape(c), md_escape(ours),
                                                     md_escape(th), holds))
    lines.append("")
    text = "\n".join(lines)
    path = os.path.join(root, "report.md")
    tmp = os.path.join(root, ".report.md.%d.tmp" % os.getpid())
    try:
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


# --------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------

def run(argv):
    ap = argparse.ArgumentParser(prog=PROG, description="Figures and report for fwuav runs.")
    ap.add_argument("dir", metavar="DIR", help="train, evaluation or sweep folder")
    ap.add_argument("--out", metavar="OUTDIR", help="figure folder (default DIR/figures)")
    ap.add_argument("--report", action="store_true", help="also write DIR/report.md")
    a = ap.parse_args(argv)
    root = a.dir
    if not os.path.isdir(root):
        raise InputError("%s: not a directory" % root)
    layout = Layout(root)
    if layout.empty():
        raise InputError("%s: no training.csv, episodes.csv, steps.csv or sweep.csv found"
                         % root)
    outdir = a.out or os.path.join(root, "figures")
    setup_matplotlib()
    figures = {}

    # Read everything first, so that bad input fails before any file is written.
    tracks, orbit_info = load_orbits(layout)
    tr = load_training(layout)
    if tr is not None and not len(tr.episodes):
        tr = None
    stats = load_sweep(layout)

    if tracks:
        if orbit_info["strategy"] != LEARNED:
            warn("fig2_orbits: no ddqn rows in any steps.csv; showing strategy '%s' from %s"
                 % (orbit_info["strategy"], orbit_info["path"]))
        if orbit_info["total_uavs"] < ORBIT_U:
            warn("fig2_orbits: only %d UAVs in %s" % (orbit_info["total_uavs"],
                                                     orbit_info["path"]))
        figures["fig2_orbits"] = fig_orbits(tracks, orbit_info, outdir)
    else:
        warn("fig2_orbits skipped: no steps.csv with rows under %s" % root)

    if tr is not None:
        if tr.uavs is not None and tr.uavs != TRAIN_U:
            warn("fig3_training: no U = %d training run; using U = %d" % (TRAIN_U, tr.uavs))
        figures["fig3_training"] = fig_training(tr, outdir)
    else:
        warn("fig3_training skipped: no training.csv with rows under %s" % root)

    if stats.stats:
        if "sweep.csv" not in layout.top:
            warn("no sweep.csv in %s; figs 4-6 aggregate episodes.csv" % root)
        for metric, name in (("norm_ee", "fig4_ee"), ("norm_throughput", "fig5_throughput"),
                             ("norm_energy", "fig6_energy")):
            figures[name] = fig_sweep(stats, metric, outdir, name)
    else:
        warn("fig4_ee, fig5_throughput, fig6_energy skipped: no sweep.csv or episodes.csv "
             "under %s" % root)

    for name in figures:
        print(os.path.join(outdir, name + ".png"))
    if a.report:
        print(write_report(root, layout, stats, tr, orbit_info, figures, outdir))
    return 0


def main():
    try:
        return run(sys.argv[1:])
    except InputError as exc:
        sys.stderr.write("%s: error: %s\n" % (PROG, str(exc).splitlines()[0]))
        return 2
    except KeyboardInterrupt:
        return 1


if __name__ == "__main__":
    sys.exit(main())

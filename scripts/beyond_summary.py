#!/usr/bin/env python3
"""Markdown tables of scripts/beyond_paper.sh's runs: oracle, mobility, ablations, scale.

Usage: beyond_summary.py OUT_DIR [QUICK_DIR] > summary.md   (standard library only)
QUICK_DIR: a sweep run with --oracle-trials, for the oracle table at every fleet size.
"""
import csv
import math
import os
import sys

T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}


def mean_ci(values):
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    m = sum(values) / n
    if n < 2:
        return m, 0.0
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, t975(n - 1) * s / math.sqrt(n)


def episodes(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def by_strategy(rows, key="norm_ee"):
    out = {}
    for r in rows:
        out.setdefault(r["strategy"], []).append(float(r[key]))
    return out


def fmt(m, ci):
    return f"{m:.3f} ± {ci:.3f}"


def t975(df):
    """Two-sided 95 % Student-t quantile (df >= 1; 1.96 beyond 30)."""
    if df in T975:
        return T975[df]
    return 2.04 if df <= 30 else 1.96


def job_episodes(job_dir):
    """Every episodes.csv row of a sweep job folder (uNN, or its seedK subfolders)."""
    rows = []
    for dirpath, _, files in sorted(os.walk(job_dir)):
        if "episodes.csv" in files:
            rows += episodes(os.path.join(dirpath, "episodes.csv"))
    return rows


def oracle_sources(out, quick):
    """(U, rows) per fleet size with oracle rows: the quick sweep's jobs, else OUT/oracle/uNN."""
    found = []
    if quick and os.path.isdir(quick):
        for d in sorted(os.listdir(quick)):
            if d.startswith("u") and d[1:].isdigit() and os.path.isdir(os.path.join(quick, d)):
                rows = job_episodes(os.path.join(quick, d))
                if any(r["strategy"] == "oracle" for r in rows):
                    found.append((int(d[1:]), rows, "sweep"))
    if not found and os.path.isdir(os.path.join(out, "oracle")):
        for d in sorted(os.listdir(os.path.join(out, "oracle"))):
            found.append((int(d[1:]), episodes(os.path.join(out, "oracle", d, "episodes.csv")),
                          "evaluate"))
    return sorted(found, key=lambda x: x[0])


def main(out, quick=None):
    print("## Oracle: how far the ddqn is from the best static orbits\n")
    sources = oracle_sources(out, quick)
    if sources and sources[0][2] == "sweep":
        print(f"From the sweep in `{quick}` (run with `--oracle-trials K`): the oracle on the "
              "first K evaluation trials of each fleet size; every column below is over those "
              "same trials. `ddqn / oracle` is the mean over trials of EE_ddqn / EE_oracle.\n")
    else:
        print("Same fresh trials for every strategy (evaluation seed 4242); the ddqn is the quick "
              "sweep's checkpoint of that fleet size. `ddqn / oracle` is the mean over trials of "
              "EE_ddqn / EE_oracle.\n")
    print("| U | trials | ddqn | energy-saving | random-walk | oracle | ddqn / oracle |")
    print("|---|---|---|---|---|---|---|")
    for u, rows, _ in sources:
        raw = {}
        for r in rows:
            raw.setdefault(r["episode"], {})[r["strategy"]] = r
        trials = [v for v in raw.values() if "oracle" in v]
        col = lambda name: mean_ci([float(v[name]["norm_ee"]) for v in trials])
        ratios = [float(v["ddqn"]["ee_bits_per_j"]) / float(v["oracle"]["ee_bits_per_j"])
                  for v in trials]
        m, ci = mean_ci(ratios)
        print(f"| {u} | {len(trials)} | {fmt(*col('ddqn'))} | {fmt(*col('energy-saving'))} | "
              f"{fmt(*col('random-walk'))} | {fmt(*col('oracle'))} | "
              f"{100 * m:.1f} % ± {100 * ci:.1f} |")

    print("\n## Mobile users (random waypoint), U = 10\n")
    print("The U = 10 ddqn trained on static users (last row: trained with vehicle-speed "
          "users, quick preset), evaluated on the same 40 fresh trials with users moving at the "
          "given speeds (no pause); normalised EE, mean ± 95 % CI.\n")
    print("| users | ddqn | min-radius | hover | random-walk | energy-saving |")
    print("|---|---|---|---|---|---|")
    for case, label in (("static", "static"), ("pedestrian", "pedestrian, 1-2 m/s"),
                        ("vehicle", "vehicle, 10-20 m/s"),
                        ("vehicle-trained", "vehicle, 10-20 m/s, ddqn trained on them")):
        p = os.path.join(out, "mobility", case, "episodes.csv")
        if not os.path.exists(p):
            continue
        s = by_strategy(episodes(p))
        cells = " | ".join(fmt(*mean_ci(s[k])) for k in
                           ("ddqn", "min-radius", "hover", "random-walk", "energy-saving"))
        print(f"| {label} | {cells} |")

    print("\n## Ablations at U = 10 (quick preset)\n")
    print("Each variant trained with several seeds (150 episodes each) and evaluated greedily on "
          "40 fresh trials per seed. `ddqn norm EE`: mean of the per-seed means ± 95 % CI over "
          "seeds (Student t), which covers training randomness; `Δ vs paper`: difference of "
          "those means ± its 95 % CI (Welch); `beyond CI`: whether that CI excludes 0.\n")
    print("| variant | seeds | ddqn norm EE | per-seed means | Δ vs paper | beyond CI | "
          "norm energy | norm throughput |")
    print("|---|---|---|---|---|---|---|---|")
    variants = {}
    for name in ("paper", "no-communication", "fixed-order", "shared-parameters", "stack-1",
                 "relu-heads"):
        root = os.path.join(out, "ablation", name)
        if not os.path.exists(os.path.join(root, "sweep.csv")):
            continue
        per_seed, energy, throughput = [], [], []
        for dirpath, _, files in sorted(os.walk(root)):
            if "episodes.csv" in files:
                rows = [r for r in episodes(os.path.join(dirpath, "episodes.csv"))
                        if r["strategy"] == "ddqn"]
                per_seed.append(sum(float(r["norm_ee"]) for r in rows) / len(rows))
                energy += [float(r["norm_energy"]) for r in rows]
                throughput += [float(r["norm_throughput"]) for r in rows]
        variants[name] = (per_seed, sum(energy) / len(energy),
                          sum(throughput) / len(throughput))
    base = variants.get("paper")
    for name, (per_seed, energy, throughput) in variants.items():
        m, ci = mean_ci(per_seed)
        delta, verdict = "", ""
        if base and name != "paper" and len(per_seed) > 1 and len(base[0]) > 1:
            mb, _ = mean_ci(base[0])
            va = sum((v - m) ** 2 for v in per_seed) / (len(per_seed) - 1) / len(per_seed)
            vb = sum((v - mb) ** 2 for v in base[0]) / (len(base[0]) - 1) / len(base[0])
            se = math.sqrt(va + vb)
            df = (va + vb) ** 2 / ((va ** 2 / (len(per_seed) - 1) if va else 0) +
                                   (vb ** 2 / (len(base[0]) - 1) if vb else 0) or 1e-300)
            half = t975(max(1, int(df))) * se
            delta = f"{m - mb:+.3f} ± {half:.3f}"
            verdict = ("**higher**" if m - mb - half > 0 else
                       "**lower**" if m - mb + half < 0 else "no")
        print(f"| {name} | {len(per_seed)} | {fmt(m, ci)} | "
              f"{', '.join(f'{v:.3f}' for v in per_seed)} | {delta} | {verdict} | "
              f"{energy:.3f} | {throughput:.3f} |")

    print("\n## Cost against fleet size\n")
    print("Wall time of one command on this 2-core machine (T = 250), divided by its 2 "
          "episodes: `simulate --strategy all` (min-radius, hover, random walk, energy-saving; "
          "1 thread) and `train` (ddqn and the heuristics; batch 64, 2 threads).\n")
    timings = {}
    with open(os.path.join(out, "timings.txt")) as f:
        for line in f:
            name, ms = line.split()
            timings[name] = float(ms) / 1000.0
    users = {}
    print("| U | users | simulate s / episode | train s / episode |")
    print("|---|---|---|---|")
    for u in (10, 20, 50, 100):
        sim = timings.get(f"scale_simulate_{u}")
        tr = timings.get(f"scale_train_{u}")
        if sim is None or tr is None:
            continue
        rows = episodes(os.path.join(out, "scale", f"sim{u}", "episodes.csv"))
        n = sum(int(r["users"]) for r in rows if r["strategy"] == "min-radius") / 2
        print(f"| {u} | {n:.0f} | {sim / 2:.2f} | {tr / 2:.2f} |")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: beyond_summary.py OUT_DIR [QUICK_DIR]")
    main(*sys.argv[1:])

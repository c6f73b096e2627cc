#!/usr/bin/env python3
"""Markdown tables of scripts/beyond_paper.sh's runs: oracle, mobility, ablations, scale.

Usage: beyond_summary.py OUT_DIR > summary.md   (standard library only)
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
    return m, T975.get(n - 1, 1.96 if n > 30 else 2.04) * s / math.sqrt(n)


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


def main(out):
    print("## Oracle: how far the ddqn is from the best static orbits\n")
    print("Same fresh trials for every strategy (evaluation seed 4242); the ddqn is the quick "
          "sweep's checkpoint of that fleet size. `ddqn / oracle` is the mean over trials of "
          "EE_ddqn / EE_oracle.\n")
    print("| U | trials | ddqn | energy-saving | random-walk | oracle | ddqn / oracle |")
    print("|---|---|---|---|---|---|---|")
    for d in sorted(os.listdir(os.path.join(out, "oracle"))):
        rows = episodes(os.path.join(out, "oracle", d, "episodes.csv"))
        s = by_strategy(rows)
        raw = {}
        for r in rows:
            raw.setdefault(r["episode"], {})[r["strategy"]] = float(r["ee_bits_per_j"])
        ratios = [v["ddqn"] / v["oracle"] for v in raw.values() if "oracle" in v]
        m, ci = mean_ci(ratios)
        print(f"| {int(d[1:])} | {len(s['oracle'])} | {fmt(*mean_ci(s['ddqn']))} | "
              f"{fmt(*mean_ci(s['energy-saving']))} | {fmt(*mean_ci(s['random-walk']))} | "
              f"{fmt(*mean_ci(s['oracle']))} | {100 * m:.1f} % ± {100 * ci:.1f} |")

    print("\n## Mobile users (random waypoint), U = 10\n")
    print("The U = 10 ddqn trained on static users, evaluated on 40 fresh trials with users "
          "moving at the given speeds (no pause); normalised EE, mean ± 95 % CI.\n")
    print("| users | ddqn | min-radius | hover | random-walk | energy-saving |")
    print("|---|---|---|---|---|---|")
    for case, label in (("static", "static"), ("pedestrian", "pedestrian, 1-2 m/s"),
                        ("vehicle", "vehicle, 10-20 m/s")):
        p = os.path.join(out, "mobility", case, "episodes.csv")
        if not os.path.exists(p):
            continue
        s = by_strategy(episodes(p))
        cells = " | ".join(fmt(*mean_ci(s[k])) for k in
                           ("ddqn", "min-radius", "hover", "random-walk", "energy-saving"))
        print(f"| {label} | {cells} |")

    print("\n## Ablations at U = 10 (quick preset)\n")
    print("Each variant trained with several seeds (150 episodes each) and evaluated on 40 fresh "
          "trials per seed; normalised EE of the ddqn pooled over seeds, mean ± 95 % CI over "
          "episodes, and the per-seed means.\n")
    print("| variant | ddqn norm EE | per-seed means | norm energy | norm throughput |")
    print("|---|---|---|---|---|")
    for name in ("paper", "no-communication", "fixed-order", "shared-parameters", "stack-1",
                 "relu-heads"):
        root = os.path.join(out, "ablation", name)
        if not os.path.exists(os.path.join(root, "sweep.csv")):
            continue
        with open(os.path.join(root, "sweep.csv")) as f:
            row = next(r for r in csv.DictReader(f) if r["strategy"] == "ddqn")
        per_seed = []
        for dirpath, _, files in sorted(os.walk(root)):
            if "episodes.csv" in files:
                s = by_strategy(episodes(os.path.join(dirpath, "episodes.csv")))
                per_seed.append(sum(s["ddqn"]) / len(s["ddqn"]))
        print(f"| {name} | {fmt(float(row['norm_ee_mean']), float(row['norm_ee_ci95']))} | "
              f"{', '.join(f'{v:.3f}' for v in per_seed)} | "
              f"{float(row['norm_energy_mean']):.3f} | {float(row['norm_throughput_mean']):.3f} |")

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
    if len(sys.argv) != 2:
        sys.exit("usage: beyond_summary.py OUT_DIR")
    main(sys.argv[1])

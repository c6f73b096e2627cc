#!/usr/bin/env python3
"""Write a synthetic experiments/beyond_paper.sh output folder, for testing
experiments/beyond_summary.py.

Usage: python3 experiments/tests/make_fake_beyond.py ROOT
Creates ROOT/quick (a sweep with oracle rows: u02/ with one seed, u04/seed0, u04/seed1) and
ROOT/beyond (mobility/, ablation/, scale/, timings.txt). The values are designed so that the
summary's numbers can be computed by hand (see DESIGN and tests/python/test_beyond_summary.py).
Standard library only.
"""

import os
import sys
from collections.abc import Sequence

HEADER = (
    "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
    "norm_throughput,norm_energy"
)
HEURISTICS = ["min-radius", "hover", "random-walk", "energy-saving"]

# DESIGN
MOBILITY_EPISODES = 40
# Mobility: norm_ee alternates mean + d, mean - d over the 40 episodes (d = 0 for min-radius).
MOBILITY = {
    "ddqn": (1.5, 0.1),
    "min-radius": (1.0, 0.0),
    "hover": (0.26, 0.01),
    "random-walk": (1.25, 0.05),
    "energy-saving": (1.45, 0.2),
}
ORACLE_TRIALS = 4  # of 12 trials per seed
# Ablation per-seed ddqn means (each seed: 4 episodes of mean +- 0.01).
ABLATION = {"paper": [1.55, 1.56, 1.54, 1.55, 1.55], "fixed-order": [1.50, 1.51, 1.49, 1.50, 1.51]}


def write(path: str, lines: Sequence[str]) -> None:
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER + "\n" + "\n".join(lines) + "\n")


def row(
    ep: int,
    strategy: str,
    uavs: int,
    ee: float,
    norm_ee: float,
    users: int = 100,
    norm_thr: float = 1.0,
    norm_en: float = 1.0,
) -> str:
    return "%d,%s,%d,%d,1e9,1e3,%r,%r,%r,%r" % (
        ep,
        strategy,
        uavs,
        users,
        ee,
        norm_ee,
        norm_thr,
        norm_en,
    )


def oracle_job(uavs: int, seed: int) -> list[str]:
    """12 trials; min-radius EE 1e6 bits/J; ddqn / oracle = 0.8 + 0.02 seed on even trials and
    0.9 + 0.02 seed on odd ones (oracle EE 2e6)."""
    lines = []
    for e in range(12):
        ratio = (0.8 if e % 2 == 0 else 0.9) + 0.02 * seed
        lines.append(row(e, "ddqn", uavs, 2e6 * ratio, 2.0 * ratio))
        for h in HEURISTICS:
            lines.append(row(e, h, uavs, 1e6, 1.0))
        if e < ORACLE_TRIALS:
            lines.append(row(e, "oracle", uavs, 2e6, 2.0))
    return lines


def mobility(users_shift: float) -> list[str]:
    lines = []
    for e in range(MOBILITY_EPISODES):
        sign = 1.0 if e % 2 == 0 else -1.0
        for s, (m, d) in MOBILITY.items():
            v = m + users_shift + sign * d if s != "min-radius" else 1.0
            lines.append(row(e, s, 10, v * 1e6, v))
    return lines


def ablation_seed(mean: float) -> list[str]:
    lines = []
    for e, d in enumerate((0.01, -0.01, 0.01, -0.01)):
        lines.append(row(e, "ddqn", 10, (mean + d) * 1e6, mean + d, norm_thr=0.98, norm_en=0.6))
        lines.append(row(e, "min-radius", 10, 1e6, 1.0))
    return lines


def main(root: str) -> None:
    quick = os.path.join(root, "quick")
    out = os.path.join(root, "beyond")
    write(os.path.join(quick, "u02", "episodes.csv"), oracle_job(2, 0))
    for seed in (0, 1):
        write(os.path.join(quick, "u04", "seed%d" % seed, "episodes.csv"), oracle_job(4, seed))
    for k, case in enumerate(("static", "pedestrian", "vehicle", "vehicle-trained")):
        write(os.path.join(out, "mobility", case, "episodes.csv"), mobility(0.0 if k < 3 else -0.1))
    for name, means in ABLATION.items():
        d = os.path.join(out, "ablation", name)
        for seed, m in enumerate(means):
            write(os.path.join(d, "seed%d" % seed, "episodes.csv"), ablation_seed(m))
        with open(os.path.join(d, "sweep.csv"), "w") as f:
            f.write("uavs,strategy,episodes\n")
    write(
        os.path.join(out, "scale", "sim10", "episodes.csv"),
        [
            row(0, "min-radius", 10, 1e6, 1.0, users=500),
            row(1, "min-radius", 10, 1e6, 1.0, users=520),
        ],
    )
    with open(os.path.join(out, "timings.txt"), "w") as f:
        f.write("scale_simulate_10 2000\nscale_train_10 5000\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_fake_beyond.py ROOT")
    main(sys.argv[1])

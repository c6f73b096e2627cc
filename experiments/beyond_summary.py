#!/usr/bin/env python3
"""Markdown tables of experiments/beyond_paper.sh's runs: oracle, mobility, ablations, scale.

Usage: beyond_summary.py OUT_DIR [QUICK_DIR] > summary.md   (the venv's python: it imports fwuav)
QUICK_DIR: a sweep run with --oracle-trials, for the oracle table at every fleet size.

Confidence intervals come from fwuav.stats (python/fwuav; the same Student t as the C++). The
oracle and mobility CIs are over evaluation episodes (trials) of the training seed(s) named in
their captions, so they do not cover training randomness; the ablation CIs are over seeds.
Exit status 2 with a one-line message naming the path on bad input; nothing is printed then.
"""

import os
import sys
from collections.abc import Sequence
from typing import Any

from fwuav.csvio import read_records
from fwuav.errors import InputError, summary_main
from fwuav.report.layout import Layout
from fwuav.report.trials import TrialTable, pooled
from fwuav.stats import MeanCi, mean_ci95, sample_mean
from fwuav.strategies import ENERGY_SAVING, LEARNED, ORACLE, RANDOM_WALK

PROG = "beyond_summary"
USAGE = "beyond_summary.py OUT_DIR [QUICK_DIR]"
EP_COLS = [
    "episode",
    "strategy",
    "users",
    "ee_bits_per_j",
    "norm_ee",
    "norm_throughput",
    "norm_energy",
]
EP_NUMERIC = ["users", "ee_bits_per_j", "norm_ee", "norm_throughput", "norm_energy"]
MOBILITY_STRATEGIES = ("ddqn", "min-radius", "hover", "random-walk", "energy-saving")
MOBILITY_CASES = (
    ("static", "static"),
    ("pedestrian", "pedestrian, 1-2 m/s"),
    ("vehicle", "vehicle, 10-20 m/s"),
    ("vehicle-trained", "vehicle, 10-20 m/s, ddqn trained on them"),
)
ABLATIONS = (
    "paper",
    "no-communication",
    "fixed-order",
    "shared-parameters",
    "stack-1",
    "relu-heads",
)
SCALE_FLEETS = (10, 20, 50, 100)
ORACLE_COLUMNS = (LEARNED, ENERGY_SAVING, RANDOM_WALK)  # compared with the oracle per trial

Row = dict[str, Any]


def episodes(path: str) -> list[Row]:
    """The rows of an episodes.csv (numeric columns as floats)."""
    return read_records(path, EP_COLS, EP_NUMERIC)


def by_strategy(
    rows: Sequence[Row], path: str, names: Sequence[str], key: str = "norm_ee"
) -> dict[str, list[float]]:
    """{strategy: [key values]} for ``names``; each must have rows."""
    out: dict[str, list[float]] = {}
    for r in rows:
        out.setdefault(str(r["strategy"]), []).append(float(r[key]))
    for name in names:
        if name not in out:
            raise InputError("%s: no '%s' rows" % (path, name))
    return out


def fmt(m: float, ci: float) -> str:
    return f"{m:.3f} ± {ci:.3f}"


OracleSource = tuple[int, list[str], str]  # (U, episodes.csv files, "sweep" / "evaluate")


def oracle_sources(out: str, quick: str | None) -> list[OracleSource]:
    """Per fleet size with oracle rows: the quick sweep's job folders (uNN/ and its seedK/ and
    learners' folders below), else OUT/oracle/uNN/."""
    found: list[OracleSource] = []
    if quick and os.path.isdir(quick):
        layout = Layout(quick)
        for u in sorted(layout.fleets):
            files = [p for _, p in layout.leaves_with("episodes.csv", u)]
            if any(ORACLE in TrialTable([p]).strategies() for p in files):
                found.append((u, files, "sweep"))
    if not found and os.path.isdir(os.path.join(out, "oracle")):
        for u, p in Layout(os.path.join(out, "oracle")).leaves_with("episodes.csv"):
            found.append((u, [p], "evaluate"))
    return found


def ci_over_trials(seed_counts: Sequence[int]) -> str:
    """What the oracle table's CIs are over, given the training seeds per fleet size."""
    n = sorted(set(seed_counts)) or [1]
    if n == [1]:
        return (
            "over those trials, i.e. over evaluation episodes of one training seed "
            "(training randomness not covered)"
        )
    return (
        "over those trials, i.e. over the evaluation episodes of %s training seeds pooled "
        "per fleet size (not a CI over seeds)" % " or ".join(map(str, n))
    )


def oracle_table(out: str, quick: str | None) -> list[str]:
    lines = ["## Oracle: how far the ddqn is from the best static orbits\n"]
    sources = oracle_sources(out, quick)
    over = "± 95 % CI " + ci_over_trials([len(s[1]) for s in sources])
    if sources and sources[0][2] == "sweep":
        lines.append(
            f"From the sweep in `{quick}` (run with `--oracle-trials K`): the oracle on "
            "the first K evaluation trials of each fleet size; every column below is "
            "over those same trials. `ddqn / oracle` is the mean over trials of "
            f"EE_ddqn / EE_oracle. Normalised EE, mean {over}.\n"
        )
    else:
        lines.append(
            "Same fresh trials for every strategy (evaluation seed 4242); the ddqn is "
            "the quick sweep's checkpoint of that fleet size. `ddqn / oracle` is the "
            f"mean over trials of EE_ddqn / EE_oracle. Normalised EE, mean {over}.\n"
        )
    lines.append(
        "| U | trials | ddqn | energy-saving | random-walk | oracle | "
        "ddqn / oracle (± CI over trials) |"
    )
    lines.append("|---|---|---|---|---|---|---|")
    for u, files, _ in sources:
        # Every oracle trial, paired (fwuav.report.trials) with each strategy's row on it.
        table = TrialTable(files, ["ee_bits_per_j", "norm_ee"])
        norm = {
            name: pooled(table.pairs(ORACLE, name, "norm_ee", require=True).get(u, {}))
            for name in ORACLE_COLUMNS
        }
        ee = pooled(table.pairs(ORACLE, LEARNED, "ee_bits_per_j", require=True).get(u, {}))

        def col(name: str) -> str:
            return fmt(*mean_ci95(b for _, b in norm[name])[:2])  # noqa: B023 (called in the loop)

        m, ci, _ = mean_ci95(b / a for a, b in ee)
        lines.append(
            f"| {u} | {len(ee)} | {col(LEARNED)} | {col(ENERGY_SAVING)} | "
            f"{col(RANDOM_WALK)} | {fmt(*mean_ci95(a for a, _ in norm[LEARNED])[:2])} | "
            f"{100 * m:.1f} % ± {100 * ci:.1f} |"
        )
    return lines


def mobility_table(out: str) -> list[str]:
    lines = [
        "\n## Mobile users (random waypoint), U = 10\n",
        "The U = 10 ddqn trained on static users (last row: trained with vehicle-speed "
        "users, quick preset), evaluated on the same 40 fresh trials with users moving at "
        "the given speeds (no pause); normalised EE, mean ± 95 % CI over the 40 evaluation "
        "episodes of one training seed (training randomness not covered: see the ablation "
        "table for the spread over seeds).\n",
        "| users (CI over episodes, one seed) | ddqn | min-radius | hover | random-walk | "
        "energy-saving |",
        "|---|---|---|---|---|---|",
    ]
    for case, label in MOBILITY_CASES:
        p = os.path.join(out, "mobility", case, "episodes.csv")
        if not os.path.exists(p):
            continue
        s = by_strategy(episodes(p), p, MOBILITY_STRATEGIES)
        cells = " | ".join(fmt(*mean_ci95(s[k])[:2]) for k in MOBILITY_STRATEGIES)
        lines.append(f"| {label} | {cells} |")
    return lines


def ablation_variant(root: str) -> tuple[dict[str, list[float]], float, float]:
    """({seed folder: the ddqn's norm EE per evaluation episode}, pooled mean norm energy,
    pooled mean norm throughput) of one variant's sweep (seedK/ folders, or one job)."""
    per_seed: dict[str, list[float]] = {}
    energy: list[float] = []
    throughput: list[float] = []
    for dirpath, _, files in sorted(os.walk(root)):
        if "episodes.csv" in files:
            p = os.path.join(dirpath, "episodes.csv")
            rows = sorted(
                (r for r in episodes(p) if r["strategy"] == "ddqn"), key=lambda r: r["episode"]
            )
            if not rows:
                raise InputError("%s: no 'ddqn' rows" % p)
            per_seed[os.path.relpath(dirpath, root)] = [float(r["norm_ee"]) for r in rows]
            energy += [float(r["norm_energy"]) for r in rows]
            throughput += [float(r["norm_throughput"]) for r in rows]
    if not per_seed:
        raise InputError("%s: no episodes.csv below it" % root)
    return per_seed, sample_mean(energy), sample_mean(throughput)


def paired_over_seeds(
    variant: dict[str, list[float]], base: dict[str, list[float]], root: str
) -> MeanCi:
    """The variant's ddqn minus the paper's, paired: per training seed the mean difference
    over the evaluation trials both flew (the same sweep seed gives every variant the same
    training seeds and trials), then the mean and 95 % CI over seeds."""
    if sorted(variant) != sorted(base):
        raise InputError(
            "%s: seeds %s, the paper variant's %s: cannot pair"
            % (root, ", ".join(sorted(variant)), ", ".join(sorted(base)))
        )
    diffs = []
    for seed, values in variant.items():
        if len(values) != len(base[seed]):
            raise InputError(
                "%s: %d evaluation trials, the paper variant's %d: cannot pair"
                % (os.path.join(root, seed), len(values), len(base[seed]))
            )
        diffs.append(sample_mean([v - b for v, b in zip(values, base[seed], strict=True)]))
    return mean_ci95(diffs)


def ablation_table(out: str) -> list[str]:
    lines = [
        "\n## Ablations at U = 10 (quick preset)\n",
        "Each variant trained with several seeds (150 episodes each) and evaluated greedily "
        "on 40 fresh trials per seed. `ddqn norm EE`: mean of the per-seed means ± 95 % CI "
        "over seeds (Student t), which covers training randomness; `Δ vs paper`: the "
        "variant's ddqn minus the paper's, paired per trial (each training seed's mean "
        "difference over the trials both flew, then the mean ± 95 % CI over seeds); "
        "`verdict`: higher or lower where that CI excludes 0, else tied.\n",
        "| variant | seeds | ddqn norm EE | per-seed means | Δ vs paper | verdict | "
        "norm energy | norm throughput |",
        "|---|---|---|---|---|---|---|---|",
    ]
    variants = {}
    for name in ABLATIONS:
        root = os.path.join(out, "ablation", name)
        if os.path.exists(os.path.join(root, "sweep.csv")):
            variants[name] = ablation_variant(root)
    base = variants.get("paper")
    for name, (per_seed, energy, throughput) in variants.items():
        means = [sample_mean(v) for v in per_seed.values()]
        m, ci, _ = mean_ci95(means)
        delta, verdict = "", ""
        if base and name != "paper" and len(per_seed) > 1:
            d, half, _ = paired_over_seeds(per_seed, base[0], os.path.join(out, "ablation", name))
            delta = f"{d:+.3f} ± {half:.3f}"
            verdict = "**higher**" if d - half > 0 else "**lower**" if d + half < 0 else "tied"
        lines.append(
            f"| {name} | {len(per_seed)} | {fmt(m, ci)} | "
            f"{', '.join(f'{v:.3f}' for v in means)} | {delta} | {verdict} | "
            f"{energy:.3f} | {throughput:.3f} |"
        )
    return lines


def read_timings(path: str) -> dict[str, float]:
    """{name: seconds} of beyond_paper.sh's timings.txt ("NAME milliseconds" lines)."""
    timings = {}
    try:
        with open(path) as f:
            text = f.read()
    except OSError as exc:
        raise InputError("cannot read %s: %s" % (path, exc.strerror or exc))
    for lineno, line in enumerate(text.splitlines(), start=1):
        parts = line.split()
        try:
            name, ms = parts
            timings[name] = float(ms) / 1000.0
        except ValueError:
            raise InputError("%s:%d: expected 'NAME milliseconds', got '%s'" % (path, lineno, line))
    return timings


def scale_table(out: str) -> list[str]:
    lines = [
        "\n## Cost against fleet size\n",
        "Wall time of one command on this 2-core machine (T = 250), divided by its 2 "
        "episodes: `simulate --strategy all` (min-radius, hover, random walk, energy-saving; "
        "1 thread) and `train` (ddqn and the heuristics; batch 64, 2 threads).\n",
    ]
    timings = read_timings(os.path.join(out, "timings.txt"))
    lines += ["| U | users | simulate s / episode | train s / episode |", "|---|---|---|---|"]
    for u in SCALE_FLEETS:
        sim = timings.get(f"scale_simulate_{u}")
        tr = timings.get(f"scale_train_{u}")
        if sim is None or tr is None:
            continue
        rows = episodes(os.path.join(out, "scale", f"sim{u}", "episodes.csv"))
        n = sum(float(r["users"]) for r in rows if r["strategy"] == "min-radius") / 2
        lines.append(f"| {u} | {n:.0f} | {sim / 2:.2f} | {tr / 2:.2f} |")
    return lines


def summary(out: str, quick: str | None = None) -> str:
    """The whole summary.md text."""
    lines = oracle_table(out, quick) + mobility_table(out) + ablation_table(out) + scale_table(out)
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 2))

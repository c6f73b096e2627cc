#!/usr/bin/env python3
"""The generated sections of docs/results-worlds.md, from experiments/worlds.sh's runs.

Usage: worlds_summary.py DOC DATA_DIR     writes DOC's generated sections (DATA_DIR:
                                          docs/data/worlds, one folder per world)
       worlds_summary.py --orbits RUN_DIR > orbits.csv
                                          the orbits flown on the shared trials of one world's
                                          run (its oracle/u06/*/steps.csv, not committed)

A world's folder (WORLD/, in experiments/worlds.sh's layout) holds its sweep (sweep.csv, uNN/seedK/
and uNN/ddqn-improved/seedK/: 3 training seeds, each evaluated on 40 trials of its own), its
oracle runs (oracle/uNN/reference/: both oracles and the heuristics on 10 shared trials;
oracle/uNN/LEARNER-seedK/: each trained policy on those trials), orbits.csv and report.md
(`fwuav report WORLD --out docs/figures-worlds/WORLD --report`: Fig. 4 and the paper's claims
checked with its rules). Written into DOC between ``<!-- generated: NAME -->`` markers:

- overview: per world and claim, the report's verdict; the worlds not yet run are named;
- answer: per claim of the paper's conclusion about its DDQN, the worlds where it holds, in words;
- across: per world (the paper's first), the learners' and oracle-transit's orbits at U = 6
  and the learners' shares of oracle-transit at every fleet size (as in the world sections);
- cost: the wall time of each world's run (the sweep: its jobs' timing.json; the oracle runs:
  times.txt) and the CPU its jobs name;
- world-WORLD: per fleet size, each strategy's normalised EE (mean ± 95 % CI over the 3 seeds'
  means, each over its 40 trials: the heuristics' trials differ per seed too), its share of
  oracle-transit's EE on the shared trials (the learners: mean over trials per seed, CI over
  seeds; the heuristics: CI over the trials), the paired difference ddqn − energy-saving (per
  seed the mean difference over its trials, CI over seeds) and the orbits at U = 6.

Statistics from fwuav.stats (Student t); pairing through fwuav.report.trials.TrialTable.
Exit status 2 with a one-line message naming the path on bad input; DOC untouched then.
"""

import csv
import glob
import io
import json
import os
import sys
from collections.abc import Sequence

from paper_doc import splice

from fwuav.csvio import read_records, write_text_atomically
from fwuav.errors import InputError, summary_main
from fwuav.report.claims import claims
from fwuav.report.layout import Layout
from fwuav.report.sweep import load_sweep
from fwuav.report.training import load_training
from fwuav.report.trials import TrialTable, ratios
from fwuav.stats import MeanCi, mean_ci95, sample_mean
from fwuav.strategies import (
    ENERGY_SAVING,
    HEURISTICS,
    IMPROVED,
    LEARNED,
    ORACLE_TRANSIT,
    is_learner,
    order_strategies,
)

PROG = "worlds_summary"
USAGE = "worlds_summary.py DOC DATA_DIR | worlds_summary.py --orbits RUN_DIR"
WORLDS = (  # experiments/worlds.sh's order; the paper's world last, as the reference
    "urban",
    "uma-av-sampled",
    "hotspots",
    "urban-hotspots",
    "urban-power",
    "dense-urban",
    "paper",
)
LEARNERS = (LEARNED, IMPROVED)
ORBIT_U = 6  # the fleet size whose orbits are logged (steps.csv of the oracle runs)
ORBIT_COLS = ["file", "strategy", "episodes", "radius_m", "height_m"]


def fmt(m: MeanCi, digits: int = 3) -> str:
    return "%.*f ± %.*f" % (digits, m.mean, digits, m.ci95)


def orbits_csv(run_dir: str) -> str:
    """orbits.csv of one world's run: per steps.csv under oracle/u06/ and strategy, the mean
    radius and height over its UAVs and the second half of each episode (t > T/2: the orbit a
    strategy settles on), over all its episodes."""
    files = sorted(glob.glob(os.path.join(run_dir, "oracle", "u%02d" % ORBIT_U, "*", "steps.csv")))
    if not files:
        raise InputError("%s: no oracle/u%02d/*/steps.csv" % (run_dir, ORBIT_U))
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(ORBIT_COLS)
    for p in files:
        rows = read_records(p, ["episode", "strategy", "t", "radius_m", "height_m"], ["t"])
        steps = max(float(r["t"]) for r in rows)
        acc: dict[str, tuple[list[float], list[float], set[str]]] = {}
        for r in rows:
            if float(r["t"]) > steps / 2:
                a = acc.setdefault(str(r["strategy"]), ([], [], set()))
                a[0].append(float(r["radius_m"]))
                a[1].append(float(r["height_m"]))
                a[2].add(str(r["episode"]))
        name = os.path.basename(os.path.dirname(p))
        for s in order_strategies(acc):
            rad, hgt, eps = acc[s]
            w.writerow([name, s, len(eps), "%.1f" % sample_mean(rad), "%.1f" % sample_mean(hgt)])
    return out.getvalue()


def sweep_files(world_dir: str) -> list[str]:
    return [p for _, p in Layout(world_dir).leaves_with("episodes.csv")]


def per_seed_means(table: TrialTable, strategy: str, u: int) -> list[float]:
    """The mean normalised EE of ``strategy`` at U = ``u`` in each file (a seed's job)."""
    out = []
    for per in table.rows.values():
        vals = [v["norm_ee"] for t, v in per.get(strategy, []) if t[-2] == u]
        if vals:
            out.append(sample_mean(vals))
    return out


def oracle_shares(world_dir: str, u: int) -> dict[str, MeanCi]:
    """{strategy: share of oracle-transit's EE} on the shared trials of oracle/uNN/: a learner's
    mean over trials per seed, CI over seeds; a heuristic's CI over trials."""
    ref = os.path.join(world_dir, "oracle", "u%02d" % u, "reference", "episodes.csv")
    if not os.path.isfile(ref):
        return {}
    learner_files = sorted(
        glob.glob(os.path.join(world_dir, "oracle", "u%02d" % u, "*-seed*", "episodes.csv"))
    )
    table = TrialTable([ref, *learner_files], ["ee_bits_per_j", "norm_ee"])
    out: dict[str, MeanCi] = {}
    for s in table.strategies():
        if s == ORACLE_TRANSIT:
            continue
        per_file = table.pairs(s, ORACLE_TRANSIT, "ee_bits_per_j", require=True).get(u, {})
        if is_learner(s):
            out[s] = mean_ci95(sample_mean(ratios(p)) for p in per_file.values())
        else:
            out[s] = mean_ci95(r for p in per_file.values() for r in ratios(p))
    return out


def verdict(m: MeanCi) -> str:
    lo, hi = m.mean - m.ci95, m.mean + m.ci95
    return "higher" if lo > 0 else "lower" if hi < 0 else "tied"


def orbit_means(world_dir: str) -> dict[str, tuple[MeanCi, MeanCi]]:
    """{strategy: (radius, height)} at U = ORBIT_U from the world's orbits.csv (a learner's
    mean ± CI over its seeds' files; the oracle, which starts on its orbits, left out), or {}."""
    path = os.path.join(world_dir, "orbits.csv")
    if not os.path.isfile(path):
        return {}
    by: dict[str, list[tuple[float, float]]] = {}
    for r in read_records(path, ORBIT_COLS, ["episodes", "radius_m", "height_m"]):
        by.setdefault(str(r["strategy"]), []).append((float(r["radius_m"]), float(r["height_m"])))
    return {
        s: (mean_ci95(x for x, _ in by[s]), mean_ci95(y for _, y in by[s]))
        for s in order_strategies(by)
        if s != "oracle"
    }


def world_section(world_dir: str) -> str:
    """The tables of one world (see the module docstring)."""
    table = TrialTable(sweep_files(world_dir), ["norm_ee"])
    strategies = [s for s in table.strategies() if s in LEARNERS or s in HEURISTICS]
    fleets = sorted(
        {t[-2] for per in table.rows.values() for rows in per.values() for t, _ in rows}
    )
    lines = [
        "Normalised EE (min-radius = 1 on each trial), mean ± 95 % CI over the 3 training "
        "seeds' means (each over its own 40 trials):",
        "",
        "| U | " + " | ".join(strategies) + " | ddqn − energy-saving (paired) |",
        "|---|" + "---|" * (len(strategies) + 1),
    ]
    for u in fleets:
        cells = [fmt(mean_ci95(per_seed_means(table, s, u))) for s in strategies]
        diffs = [
            sample_mean([a - b for a, b in pairs])
            for pairs in table.pairs(LEARNED, ENERGY_SAVING).get(u, {}).values()
        ]
        d = mean_ci95(diffs)
        lines.append("| %d | %s | %s (%s) |" % (u, " | ".join(cells), fmt(d), verdict(d)))
    shares = {u: oracle_shares(world_dir, u) for u in fleets}
    named = order_strategies(s for got in shares.values() for s in got)
    if named:
        lines += [
            "",
            "Share of oracle-transit's EE on its 10 shared trials per fleet size, % (learners: "
            "mean over the trials per seed, 95 % CI over the 3 seeds; heuristics and the oracle: "
            "CI over the trials):",
            "",
            "| U | " + " | ".join(named) + " |",
            "|---|" + "---|" * len(named),
        ]
        for u in fleets:
            cells = [
                fmt(MeanCi(100 * m.mean, 100 * m.ci95, m.n), 1) if (m := shares[u].get(s)) else "–"
                for s in named
            ]
            lines.append("| %d | %s |" % (u, " | ".join(cells)))
    orbits = orbit_means(world_dir)
    if orbits:
        lines += [
            "",
            "Orbits at U = %d on the shared trials (mean radius and height over the UAVs and "
            "the second half of each episode, m; learners: mean ± 95 %% CI over the seeds):"
            % ORBIT_U,
            "",
            "| strategy | radius (m) | height (m) |",
            "|---|---|---|",
        ]
        for s, (rad, hgt) in orbits.items():
            lines.append("| %s | %s | %s |" % (s, fmt(rad, 0), fmt(hgt, 0)))
    return "\n".join(lines)


def world_claims(world_dir: str) -> dict[str, tuple[str, str]]:
    """{claim number: (claim, verdict)} of `fwuav report`'s claims check on the world's sweep."""
    layout = Layout(world_dir)
    return {str(r[0]): (r[1], r[4]) for r in claims(load_sweep(layout), load_training(layout))}


def overview(data_dir: str, done: Sequence[str]) -> str:
    """The verdict of every claim in every world run, then the claims' wording."""
    if not done:
        return "No world run yet."
    per = {w: world_claims(os.path.join(data_dir, w)) for w in done}
    numbers = list(dict.fromkeys(n for got in per.values() for n in got))
    lines = [
        "| world | " + " | ".join(numbers) + " |",
        "|---|" + "---|" * len(numbers),
    ]
    for w in done:
        cells = [per[w][n][1] if n in per[w] else "–" for n in numbers]
        lines.append("| %s | %s |" % (w, " | ".join(cells)))
    wording = {n: got[n][0] for got in per.values() for n in got if "(" not in n}
    if wording:
        lines += [
            "",
            'The claims (as `fwuav report` words them; "N (ddqn-improved)" is claim N '
            "about ddqn-improved):",
            "",
        ]
        lines += ["- %s: %s" % (n, text) for n, text in wording.items()]
    todo = [w for w in WORLDS if w not in done]
    if todo:
        lines += ["", "Not yet run: " + ", ".join(todo) + "."]
    return "\n".join(lines)


ACROSS = (*LEARNERS, ORACLE_TRANSIT)  # the strategies compared across the worlds


def across(data_dir: str, done: Sequence[str]) -> str:
    """The learners' orbits at U = ORBIT_U and their shares of oracle-transit at every fleet
    size, one row per world (the paper's first: the reference), from the world sections' data."""
    if not done:
        return "No world run yet."
    worlds = sorted(done, key=lambda w: w != "paper")  # stable: the rest in WORLDS' order
    head = " | ".join("%s radius | %s height" % (s, s) for s in ACROSS)
    lines = [
        "Orbits at U = %d on the shared trials (m; learners: mean ± 95 %% CI over the seeds):"
        % ORBIT_U,
        "",
        "| world | " + head + " |",
        "|---|" + "---|" * (2 * len(ACROSS)),
    ]
    for w in worlds:
        orbits = orbit_means(os.path.join(data_dir, w))
        cells = []
        for s in ACROSS:
            got = orbits.get(s)
            cells += [fmt(got[0], 0), fmt(got[1], 0)] if got else ["–", "–"]
        lines.append("| %s | %s |" % (w, " | ".join(cells)))
    fleets = sorted(
        {
            int(os.path.basename(os.path.dirname(p))[1:])
            for w in worlds
            for p in glob.glob(os.path.join(data_dir, w, "oracle", "u[0-9]*", "reference"))
        }
    )
    shares = {w: {u: oracle_shares(os.path.join(data_dir, w), u) for u in fleets} for w in worlds}
    lines += [
        "",
        "Share of oracle-transit's EE on the shared trials, % (mean ± 95 % CI over the 3 "
        "training seeds):",
        "",
        "| world | " + " | ".join("%s U = %d" % (s, u) for s in LEARNERS for u in fleets) + " |",
        "|---|" + "---|" * (len(LEARNERS) * len(fleets)),
    ]
    for w in worlds:
        cells = [
            fmt(MeanCi(100 * m.mean, 100 * m.ci95, m.n), 1) if (m := shares[w][u].get(s)) else "–"
            for s in LEARNERS
            for u in fleets
        ]
        lines.append("| %s | %s |" % (w, " | ".join(cells)))
    return "\n".join(lines)


KEY_CLAIMS = ("1", "2", "3", "4a", "4b", "7")  # the paper's conclusion about its DDQN


def answer(data_dir: str, done: Sequence[str]) -> str:
    """Per claim of the paper's conclusion about its DDQN, the worlds where it holds and where
    not, in words (from the report's verdicts)."""
    if not done:
        return "No world beyond the paper's has been run yet."
    per = {w: world_claims(os.path.join(data_dir, w)) for w in done}
    lines = []
    for n in KEY_CLAIMS:
        by: dict[str, list[str]] = {}
        text = ""
        for w in done:
            if n in per[w]:
                text = per[w][n][0]
                by.setdefault(per[w][n][1], []).append(w)
        if by:
            lines.append(
                "- Claim %s (%s): %s."
                % (n, text, "; ".join("%s in %s" % (v, ", ".join(ws)) for v, ws in by.items()))
            )
    return "\n".join(lines)


def job_hours(timing_path: str) -> tuple[float, str]:
    """A sweep job's wall hours (training and evaluation) from its timing.json, and the CPU it
    names. A job resumed after an interruption (resumed_from_episode > 0) ran its first episodes
    in an earlier, killed process whose time is lost; they count at the rate of the episodes it
    ran."""
    with open(timing_path, encoding="utf-8") as f:
        t = json.load(f)
    try:
        train = float(t["train_s"]) + int(t.get("resumed_from_episode", 0)) * float(
            t["train_s_per_episode"]
        )
        return (train + float(t["eval_s"])) / 3600, str(t.get("cpu", "?"))
    except (KeyError, TypeError, ValueError) as e:
        raise InputError("%s: no train_s, train_s_per_episode or eval_s (%s)" % (timing_path, e))


def cost(data_dir: str, done: Sequence[str]) -> str:
    """Wall hours per world: the sweep as the sum of its jobs' own times (timing.json: robust to
    the sweep being stopped and resumed), the oracle and learner runs from times.txt (a run that
    was stopped started afresh, so its line is its whole cost), and the CPU its jobs name."""
    lines = [
        "| world | sweep (h, its 24 jobs) | oracles (h) | learners on the shared trials (h) "
        "| CPU |",
        "|---|---|---|---|---|",
    ]
    for w in done:
        path = os.path.join(data_dir, w, "times.txt")
        sums = {"oracle": 0.0, "learner": 0.0}
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                for line in f:
                    parts = line.split()
                    if len(parts) != 4 or parts[2] != "wall_s":
                        raise InputError("%s: malformed line %r" % (path, line.strip()))
                    kind = parts[1].split("-")[0]
                    if kind != "sweep":  # the sweep's own line: its last start only
                        sums[kind if kind == "oracle" else "learner"] += float(parts[3]) / 3600
        cpus = set()
        sweep_h = 0.0
        for timing in glob.glob(
            os.path.join(data_dir, w, "u*", "**", "timing.json"), recursive=True
        ):
            hours, cpu = job_hours(timing)
            sweep_h += hours
            cpus.add(cpu)
        lines.append(
            "| %s | %.2f | %.2f | %.2f | %s |"
            % (w, sweep_h, sums["oracle"], sums["learner"], ", ".join(sorted(cpus)))
        )
    return "\n".join(lines)


def progress(world_dir: str) -> str:
    """What of an unfinished world's run is committed: its finished sweep jobs and oracle runs
    (experiments/worlds.sh's layout; counts of episodes.csv files)."""
    sweep = len(glob.glob(os.path.join(world_dir, "u[0-9]*", "**", "episodes.csv"), recursive=True))
    oracle = len(glob.glob(os.path.join(world_dir, "oracle", "**", "episodes.csv"), recursive=True))
    return (
        "In progress: %d sweep jobs and %d oracle-trial runs committed so far (of %d and %d: "
        "4 fleet sizes x 3 seeds x 2 learners; per fleet size the reference and the 6 "
        "policies); the tables appear when the world's sweep is complete."
        % (sweep, oracle, 4 * 3 * 2, 4 * 7)
    )


def finished(world_dir: str) -> bool:
    """A world counts once its sweep and its report are committed."""
    return all(os.path.isfile(os.path.join(world_dir, f)) for f in ("sweep.csv", "report.md"))


def sections(data_dir: str) -> dict[str, str]:
    """{section name: body}: the overview and one section per world of WORLDS (a world not yet
    run says so)."""
    done = [w for w in WORLDS if finished(os.path.join(data_dir, w))]
    parts = {
        "overview": overview(data_dir, done),
        "answer": answer(data_dir, done),
        "cost": cost(data_dir, done),
        "across": across(data_dir, done),
    }
    for w in WORLDS:
        if w in done:
            fig = "figures-worlds/%s/fig4_ee.png" % w
            parts["world-" + w] = "![Fig. 4, %s](%s)\n\n%s" % (
                w,
                fig,
                world_section(os.path.join(data_dir, w)),
            )
        elif os.path.isdir(os.path.join(data_dir, w)):
            parts["world-" + w] = progress(os.path.join(data_dir, w))
        else:
            parts["world-" + w] = "Not yet run (`experiments/worlds.sh runs/worlds %s`)." % w
    return parts


def main(*args: str) -> str:
    if args[0] == "--orbits":
        if len(args) != 2:
            raise InputError("usage: " + USAGE)
        return orbits_csv(args[1])
    if len(args) != 2:
        raise InputError("usage: " + USAGE)
    doc_path, data_dir = args
    if not os.path.isfile(doc_path):
        raise InputError("%s: no such file" % doc_path)
    if not os.path.isdir(data_dir):
        raise InputError("%s: no such folder" % data_dir)
    with open(doc_path, encoding="utf-8") as f:
        doc = f.read()
    parts = sections(data_dir)
    write_text_atomically(doc_path, splice(doc, parts))
    return "%s: %d generated sections written\n" % (doc_path, len(parts))


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, main, sys.argv[1:], 2, 2))

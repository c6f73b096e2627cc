#!/usr/bin/env python3
"""The generated sections of docs/results-marl.md, from experiments/marl.py's runs.

Usage: marl_summary.py DOC DATA_DIR [TUNING_DIR]

DATA_DIR is marl.py's output folder (or the copy of its small files): per fleet size uNN/ with
heuristics/ (every heuristic on the evaluation trials) and NAME/seedK/ (a learner's seed-k job:
a Python learner's, or a C++ learner's evaluation), all on the same evaluation trials; and
oracle/uNN/ with reference/ (both oracles and the heuristics on the shared trials) and
NAME-seedK/ (each trained policy on them). TUNING_DIR, if given, is a tuning pass's folder in
the same layout. Written into DOC between ``<!-- generated: NAME -->`` markers:

- status: per fleet size and learner, the training seeds done;
- uNN (U = 2, 6, 10, 20): per learner and heuristic, the reward it trained with, normalised EE
  (learners: mean ± 95 % CI over the training seeds' means, each over the evaluation trials;
  heuristics: CI over the trials), the paired difference to ddqn (per seed k the mean over the
  trials of strategy − ddqn's seed k, CI over the seeds; a heuristic against each ddqn seed),
  with its verdict (higher / lower / tied: the CI excludes 0 or not), the share of
  oracle-transit's EE on the shared trials (learners: per seed the mean over the trials, CI over
  the seeds; heuristics: CI over the trials), the training wall time and env steps per second
  (mean over the seeds; timing.json; † where the seeds ran on different CPUs), the CPUs the jobs
  ran on, and every Python learner of the quick budget against ddqn-improved, paired alike (does
  a library algorithm beat our learner?), and every NAME-xK against NAME and against
  ddqn-improved, both at the quick budget, paired alike (does more budget change it? does it
  reach our learner's quick budget?);
- best-two: the two library algorithms that get the 10x budget, by the rule declared before
  U = 20 ran: of marl.py's default algorithms, the two with the highest normalised EE at the
  quick budget averaged over U = 6 and 20 (per fleet size the mean over the 3 seeds' means),
  once every one of them has all its seeds at both; until then, what it waits for;
- curves: the training curves of every budget variant (NAME-xK) and its quick partner, per
  window of the quick budget's episodes (marl_curves);
- tuning: the same tables (and curves) for TUNING_DIR's fleet sizes.

A learner at a budget scale K != 1 (NAME-xK) is compared with ddqn-xK where that exists. A
fleet size or learner without data says "not yet run". Statistics from fwuav.stats (Student t);
every pairing through fwuav.report.trials.TrialTable. Exit status 2 with a one-line message
naming the path on bad input (a malformed file, trials that do not pair); DOC untouched then.
"""

from __future__ import annotations

import glob
import os
import re
import sys
from collections.abc import Sequence

from marl_curves import curves_table
from paper_doc import splice
from worlds_summary import oracle_shares, verdict

from fwuav.csvio import read_json, write_text_atomically
from fwuav.errors import InputError, summary_main
from fwuav.report.trials import TrialTable
from fwuav.stats import MeanCi, mean_ci95, sample_mean
from fwuav.strategies import BASELINE, HEURISTICS, LEARNED

PROG = "marl_summary"
USAGE = "marl_summary.py DOC DATA_DIR [TUNING_DIR]"
FLEETS = (2, 6, 10, 20)
SEEDS = 3  # training seeds per learner in the full run
CPP_LEARNERS = ("ddqn", "ddqn-improved", "ddqn-previous")
IMPROVED = "ddqn-improved"  # our learner: does a library algorithm beat it?
PYTHON_LEARNERS = ("mappo", "ippo", "qmix", "vdn", "sb3-ppo")  # marl.py's default algorithms
EXPECTED = CPP_LEARNERS + PYTHON_LEARNERS
RUN = "`.venv-marl/bin/python experiments/marl.py --out runs/marl --uavs %d`"
NOT_RUN = "not yet run"
# A budget scale K != 1 in a job's name, "-xK" (marl_plan.Plan.budget_suffix: "-x10", "-x0p5"),
# before the end of the name or a tag ("mappo-x10", "mappo-x10-lr1e3").
BUDGET_PART = re.compile(r"-x[0-9p]+(?=-|$)")


def fmt(m: MeanCi, digits: int = 3) -> str:
    """mean ± CI; one value: the value alone."""
    if m.n == 1:
        return "%.*f" % (digits, m.mean)
    return "%.*f ± %.*f" % (digits, m.mean, digits, m.ci95)


def uu(u: int) -> str:
    return "u%02d" % u


def learner_files(data_dir: str, u: int) -> dict[str, dict[int, str]]:
    """{learner: {seed index: its episodes.csv}} of uNN/NAME/seedK/ (NAME not heuristics)."""
    out: dict[str, dict[int, str]] = {}
    pattern = os.path.join(data_dir, uu(u), "*", "seed*", "episodes.csv")
    for p in sorted(glob.glob(pattern)):
        seed_dir = os.path.dirname(p)
        name = os.path.basename(os.path.dirname(seed_dir))
        m = re.fullmatch(r"seed(\d+)", os.path.basename(seed_dir))
        if m and name != "heuristics":
            out.setdefault(name, {})[int(m.group(1))] = p
    return out


def heuristics_file(data_dir: str, u: int) -> str | None:
    p = os.path.join(data_dir, uu(u), "heuristics", "episodes.csv")
    return p if os.path.isfile(p) else None


def learner_order(names: list[str]) -> list[str]:
    """The C++ learners, then the Python ones (marl.py's order), each followed by its variants
    (NAME-xK, NAME-TAG), then any other name."""
    order = EXPECTED + ("iql",)

    def key(name: str) -> tuple[int, int, str]:
        for base in sorted(order, key=len, reverse=True):  # the longest base it extends
            if name == base or name.startswith(base + "-"):
                return (order.index(base), name != base, name)
        return (len(order), 1, name)

    return sorted(names, key=key)


def reward_of(path: str) -> str:
    """The reward a job trained with: run.marl.reward (a Python learner), else the ddqn
    section's (a C++ checkpoint's configuration)."""
    cfg_path = os.path.join(os.path.dirname(path), "config.json")
    if not os.path.isfile(cfg_path):
        return "?"
    cfg = read_json(cfg_path)
    run = cfg.get("run") if isinstance(cfg, dict) else None
    marl = run.get("marl") if isinstance(run, dict) else None
    if isinstance(marl, dict) and "reward" in marl:
        return str(marl["reward"])
    ddqn = cfg.get("ddqn") if isinstance(cfg, dict) else None
    return str(ddqn.get("reward", "?")) if isinstance(ddqn, dict) else "?"


def timing_of(path: str) -> dict[str, float | str | None]:
    """(train_s, env_steps_per_s, env_share, cpu) of a job's timing.json (None where unknown;
    env_share, the fwuav env's seconds over the training's wall time, for the TorchRL jobs)."""
    t_path = os.path.join(os.path.dirname(path), "timing.json")
    if not os.path.isfile(t_path):
        return {"train_s": None, "env_steps_per_s": None, "env_share": None, "cpu": None}
    t = read_json(t_path)
    if not isinstance(t, dict):
        raise InputError("%s: expected a JSON object" % t_path)
    out: dict[str, float | str | None] = {}
    for key in ("train_s", "env_steps_per_s", "env_share"):
        v = t.get(key)
        if v is not None and not isinstance(v, (int, float)):
            raise InputError("%s: %s = %r: expected a number" % (t_path, key, v))
        out[key] = None if v is None else float(v)
    cpu = t.get("cpu")
    out["cpu"] = None if cpu is None else str(cpu)
    return out


def seed_means(table: TrialTable, path: str, name: str) -> float:
    """The mean normalised EE of strategy ``name`` in one file (a seed's job)."""
    rows = table.rows.get(path, {}).get(name, [])
    if not rows:
        raise InputError("%s: no rows of strategy '%s' (its folder's name)" % (path, name))
    return sample_mean([v["norm_ee"] for _, v in rows])


def paired_diff(a_files: dict[int, str], a: str, ref_files: dict[int, str], ref: str) -> MeanCi:
    """Per seed k, the mean over the trials of a − ref's seed k (a's file of seed k, or its only
    file: a heuristic), CI over the seeds."""
    diffs = []
    for k in sorted(ref_files):
        fa = a_files.get(k, a_files.get(-1))
        if fa is None:
            continue
        pairs = TrialTable([fa, ref_files[k]], ["norm_ee"]).pairs(a, ref, require=True)
        got = [x - y for per in pairs.values() for x, y in per.get(fa, [])]
        if not got:
            raise InputError("%s: no trial in common with %s" % (fa, ref_files[k]))
        diffs.append(sample_mean(got))
    return mean_ci95(diffs)


def diff_cell(m: MeanCi, ref: str) -> str:
    if m.n == 0:
        return "no %s yet" % ref
    vs = "" if ref == LEARNED else "vs %s: " % ref
    if m.n == 1:
        return "%s%s (1 seed)" % (vs, fmt(m))
    return "%s%s (%s)" % (vs, fmt(m), verdict(m))


def share_cell(m: MeanCi | None) -> str:
    if m is None:
        return "–"
    return fmt(MeanCi(100 * m.mean, 100 * m.ci95, m.n), 1)


def is_cpp(name: str) -> bool:
    """A C++ learner or a variant of one (ddqn-previous, ddqn-x10, ddqn-lr3e4...)."""
    return any(name == c or name.startswith(c + "-") for c in CPP_LEARNERS)


def budget_variant(name: str) -> tuple[str, float] | None:
    """A budget variant's partner at the quick budget and its scale K (NAME-xK: NAME; NAME-xK-TAG:
    NAME-TAG, the same settings; "-x0p5" is K = 0.5), None for any other name."""
    m = BUDGET_PART.search(name)
    if m is None:
        return None
    return name[: m.start()] + name[m.end() :], float(m.group(0)[2:].replace("p", "."))


def reference_for(name: str, learners: dict[str, dict[int, str]]) -> str:
    """ddqn at the same budget scale (ddqn-xK for NAME-xK...) if there is one, else ddqn."""
    m = BUDGET_PART.search(name)
    if m and LEARNED + m.group(0) in learners:
        return LEARNED + m.group(0)
    return LEARNED


def against_improved(learners: dict[str, dict[int, str]], names: Sequence[str]) -> list[str]:
    """The lines under a table that answer "does a library algorithm beat ddqn-improved?": each
    learner of the quick budget but the C++ ones against ddqn-improved, paired as Δ vs ddqn is
    (per seed k the mean difference over the trials to ddqn-improved's seed k, CI over seeds)."""
    improved = learners.get(IMPROVED)
    if not improved:
        return []
    cells = []
    for name in names:
        if is_cpp(name) or not learners.get(name) or budget_variant(name) is not None:
            continue  # (NAME-xK: another budget, at which ddqn-improved has no run)
        m = paired_diff(learners[name], name, improved, IMPROVED)
        if m.n:
            cells.append("%s %s" % (name, diff_cell(m, LEARNED)))
    if not cells:
        return []
    return ["", "Against %s (paired as Δ vs ddqn): %s." % (IMPROVED, "; ".join(cells))]


def against_quick(learners: dict[str, dict[int, str]], names: Sequence[str]) -> list[str]:
    """The lines under a table that answer "does K times the budget change it?": each learner
    NAME-xK against NAME at the quick budget (a tagged variant NAME-xK-TAG against NAME-TAG:
    the same settings at the quick budget), and each against ddqn-improved at the quick budget
    (which has no K-times run: does K times the budget reach what ddqn-improved reaches in
    one?), paired as Δ vs ddqn is (per seed k the mean difference over the trials to the
    other's seed k, CI over the seeds)."""
    to_quick: list[str] = []
    to_improved: list[str] = []
    for name in names:
        variant = budget_variant(name)
        if variant is None or not learners.get(name):  # NAME-xK[-TAG] only
            continue
        base = variant[0]
        for ref, cells in ((base, to_quick), (IMPROVED, to_improved)):
            if ref == IMPROVED and base == IMPROVED:
                continue  # (ddqn-improved-xK: its own quick budget is the line above)
            d = paired_diff(learners[name], name, learners.get(ref, {}), ref)
            if d.n:
                cells.append("%s %s" % (name, diff_cell(d, LEARNED)))
    lines = []
    if to_quick:
        lines += ["", "Against the quick budget (NAME-xK − NAME, NAME-xK-TAG − NAME-TAG; "
                  "paired as Δ vs ddqn): %s." % "; ".join(to_quick)]  # fmt: skip
    if to_improved:
        lines += ["", "Against %s at the quick budget (paired alike): %s."
                  % (IMPROVED, "; ".join(to_improved))]  # fmt: skip
    return lines


def fleet_table(data_dir: str, u: int, expected: Sequence[str] = EXPECTED) -> str:
    """The table of one fleet size (see the module docstring); the `expected` learners have a
    row even without data."""
    learners = learner_files(data_dir, u)
    h_file = heuristics_file(data_dir, u)
    files = ([h_file] if h_file else []) + [p for per in learners.values() for p in per.values()]
    if not files:
        return "U = %d: %s (%s)." % (u, NOT_RUN, RUN % u)
    table = TrialTable(files, ["norm_ee"])
    if h_file is not None:
        for name in learners:  # every learner on the heuristics' trials (raises otherwise)
            table.pairs(name, BASELINE, require=True)
    heuristics = [s for s in table.strategies() if s in HEURISTICS] if h_file else []
    shares = oracle_shares(data_dir, u)
    names = learner_order(list(set(learners) | set(expected)))
    if h_file is not None:
        cfg = read_json(os.path.join(os.path.dirname(h_file), "config.json"))
        trials = len(table.rows[h_file].get(BASELINE, []))
        seed = cfg.get("seed", "?") if isinstance(cfg, dict) else "?"
        where = "the same %d trials of seed %s" % (trials, seed)
    else:
        where = "the evaluation trials (no heuristics run yet)"
    lines = [
        "U = %d: normalised EE (min-radius = 1 on each trial) on %s; learners: mean ± 95 %% CI "
        "over the training seeds' means, heuristics: over the trials. Δ vs ddqn: paired per "
        "trial, per seed the mean difference, CI over the seeds. %% of oracle-transit: its EE "
        "on the shared trials. Training: wall minutes, env steps (trial-steps) per second and the "
        "env's share of the wall time (the fwuav env's reset and step; TorchRL jobs), means over "
        "the seeds (†: the seeds ran on different CPUs, below)." % (u, where),
        "",
        "| strategy | reward | seeds | normalised EE | Δ vs ddqn (paired) | % of oracle-transit "
        "| training (min) | env steps/s | env share |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    cpus: dict[str, list[str]] = {}  # CPU -> the jobs that trained on it ("mappo 0")
    for name in names:
        per = learners.get(name)
        if not per:
            lines.append("| %s | – | 0 | %s | – | – | – | – | – |" % (name, NOT_RUN))
            continue
        means = mean_ci95(seed_means(table, per[k], name) for k in sorted(per))
        ref = reference_for(name, learners)
        diff = "—" if name == ref else diff_cell(
            paired_diff(per, name, learners.get(ref, {}), ref), ref
        )  # fmt: skip
        rewards = "/".join(sorted({reward_of(p) for p in per.values()}))
        timings = [timing_of(per[k]) for k in sorted(per)]
        ran_on = {str(t["cpu"]) for t in timings if t["cpu"]}
        for k, t in zip(sorted(per), timings, strict=True):
            if t["cpu"]:
                cpus.setdefault(str(t["cpu"]), []).append("%s %d" % (name, k))
        mixed = " †" if len(ran_on) > 1 else ""
        train = [float(x) for t in timings if isinstance(x := t["train_s"], float)]
        rate = [float(x) for t in timings if isinstance(x := t["env_steps_per_s"], float)]
        env = [float(x) for t in timings if isinstance(x := t["env_share"], float)]
        lines.append(
            "| %s | %s | %d | %s | %s | %s | %s | %s | %s |"
            % (
                name,
                rewards,
                len(per),
                fmt(means),
                diff,
                share_cell(shares.get(name)),
                "%.1f%s" % (sample_mean(train) / 60, mixed) if train else "–",
                "%.0f%s" % (sample_mean(rate), mixed) if rate else "–",
                "%.0f %%" % (100 * sample_mean(env)) if env else "–",
            )
        )
    for h in heuristics:
        assert h_file is not None  # heuristics come from it
        vals = [v["norm_ee"] for _, v in table.rows[h_file].get(h, [])]
        ddqn = learners.get(LEARNED, {})
        diff = diff_cell(paired_diff({-1: h_file}, h, ddqn, LEARNED), LEARNED)
        lines.append(
            "| %s | – | – | %s | %s | %s | – | – | – |"
            % (h, fmt(mean_ci95(vals)), diff, share_cell(shares.get(h)))
        )
    if h_file is None:
        lines.append("| heuristics | – | – | %s | – | – | – | – | – |" % NOT_RUN)
    if shares.get("oracle") is not None:
        lines.append("| oracle | – | – | – | – | %s | – | – | – |" % share_cell(shares["oracle"]))
    lines += against_improved(learners, names)
    lines += against_quick(learners, names)
    if not os.path.isfile(os.path.join(data_dir, "oracle", uu(u), "reference", "episodes.csv")):
        lines += [
            "",
            "The shared trials' oracle run (oracle/%s/reference/): %s." % (uu(u), NOT_RUN),
        ]
    if len(cpus) == 1:
        lines += ["", "Jobs ran on: %s." % next(iter(cpus))]
    elif cpus:  # which job on which: a wall time compares only with those of its own CPU
        lines += ["", "Jobs ran on (learner and seed): %s." % "; ".join(
            "%s: %s" % (cpu, ", ".join(jobs)) for cpu, jobs in sorted(cpus.items())
        )]  # fmt: skip
    return "\n".join(lines)


def status(data_dir: str) -> str:
    """Per fleet size, each learner's training seeds done (of SEEDS)."""
    found = {u: learner_files(data_dir, u) for u in FLEETS}
    names = learner_order(list({n for per in found.values() for n in per} | set(EXPECTED)))
    lines = [
        "Training seeds done per fleet size (of %d; heuristics: their evaluation run):" % SEEDS,
        "",
        "| U | " + " | ".join(names) + " | heuristics |",
        "|---|" + "---|" * (len(names) + 1),
    ]
    for u in FLEETS:
        if not os.path.isdir(os.path.join(data_dir, uu(u))):
            lines.append("| %d | %s |" % (u, " | ".join([NOT_RUN] * (len(names) + 1))))
            continue
        cells = ["%d/%d" % (len(found[u].get(n, {})), SEEDS) for n in names]
        cells.append("done" if heuristics_file(data_dir, u) else NOT_RUN)
        lines.append("| %d | %s |" % (u, " | ".join(cells)))
    return "\n".join(lines)


def best_two(
    data_dir: str,
    fleets: Sequence[int] = (6, 20),
    candidates: Sequence[str] = PYTHON_LEARNERS,
) -> str:
    """The 10x-budget choice (see the module docstring): the candidates ranked by their mean
    normalised EE over `fleets`, or what the choice still waits for."""
    found = {u: learner_files(data_dir, u) for u in fleets}  # one glob per fleet size
    missing = []
    score: dict[str, float] = {}
    for name in candidates:
        per_fleet = []
        for u in fleets:
            per = found[u].get(name, {})
            if len(per) < SEEDS:
                missing.append("%s at U = %d (%d/%d seeds)" % (name, u, len(per), SEEDS))
                continue
            table = TrialTable(list(per.values()), ["norm_ee"])
            per_fleet.append(sample_mean([seed_means(table, per[k], name) for k in sorted(per)]))
        if len(per_fleet) == len(fleets):
            score[name] = sample_mean(per_fleet)
    where = " and ".join("U = %d" % u for u in fleets)
    if missing:
        return "The choice waits for: %s." % "; ".join(missing)
    ranked = sorted(score, key=lambda n: -score[n])
    lines = [
        "Mean normalised EE at the quick budget over %s (per fleet size the mean of the %d seeds' "
        "means), highest first:" % (where, SEEDS),
        "",
        "| algorithm | mean normalised EE |",
        "|---|---|",
    ]
    lines += ["| %s | %.3f |" % (n, score[n]) for n in ranked]
    lines += ["", "The 10x budget goes to **%s** and **%s**." % (ranked[0], ranked[1])]
    return "\n".join(lines)


def tuning(tuning_dir: str | None) -> str:
    """The tuning pass's tables, one per fleet size it has."""
    todo = "TODO: the tuning pass has not been run yet (see the commands above)."
    if tuning_dir is None or not os.path.isdir(tuning_dir):
        return todo
    fleets = sorted(
        int(m.group(1))
        for d in os.listdir(tuning_dir)
        if (m := re.fullmatch(r"u(\d+)", d)) and os.path.isdir(os.path.join(tuning_dir, d))
    )
    if not fleets:
        return todo
    parts = [fleet_table(tuning_dir, u, ()) for u in fleets]
    training = curves(tuning_dir, fleets)
    return "\n\n".join(parts + [training] if training else parts)


def curves(data_dir: str, fleets: Sequence[int]) -> str:
    """The training curves of the budget variants and their quick partners (marl_curves), ""
    without a budget variant."""
    return curves_table({u: learner_files(data_dir, u) for u in fleets}, budget_variant)


def sections(data_dir: str, tuning_dir: str | None = None) -> dict[str, str]:
    parts = {"status": status(data_dir)}
    for u in FLEETS:
        parts[uu(u)] = fleet_table(data_dir, u)
    parts["best-two"] = best_two(data_dir)
    parts["curves"] = curves(data_dir, FLEETS) or "No larger-budget run yet."
    parts["tuning"] = tuning(tuning_dir)
    return parts


def main(doc_path: str, data_dir: str, tuning_dir: str | None = None) -> str:
    if not os.path.isfile(doc_path):
        raise InputError("%s: no such file" % doc_path)
    for d in (data_dir, tuning_dir):
        if d is not None and not os.path.isdir(d):
            raise InputError("%s: no such folder" % d)
    with open(doc_path, encoding="utf-8") as f:
        doc = f.read()
    parts = sections(data_dir, tuning_dir)
    write_text_atomically(doc_path, splice(doc, parts))
    return "%s: %d generated sections written\n" % (doc_path, len(parts))


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, main, sys.argv[1:], 2, 3))

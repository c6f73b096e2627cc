#!/usr/bin/env python3
"""Markdown tables of experiments/improved_eval.sh's runs (issue 12): the improved learner and the
paper's ddqn against oracle-transit (the best static orbits found, flown from the start position),
with 95 % CIs over training seeds.

Usage: improved_summary.py OUT_DIR > OUT_DIR/summary.md   (the venv's python: it imports fwuav)

Per (learner, U, training seed): the mean over the shared evaluation trials of
EE_learner / EE_oracle-transit, paired per trial. The tables give the mean of those per-seed
values with its Student-t 95 % CI over the seeds (not over trials), every per-seed value, the
difference improved - ddqn with its Welch CI, and the training wall time per episode of the
two learners from OUT/times.txt (each (U, seed) pair trained side by side). Exit status 2 with
a one-line message naming the path on bad input; nothing is printed then.
"""

import glob
import os
import sys
from collections.abc import Callable

from fwuav.errors import InputError, summary_main
from fwuav.report.layout import Layout
from fwuav.report.trials import TrialTable
from fwuav.stats import MeanCi, mean_ci95, sample_mean, welch_diff_ci95
from fwuav.strategies import learners

PROG = "improved_summary"
USAGE = "improved_summary.py OUT_DIR > OUT_DIR/summary.md"
TARGET = 0.95  # issue 12: improved >= 95 % of oracle-transit at every U
REFERENCE = "oracle-transit"
MAIN = ("quick", "improved")  # folder names: the paper's ddqn (quick preset), improved
LABEL = {"quick": "ddqn", "improved": "ddqn-improved"}
ABLATION = (
    "minus-difference",
    "minus-repeat",
    "minus-nstep",
    "minus-polyak",
    "plus-shared",
    "plus-onehot",
)
ABLATION_TEXT = {
    "minus-difference": "- difference reward (the paper's local-change reward)",
    "minus-repeat": "- action repeat (a decision every timestep)",
    "minus-nstep": "- n-step returns (1-step targets)",
    "minus-polyak": "- Polyak averaging (hard target copies every 1000 steps)",
    "plus-shared": "+ shared parameters (one network, U gradient steps per timestep)",
    "plus-onehot": "+ one-hot action encoding",
}
EPISODES = 150  # training episodes of every job (improved_eval.sh)
COST_LIMIT = 1.25  # issue 12: training cost per episode at most 25 % above the ddqn's

Ratios = dict[str, dict[int, dict[int, float]]]  # variant -> U -> seed -> mean ratio


def learner_ratios(out: str) -> tuple[Ratios, Ratios, int]:
    """(ratio to oracle-transit, normalised EE): variant -> U -> seed -> per-trial mean, and the
    most oracle-transit trials of a fleet size. Each learner row of OUT/VARIANT/uNN/sSEED/eval/
    is paired with oracle-transit's row of the same trial in OUT/oracle/uNN/
    (``fwuav.report.trials``: the same evaluation seed and world); a learner row without one
    is bad input."""
    oracle_files = [p for _, p in Layout(os.path.join(out, "oracle")).leaves_with("episodes.csv")]
    if not oracle_files:
        raise InputError("%s: no oracle/uNN/episodes.csv (run experiments/improved_eval.sh)" % out)
    pattern = os.path.join(out, "*", "u[0-9]*", "s[0-9]*", "eval", "episodes.csv")
    evals = sorted(glob.glob(pattern))
    table = TrialTable(oracle_files + evals, ["ee_bits_per_j", "norm_ee"])
    ratios: Ratios = {}
    norm: Ratios = {}
    for s in learners(table.strategies()):
        ee = table.pairs(s, REFERENCE, "ee_bits_per_j", require=True)
        norm_ee = table.pairs(s, REFERENCE, "norm_ee", require=True)
        for u, per_file in ee.items():
            for p, pairs in per_file.items():
                parts = p.split(os.sep)
                variant, seed = parts[-5], int(parts[-3][1:])
                ratios.setdefault(variant, {}).setdefault(u, {})[seed] = sample_mean(
                    [a / b for a, b in pairs]
                )
                norm.setdefault(variant, {}).setdefault(u, {})[seed] = sample_mean(
                    [a for a, _ in norm_ee[u][p]]
                )
    reference_trials = max(len(table.rows[p].get(REFERENCE, [])) for p in oracle_files)
    return ratios, norm, reference_trials


Keyed = dict[tuple[str, int, int], float]
KeyedLine = tuple[tuple[str, int, int], float] | None  # (key, value) of a line, or None


def _keyed_lines(path: str, expected: str, parse: Callable[[list[str]], KeyedLine]) -> Keyed:
    """{key: value} of every line of PATH that parse() maps to (key, value); parse returns
    None to skip a line, raises ValueError/IndexError/ZeroDivisionError on a malformed one
    (InputError naming the line and the EXPECTED form). The last line wins; {} without PATH."""
    values: Keyed = {}
    if not os.path.isfile(path):
        return values
    with open(path) as f:
        for n, line in enumerate(f, 1):
            try:
                kv = parse(line.split())
            except (ValueError, IndexError, ZeroDivisionError):
                raise InputError("%s:%d: expected '%s'" % (path, n, expected))
            if kv is not None:
                values[kv[0]] = kv[1]
    return values


def _times_line(w: list[str]) -> KeyedLine:
    if len(w) < 4 or w[3] != "train_s":
        return None  # the oracle's lines
    return (w[0], int(w[1]), int(w[2])), float(w[4])


def _cost_line(w: list[str]) -> KeyedLine:
    if len(w) != 8 or (w[2], w[4], w[6]) != ("threads", "episodes", "train_s"):
        raise ValueError
    return (w[0], int(w[1]), int(w[3])), float(w[7]) / int(w[5])


def train_seconds(out: str) -> Keyed:
    """{(variant, U, seed): training wall seconds} from OUT/times.txt."""
    return _keyed_lines(os.path.join(out, "times.txt"), "NAME U SEED train_s X ...", _times_line)


def cost_seconds(out: str) -> Keyed:
    """{(variant, U, threads): seconds per training episode} from OUT/cost.txt
    (improved_eval.sh OUT cost)."""
    return _keyed_lines(
        os.path.join(out, "cost.txt"), "NAME U threads N episodes E train_s X", _cost_line
    )


def cost_table(cost: Keyed) -> list[str]:
    """Per (U, threads) measured in one run: both learners' seconds per episode, the ratio."""
    lines = [
        "| U | threads | ddqn s/episode | ddqn-improved s/episode | ratio | within 1.25? |",
        "|---|---|---|---|---|---|",
    ]
    for v, u, t in sorted(cost, key=lambda k: (k[2], k[1])):
        if v != "quick" or ("improved", u, t) not in cost:
            continue
        a, b = cost[(v, u, t)], cost[("improved", u, t)]
        lines.append(
            "| %d | %d | %.3f | %.3f | %.2f | %s |"
            % (u, t, a, b, b / a, "yes" if b <= COST_LIMIT * a else "no")
        )
    return lines


def pc(m: MeanCi) -> str:
    return "%.1f ± %.1f" % (100 * m.mean, 100 * m.ci95) if m.n else "n/a"


def main_table(ratios: Ratios, norm: Ratios, times: Keyed) -> list[str]:
    q, i = ratios.get("quick", {}), ratios.get("improved", {})
    fleets = sorted(set(q) | set(i))
    lines = [
        "| U | seeds | ddqn % of oracle-transit | ddqn-improved % | improved − ddqn, points "
        "(Welch CI) | ≥ 95 %? | above ddqn beyond CI? | norm. EE ddqn / improved "
        "| train s/episode ddqn / improved (ratio) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for u in fleets:
        a, b = list(q.get(u, {}).values()), list(i.get(u, {}).values())
        ma, mb = mean_ci95(a), mean_ci95(b)
        if len(a) >= 2 and len(b) >= 2:
            d = welch_diff_ci95(b, a)
            diff = "%+.1f ± %.1f" % (100 * d.diff, 100 * d.ci95)
            beyond = "yes" if d.diff - d.ci95 > 0 else "no"
        else:
            diff, beyond = "n/a", "n/a"
        meets = (
            "n/a"
            if not mb.n
            else (
                "yes"
                if mb.mean >= TARGET
                else "no (%.1f points short)" % (100 * (TARGET - mb.mean))
            )
        )
        na = mean_ci95(list(norm.get("quick", {}).get(u, {}).values()))
        nb = mean_ci95(list(norm.get("improved", {}).get(u, {}).values()))
        seeds = sorted(set(q.get(u, {})) & set(i.get(u, {})))
        timed = [s for s in seeds if ("quick", u, s) in times and ("improved", u, s) in times]
        ta = [times[("quick", u, s)] / EPISODES for s in timed]
        tb = [times[("improved", u, s)] / EPISODES for s in timed]
        cost = (
            "%.2f / %.2f (%.2f)"
            % (sample_mean(ta), sample_mean(tb), sample_mean(tb) / sample_mean(ta))
            if ta
            else "n/a"
        )
        lines.append(
            "| %d | %d / %d | %s | %s | %s | %s | %s | %.3f / %.3f | %s |"
            % (u, ma.n, mb.n, pc(ma), pc(mb), diff, meets, beyond, na.mean, nb.mean, cost)
        )
    return lines


def seed_table(ratios: Ratios) -> list[str]:
    seeds = sorted({s for v in MAIN for u in ratios.get(v, {}) for s in ratios[v][u]})
    lines = [
        "| U | learner | " + " | ".join("seed %d" % s for s in seeds) + " |",
        "|---|---|" + "---|" * len(seeds),
    ]
    for u in sorted({u for v in MAIN for u in ratios.get(v, {})}):
        for v in MAIN:
            per = ratios.get(v, {}).get(u, {})
            lines.append(
                "| %d | %s | %s |"
                % (
                    u,
                    LABEL[v],
                    " | ".join("%.1f" % (100 * per[s]) if s in per else "–" for s in seeds),
                )
            )
    return lines


def _change(vals: list[float], base: list[float]) -> str:
    """vals - base in points with its Welch 95 % CI (n/a below 2 values a side)."""
    if len(vals) < 2 or len(base) < 2:
        return "n/a"
    d = welch_diff_ci95(vals, base)
    return "%+.1f ± %.1f" % (100 * d.diff, 100 * d.ci95)


def ablation_table(ratios: Ratios, u: int) -> list[str]:
    base = list(ratios.get("improved", {}).get(u, {}).values())
    lines = [
        "| variant (from ddqn-improved) | seeds | % of oracle-transit | change, points "
        "(Welch CI) |",
        "|---|---|---|---|",
    ]
    lines.append("| ddqn-improved | %d | %s | — |" % (len(base), pc(mean_ci95(base))))
    rows = [(ABLATION_TEXT[v], list(ratios.get(v, {}).get(u, {}).values())) for v in ABLATION]
    rows.append(
        ("the paper's ddqn (all removed)", list(ratios.get("quick", {}).get(u, {}).values()))
    )
    for text, vals in rows:
        if vals:
            lines.append(
                "| %s | %d | %s | %s |"
                % (text, len(vals), pc(mean_ci95(vals)), _change(vals, base))
            )
    return lines


def sections(out: str) -> dict[str, str]:
    """The summary's tables by name (main, seeds, ablation, cost; those with data), each with
    its caption: docs/results.md §5's generated parts (experiments/quick_doc.py)."""
    if not os.path.isdir(out):
        raise InputError("%s: no such folder" % out)
    ratios, norm, trials = learner_ratios(out)
    if not any(v in ratios for v in MAIN):
        raise InputError("%s: no quick/ or improved/ evaluations" % out)
    main = [
        "Mean over training seeds of the per-seed mean over trials of EE / EE of "
        "oracle-transit (paired per trial, %d shared trials per U), ± Student-t 95 %% CI over "
        "the seeds." % trials,
        "",
    ]
    parts = {"main": "\n".join(main + main_table(ratios, norm, train_seconds(out)))}
    parts["seeds"] = "\n".join(seed_table(ratios))
    abl_u = sorted({u for v in ABLATION for u in ratios.get(v, {})})
    if abl_u:
        parts["ablation"] = "\n\n".join(
            "At U = %d:\n\n" % u + "\n".join(ablation_table(ratios, u)) for u in abl_u
        )
    cost = cost_seconds(out)
    if cost:
        parts["cost"] = "\n".join(cost_table(cost))
    return parts


HEADINGS = {
    "main": "## ddqn-improved and ddqn against oracle-transit",
    "seeds": "### Per training seed (% of oracle-transit)",
    "ablation": "### Ablations",
    "cost": "### Training cost per episode, both learners in one run (cost.txt)",
}


def summary(out: str) -> str:
    parts = sections(out)
    return "\n\n".join(HEADINGS[k] + "\n\n" + v for k, v in parts.items()) + "\n"


if __name__ == "__main__":
    sys.exit(summary_main(PROG, USAGE, summary, sys.argv[1:], 1, 1))

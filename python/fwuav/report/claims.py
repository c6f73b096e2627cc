"""The paper's claims check (model.md §8): our numbers against the paper's, one row per claim.

Each claim's threshold is a named constant below and is stated in the report's table. The
numbers come from the sweep table (means over evaluation episodes) and, for claim 7, from the
training curve of Fig. 3.

The claims about the learner (LEARNER_CLAIMS: 1, 2, 3, 4a, 4b, 7 and, beyond the paper, 8)
are the paper's about its DDQN ("ddqn", rows numbered 1 ... 8); every other learner in the
data (every strategy that is neither a heuristic nor an oracle: ddqn-improved, a Python
learner evaluated by ``fwuav.evaluate``) enters them in its own rows, numbered "1 (NAME)"
and so on, with NAME in DDQN's place. Claims 5 and 6 are about the heuristics; claim 9 about
ddqn-improved only.
"""

import numpy as np

from fwuav.report.sweep import SweepStats
from fwuav.report.training import Training
from fwuav.strategies import (
    ENERGY_SAVING,
    HOVER,
    IMPROVED,
    LEARNED,
    ORACLE,
    ORACLE_TRANSIT,
    ORACLES,
    is_learner,
    learners,
)

# Thresholds (the paper's wording in the comment).
TH_GAIN = (60.0, 80.0)  # (2) max EE gain over min-radius, % ("up to ~+70 %")
TH_DROP = 20.0  # (3) gain drop smallest -> largest U, points ("~10")
TH_ENERGY = (-50.0, -30.0)  # (4a) mean ddqn norm_energy - 1, % ("~-40 %")
TH_THR = -5.0  # (4b) mean ddqn norm_throughput - 1 >= this, % ("a couple")
TH_HOVER = 0.5  # (5) hover EE < this x the weakest fixed-wing EE at every U
TH_OVERTAKE = 150  # (7) overtaking episode <= this ("~100 episodes")
TH_IMPROVED = 0.95  # (9, beyond the paper) ddqn-improved / oracle-transit >= this

# (number, claim, our number, threshold, holds: yes / no / exceeds / partly / n/a)
ClaimRow = tuple[int | str, str, str, str, str]

# The claims each learner enters (8 only with oracle data in the folder).
LEARNER_CLAIMS = ("1", "2", "3", "4a", "4b", "7", "8")


def label(learner: str) -> str:
    """The learner as the claims name it: "DDQN" for the paper's, else its strategy name."""
    return "DDQN" if learner == LEARNED else learner


def number(num: int | str, learner: str) -> int | str:
    """A claim's number in the table: the paper's for ddqn, "NUM (NAME)" for another learner."""
    return num if learner == LEARNED else "%s (%s)" % (num, learner)


def pct(x: float | None, signed: bool = True) -> str:
    """A percentage with one decimal (signed by default), or n/a."""
    if x is None or not np.isfinite(x):
        return "n/a"
    return ("%+.1f %%" if signed else "%.1f %%") % x


def f3(x: float | None) -> str:
    """Three decimals, or n/a."""
    return "n/a" if x is None or not np.isfinite(x) else "%.3f" % x


def _has_learner(stats: SweepStats, learner: str = LEARNED) -> bool:
    return bool(stats.has(learner) and stats.fleets())


def _gains(stats: SweepStats, learner: str = LEARNED) -> list[tuple[float, int]]:
    """[(100 (learner's normalised EE - 1), U)] for the fleets with a mean of it."""
    if not _has_learner(stats, learner):
        return []
    return [
        (100.0 * (stats.mean(u, learner) - 1.0), u)
        for u in stats.fleets()
        if np.isfinite(stats.mean(u, learner))
    ]


def claim_best_everywhere(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(1) DDQN has the best normalised EE at every U (the oracles excluded)."""
    who = label(learner)
    n1 = number(1, learner)
    c = "%s has the best normalised EE of all strategies at every U" % who
    th = "%s mean > every other strategy's mean (oracles and other learners excluded)" % who
    fleets = stats.fleets()
    # The paper's claim is about the heuristics: other learners are not compared here.
    others = [s for s in stats.strategies() if not is_learner(s) and s not in ORACLES]
    if not (_has_learner(stats, learner) and others):
        return (n1, c, "n/a (no sweep data with %s)" % learner, th, "n/a")
    bad, weak = [], []
    for u in fleets:
        d = stats.get(u, learner, "norm_ee")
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
    num = "best at %d of %d U" % (len(fleets) - len(bad), len(fleets))
    if bad:
        num += "; not at " + ", ".join(bad)
    if weak:
        num += "; CIs overlap the runner-up at U = " + ", ".join(map(str, weak))
    return (n1, c, num, th, "yes" if not bad else "no")


def claim_max_gain(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(2) The EE gain over min-radius reaches ~+70 %."""
    c = "%s EE gain over min-radius up to ~+70 %%" % label(learner)
    th = "max gain within %g..%g %% (above: exceeds)" % TH_GAIN
    gains = _gains(stats, learner)
    if not gains:
        return (number(2, learner), c, "n/a", th, "n/a")
    g, gu = max(gains)
    holds = "yes" if TH_GAIN[0] <= g <= TH_GAIN[1] else ("exceeds" if g > TH_GAIN[1] else "no")
    return (number(2, learner), c, "max %s at U = %d" % (pct(g), gu), th, holds)


def claim_gain_drop(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(3) The gain falls by ~10 points from the smallest to the largest fleet."""
    n3 = number(3, learner)
    c = "the gain falls by only ~10 points from the smallest to the largest fleet"
    th = "drop <= %g points" % TH_DROP
    gmap = {u: g for g, u in _gains(stats, learner)}
    if len(gmap) < 2:
        return (n3, c, "n/a (needs %s at >= 2 fleet sizes)" % learner, th, "n/a")
    u0, u1 = min(gmap), max(gmap)
    drop = gmap[u0] - gmap[u1]
    num = "%s at U = %d -> %s at U = %d: drop %.1f points" % (
        pct(gmap[u0]),
        u0,
        pct(gmap[u1]),
        u1,
        drop,
    )
    return (n3, c, num, th, "yes" if drop <= TH_DROP else "no")


def _changes(stats: SweepStats, metric: str, learner: str = LEARNED) -> list[tuple[int, float]]:
    """[(U, 100 (learner's mean of metric - 1))] where finite."""
    if not _has_learner(stats, learner):
        return []
    out = [(u, 100.0 * (stats.mean(u, learner, metric) - 1.0)) for u in stats.fleets()]
    return [ue for ue in out if np.isfinite(ue[1])]


def claim_energy(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(4a) DDQN uses ~40 % less energy than min-radius."""
    n4 = number("4a", learner)
    c = "%s energy ~-40 %% vs min-radius" % label(learner)
    th = "mean over U within %g..%g %%" % TH_ENERGY
    en = _changes(stats, "norm_energy", learner)
    if not en:
        return (n4, c, "n/a", th, "n/a")
    m = float(np.mean([e for _, e in en]))
    num = "mean norm energy - 1 = %s (per U: %s)" % (
        pct(m),
        ", ".join("%d: %+.1f" % ue for ue in en),
    )
    return (n4, c, num, th, "yes" if TH_ENERGY[0] <= m <= TH_ENERGY[1] else "no")


def claim_throughput(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(4b) ... with a throughput only a couple of percent lower."""
    n4 = number("4b", learner)
    c = "... with throughput only a couple of percent lower"
    th = "mean over U >= %g %%" % TH_THR
    tp = _changes(stats, "norm_throughput", learner)
    if not tp:
        return (n4, c, "n/a", th, "n/a")
    m = float(np.mean([e for _, e in tp]))
    num = "mean norm throughput - 1 = %s (per U: %s)" % (
        pct(m),
        ", ".join("%d: %+.1f" % ue for ue in tp),
    )
    return (n4, c, num, th, "yes" if m >= TH_THR else "no")


def claim_hover_far_below(stats: SweepStats) -> ClaimRow:
    """(5) The hovering quadcopter has far lower EE than every fixed-wing strategy."""
    c = "the hovering quadcopter has far lower EE than every fixed-wing strategy at every U"
    th = "hover EE < %g x the weakest fixed-wing EE at every U" % TH_HOVER
    fixed = [s for s in stats.strategies() if s != HOVER and s not in ORACLES]
    if not (stats.has(HOVER) and fixed):
        return (5, c, "n/a (no hover data)", th, "n/a")
    ratios, hov, bad = [], [], []
    for u in stats.fleets():
        h = stats.mean(u, HOVER)
        fw = [stats.mean(u, s) for s in fixed if np.isfinite(stats.mean(u, s))]
        if not np.isfinite(h) or not fw:
            continue
        r = h / min(fw)
        ratios.append(r)
        hov.append(h)
        if not r < TH_HOVER:
            bad.append(u)
    if not ratios:
        return (5, c, "n/a", th, "n/a")
    num = "hover EE %s..%s; at most %.2f x the weakest fixed-wing" % (
        f3(min(hov)),
        f3(max(hov)),
        max(ratios),
    )
    if bad:
        num += "; not far lower at U = " + ", ".join(map(str, bad))
    return (5, c, num, th, "yes" if not bad else "no")


def claim_energy_saving_small_fleets(stats: SweepStats) -> ClaimRow:
    """(6) The energy-saving orbit is good only for small fleets."""
    c = "the energy-saving orbit is good only for small fleets"
    th = "beats min-radius (EE > 1) at the smallest U but not at the largest"
    fleets = stats.fleets()
    if not (stats.has(ENERGY_SAVING) and len(fleets) >= 2):
        return (6, c, "n/a (needs energy-saving at >= 2 fleet sizes)", th, "n/a")
    es = {
        u: stats.mean(u, ENERGY_SAVING) for u in fleets if np.isfinite(stats.mean(u, ENERGY_SAVING))
    }
    if len(es) < 2:
        return (6, c, "n/a", th, "n/a")
    u0, u1 = min(es), max(es)
    b0, b1 = es[u0] > 1.0, es[u1] > 1.0
    num = "EE %s at U = %d, %s at U = %d; beats min-radius at U = %d: %s, at U = %d: %s" % (
        f3(es[u0]),
        u0,
        f3(es[u1]),
        u1,
        u0,
        "yes" if b0 else "no",
        u1,
        "yes" if b1 else "no",
    )
    holds = "yes" if b0 and not b1 else ("partly" if es[u0] > es[u1] and b0 else "no")
    return (6, c, num, th, holds)


def claim_overtaking(tr: Training | None, learner: str = LEARNED) -> ClaimRow:
    """(7) DDQN overtakes all heuristics after ~100 training episodes."""
    n7 = number(7, learner)
    c = "%s overtakes all heuristics after ~100 training episodes" % label(learner)
    th = "overtaking episode <= %d" % TH_OVERTAKE
    if tr is None or learner not in tr.series or not tr.heuristics():
        return (n7, c, "n/a (no training.csv with %s)" % learner, th, "n/a")
    ov = tr.overtake_episode(learner)
    uu = "U = %d" % tr.uavs if tr.uavs is not None else "U = ?"
    if tr.seeds > 1:
        uu += ", mean of %d seeds" % tr.seeds
    if ov is None:
        num = "never stays ahead (%s, %d episodes, rolling window %d)" % (
            uu,
            len(tr.episodes),
            tr.window,
        )
        return (n7, c, num, th, "no")
    num = "ahead of all heuristics from episode %d of %d (%s, rolling window %d)" % (
        ov,
        len(tr.episodes),
        uu,
        tr.window,
    )
    return (n7, c, num, th, "yes" if ov <= TH_OVERTAKE else "no")


def _share_of(
    stats: SweepStats, reference: str, learner: str = LEARNED
) -> tuple[list[str], str, dict[int, float]]:
    """The per-U parts, the method and {U: mean} of `learner`'s share of `reference`'s EE."""
    parts, means = [], {}
    ratio = stats.oracle_ratio.get(reference, {}).get(learner, {})
    if ratio:
        for u in sorted(ratio):
            m, ci, n = ratio[u]
            parts.append("U = %d: %.1f %% ± %.1f" % (u, 100.0 * m, 100.0 * ci))
            means[u] = m
        n = sum(v[2] for v in ratio.values())
        how = "mean over trials of EE_%s / EE_%s on the %d trials with an %s run, ± 95 %% CI" % (
            learner,
            reference,
            n,
            reference,
        )
    else:
        for u in stats.fleets():
            o, d = stats.mean(u, reference), stats.mean(u, learner)
            if np.isfinite(o) and np.isfinite(d) and o > 0:
                parts.append("U = %d: %.1f %%" % (u, 100.0 * d / o))
                means[u] = d / o
        how = "ratio of the sweep's mean normalised EEs"
    return parts, how, means


def claim_oracle_share(stats: SweepStats, learner: str = LEARNED) -> ClaimRow | None:
    """(8, beyond the paper) DDQN's share of the oracles' EE; None without oracle data.

    The headline is the reachable reference, oracle-transit (the oracle's orbits flown from
    r_min), when the data has it; the oracle's (its orbits from t = 1) follows. Per trial
    EE_ddqn / EE_reference on the trials that have both, where the episodes.csv files are at
    hand; else the ratio of the sweep's means (whose ddqn mean also covers trials without an
    oracle run)."""
    present = [r for r in ORACLES if stats.has(r)]
    if not (present and _has_learner(stats, learner)):
        return None
    texts, hows = [], []
    for reference in present:
        parts, how, _ = _share_of(stats, reference, learner)
        vs = "vs %s: " % reference if len(present) > 1 else ""
        texts.append(vs + ("; ".join(parts) if parts else "n/a"))
        hows.append(how)
    claim = (
        "%s reaches X %% of the reachable oracle's EE (oracle-transit; beyond the paper)"
        if present[0] != ORACLE
        else "%s reaches X %% of the oracle's EE (beyond the paper)"
    ) % label(learner)
    return (number(8, learner), claim, " — ".join(texts), "; ".join(dict.fromkeys(hows)), "n/a")


def claim_improved_share(stats: SweepStats) -> ClaimRow | None:
    """(9, beyond the paper) the improved learner (configs/improved.toml) within
    TH_IMPROVED of oracle-transit at every U; None without both in the data.

    The per-trial mean of one sweep (one training seed, unless the sweep has several): the
    criterion over training seeds, with a CI over seeds, is in docs/results.md."""
    if not (stats.has(IMPROVED) and stats.has(ORACLE_TRANSIT)):
        return None
    parts, how, means = _share_of(stats, ORACLE_TRANSIT, IMPROVED)
    c = (
        "%s reaches >= %.0f %% of the reachable oracle's EE (oracle-transit) at every U "
        "(beyond the paper)" % (IMPROVED, 100.0 * TH_IMPROVED)
    )
    if not means:
        return (9, c, "n/a", how, "n/a")
    low = [str(u) for u, m in sorted(means.items()) if m < TH_IMPROVED]
    ours = "; ".join(parts) + ("; below at U = %s" % ", ".join(low) if low else "")
    return (
        9,
        c,
        ours,
        how + "; the mean >= %.0f %% at every U" % (100.0 * TH_IMPROVED),
        "no" if low else "yes",
    )


def all_learners(stats: SweepStats, tr: Training | None) -> list[str]:
    """The learners with sweep data or a training curve, the paper's ddqn first."""
    return learners(stats.learners() + (tr.learners() if tr is not None else []))


def learner_claims(stats: SweepStats, tr: Training | None, learner: str) -> list[ClaimRow]:
    """The rows of the learner claims (LEARNER_CLAIMS) for `learner` (8 only with oracle
    data)."""
    rows = [
        claim_best_everywhere(stats, learner),
        claim_max_gain(stats, learner),
        claim_gain_drop(stats, learner),
        claim_energy(stats, learner),
        claim_throughput(stats, learner),
        claim_overtaking(tr, learner),
    ]
    share = claim_oracle_share(stats, learner)
    return rows + ([share] if share is not None else [])


def claims_entered(stats: SweepStats, tr: Training | None) -> list[tuple[str, list[str]]]:
    """[(learner, the claim numbers it enters)] for every learner in the data, ddqn first:
    the learner claims (8 with oracle data), and 9 for ddqn-improved with oracle-transit."""
    out = []
    for s in all_learners(stats, tr):
        nums = [n for n in LEARNER_CLAIMS if n != "8" or any(stats.has(r) for r in ORACLES)]
        if s == IMPROVED and stats.has(ORACLE_TRANSIT):
            nums.append("9")
        out.append((s, nums))
    return out


def claims(stats: SweepStats, tr: Training | None) -> list[ClaimRow]:
    """One ClaimRow per claim of model.md §8 (about the paper's ddqn), then those beyond the paper
    that the data supports (8: ddqn against the oracles; 9: ddqn-improved against
    oracle-transit), then the learner claims of every other learner in the data, in its own
    rows ("1 (NAME)", ...)."""
    rows = [
        claim_best_everywhere(stats),
        claim_max_gain(stats),
        claim_gain_drop(stats),
        claim_energy(stats),
        claim_throughput(stats),
        claim_hover_far_below(stats),
        claim_energy_saving_small_fleets(stats),
        claim_overtaking(tr),
    ]
    beyond = [claim_oracle_share(stats), claim_improved_share(stats)]
    rows += [r for r in beyond if r is not None]
    for learner in all_learners(stats, tr):
        if learner != LEARNED:
            rows += learner_claims(stats, tr, learner)
    return rows

"""The paper's claims check (model.md §8): our numbers against the paper's, one row per claim.

Each claim's threshold is a named constant below and is stated in the report's table. The
statistical rules (paired per trial, 95 % CIs, Holm over the fleet sizes of a claim, over
training seeds when several, "tied") are those of ``fwuav.report.verdicts``. Claims 1, 5, 6 and
9 pair strategies per trial (the episodes.csv files: ``SweepStats.trials``), claim 3 compares
the learner's trials at two fleet sizes (Welch); claims 2, 4a and 4b read the sweep table's
means; claim 7 the training curve of Fig. 3.

The claims about the learner (LEARNER_CLAIMS: 1, 2, 3, 4a, 4b, 7 and, beyond the paper, 8)
are the paper's about its DDQN ("ddqn", rows numbered 1 ... 8); every other learner in the
data (every strategy that is neither a heuristic nor an oracle: ddqn-improved, a Python
learner evaluated by ``fwuav.evaluate``) enters them in its own rows, numbered "1 (NAME)"
and so on, with NAME in DDQN's place. Claims 5 and 6 are about the heuristics; claim 9 about
ddqn-improved only.
"""

import math
from collections.abc import Mapping, Sequence

import numpy as np

from fwuav.report.sweep import SweepStats
from fwuav.report.training import Training
from fwuav.report.verdicts import (
    ONE_POLICY,
    OVER_SEEDS,
    Compared,
    Graded,
    basis,
    combine,
    compare,
    grade_per_u,
    welch_between,
)
from fwuav.strategies import (
    BASELINE,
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
# (3) The gain's drop from the smallest to the largest fleet, in points: the paper's "~10",
# with a tolerance of 5 points: the paper's gains are read off its Fig. 4 curve, each to
# about +-2.5 points, so their difference to about +-5.
TH_DROP_PAPER = 10.0
TH_DROP_TOL = 5.0
TH_ENERGY = (-50.0, -30.0)  # (4a) mean ddqn norm_energy - 1, % ("~-40 %")
TH_THR = -5.0  # (4b) mean ddqn norm_throughput - 1 >= this, % ("a couple")
TH_HOVER = 0.5  # (5) hover EE < this x the weakest fixed-wing EE at every U
TH_OVERTAKE = 150  # (7) overtaking episode <= this ("~100 episodes")
TH_IMPROVED = 0.95  # (9, beyond the paper) ddqn-improved / oracle-transit >= this

# (number, claim, our number, threshold, holds: yes / no / tied / exceeds / partly / n/a)
ClaimRow = tuple[int | str, str, str, str, str]

# The claims each learner enters (8 only with oracle data in the folder).
LEARNER_CLAIMS = ("1", "2", "3", "4a", "4b", "7", "8")

NEEDS_TRIALS = "n/a (needs the episodes.csv files)"
TRANSIT_TEXT = "oracle-transit (the best static orbits found, flown from the start position)"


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


def pm(mean: float, ci: float) -> str:
    """A signed difference ± its 95 % CI half-width, three decimals."""
    return "%+.3f ± %.3f" % (mean, ci)


def fleets_text(us: Sequence[int]) -> str:
    return ", ".join(map(str, us))


def _per_u_tail(graded: Mapping[int, Graded], compared: Mapping[int, Compared]) -> str:
    """The common end of a claim graded per U: the tied and no fleet sizes, the ranking flips
    (over seeds) and what the tests are over, e.g. "; tied at U = 12 (one trained policy; CI
    over trials)"."""
    out = ""
    for v in ("tied", "no"):
        us = [u for u, g in graded.items() if g.verdict == v]
        if us:
            out += "; %s at U = %s" % (v, fleets_text(us))
    seeded = [u for u in graded if compared[u].over == OVER_SEEDS]
    if seeded:
        flips = [u for u in seeded if compared[u].flip]
        out += (
            "; ranking flips for some seed at U = %s" % fleets_text(flips)
            if flips
            else "; no ranking flip for any seed"
        )
    return out + " (%s)" % basis([compared[u] for u in graded])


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


def _t_key(c: Compared) -> float:
    """The rank of a rival in claim 1: the paired t statistic (nan: least clearly ahead)."""
    t = c.test.t
    return -math.inf if math.isnan(t) else t


def claim_best_everywhere(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(1) DDQN has the best normalised EE at every U (the oracles excluded): per U, paired per
    trial with every heuristic; the rival is the one with the smallest t statistic (the one
    the learner is least clearly ahead of); Holm over U; yes at every U: yes."""
    who = label(learner)
    n1 = number(1, learner)
    c = "%s has the best normalised EE of all strategies at every U" % who
    th = (
        "per U, paired per trial: %s − the heuristic it is least clearly ahead of (smallest t; "
        "oracles and other learners excluded) > 0, Holm over U; yes at every U: yes, at some: "
        "partly" % who
    )
    # The paper's claim is about the heuristics: other learners are not compared here.
    others = [s for s in stats.strategies() if not is_learner(s) and s not in ORACLES]
    if not (_has_learner(stats, learner) and others):
        return (n1, c, "n/a (no sweep data with %s)" % learner, th, "n/a")
    if stats.trials is None:
        return (n1, c, NEEDS_TRIALS, th, "n/a")
    per_rival = {h: compare(stats.trials, learner, h) for h in others}
    rival: dict[int, tuple[str, Compared]] = {}
    for u in sorted({u for r in per_rival.values() for u in r}):
        cands = [(h, r[u]) for h, r in per_rival.items() if u in r]
        rival[u] = min(cands, key=lambda hc: _t_key(hc[1]))
    if not rival:
        return (n1, c, "n/a (no trial of %s paired with a heuristic)" % learner, th, "n/a")
    graded = grade_per_u({u: cmp.test for u, (_, cmp) in rival.items()})
    num = "; ".join(
        "U = %d: vs %s %s %s" % (u, rival[u][0], pm(g.test.mean, g.test.ci95), g.verdict)
        for u, g in graded.items()
    )
    num += _per_u_tail(graded, {u: cmp for u, (_, cmp) in rival.items()})
    return (n1, c, num, th, combine({u: g.verdict for u, g in graded.items()}))


def claim_max_gain(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(2) The EE gain over min-radius reaches ~+70 % (on the mean; its CI is shown)."""
    c = "%s EE gain over min-radius up to ~+70 %%" % label(learner)
    th = "max gain (mean) within %g..%g %% (above: exceeds)" % TH_GAIN
    gains = _gains(stats, learner)
    if not gains:
        return (number(2, learner), c, "n/a", th, "n/a")
    g, gu = max(gains)
    ci = 100.0 * stats.get(gu, learner, "norm_ee")[1]
    holds = "yes" if TH_GAIN[0] <= g <= TH_GAIN[1] else ("exceeds" if g > TH_GAIN[1] else "no")
    num = "max %s%s at U = %d" % (pct(g), " ± %.1f" % ci if np.isfinite(ci) else "", gu)
    return (number(2, learner), c, num, th, holds)


def _over_text(over: str) -> str:
    return {
        OVER_SEEDS: "over per-seed means",
        ONE_POLICY: "one trained policy; CI over trials",
    }.get(over, "over trials")


def claim_gain_drop(stats: SweepStats, learner: str = LEARNED) -> ClaimRow:
    """(3) The gain falls by ~10 points from the smallest to the largest fleet: the drop's
    Welch 95 % CI (different trials: not paired) against the paper's 10 ± 5 points."""
    n3 = number(3, learner)
    c = "the gain falls by only ~10 points from the smallest to the largest fleet"
    lo_th, hi_th = TH_DROP_PAPER - TH_DROP_TOL, TH_DROP_PAPER + TH_DROP_TOL
    th = (
        "the paper's ≈ %g ± %g points (its gains read off Fig. 4, each to about ± 2.5): yes if "
        "the drop's 95 %% CI overlaps [%g, %g]; no if above (falls by more); exceeds if below "
        "(falls by less)" % (TH_DROP_PAPER, TH_DROP_TOL, lo_th, hi_th)
    )
    gmap = {u: g for g, u in _gains(stats, learner)}
    if len(gmap) < 2:
        return (n3, c, "n/a (needs %s at >= 2 fleet sizes)" % learner, th, "n/a")
    u0, u1 = min(gmap), max(gmap)
    text = "%s at U = %d -> %s at U = %d" % (pct(gmap[u0]), u0, pct(gmap[u1]), u1)
    w = None if stats.trials is None else welch_between(stats.trials, learner, u0, u1, scale=100.0)
    if w is None:
        num = text + ": drop %.1f points (no CI: needs the episodes.csv files)" % (
            gmap[u0] - gmap[u1]
        )
        return (n3, c, num, th, "n/a")
    (d, h, _), over = w
    lo, hi = d - h, d + h
    holds = "no" if lo > hi_th else ("exceeds" if hi < lo_th else "yes")
    num = text + ": drop %.1f ± %.1f points (Welch 95 %% CI %.1f..%.1f, %s)" % (
        d,
        h,
        lo,
        hi,
        _over_text(over),
    )
    return (n3, c, num, th, holds)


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
    """(5) The hovering quadcopter has far lower EE than every fixed-wing strategy: per U,
    paired per trial (pooled), hover − TH_HOVER × the weakest fixed-wing strategy by mean
    (oracles excluded) < 0; Holm over U; yes at every U: yes."""
    c = "the hovering quadcopter has far lower EE than every fixed-wing strategy at every U"
    th = (
        "per U, paired per trial: hover − %g × the weakest fixed-wing strategy (by mean; "
        "oracles excluded) < 0, Holm over U; yes at every U: yes, at some: partly" % TH_HOVER
    )
    fixed = [s for s in stats.strategies() if s != HOVER and s not in ORACLES]
    if not (stats.has(HOVER) and fixed):
        return (5, c, "n/a (no hover data)", th, "n/a")
    ratios, hov, weakest = [], [], {}
    for u in stats.fleets():
        h = stats.mean(u, HOVER)
        fw = [(stats.mean(u, s), s) for s in fixed if np.isfinite(stats.mean(u, s))]
        if not np.isfinite(h) or not fw:
            continue
        w, ws = min(fw)
        ratios.append(h / w)
        hov.append(h)
        weakest[u] = ws
    if not ratios:
        return (5, c, "n/a", th, "n/a")
    num = "hover EE %s..%s; at most %.2f x the weakest fixed-wing" % (
        f3(min(hov)),
        f3(max(hov)),
        max(ratios),
    )
    if stats.trials is None:
        return (5, c, num + "; " + NEEDS_TRIALS, th, "n/a")
    table = stats.trials
    by_rival = {
        ws: compare(table, HOVER, ws, diff=lambda x, y: x - TH_HOVER * y)
        for ws in set(weakest.values())
    }
    compared = {u: by_rival[ws][u] for u, ws in weakest.items() if u in by_rival[ws]}
    if not compared:
        return (
            5,
            c,
            num + "; n/a (no trial of hover paired with a fixed-wing strategy)",
            th,
            "n/a",
        )
    graded = grade_per_u({u: x.test for u, x in compared.items()}, direction=-1)
    uc = max(graded, key=lambda u: graded[u].test.mean)  # the closest to the threshold
    yes = sum(g.verdict == "yes" for g in graded.values())
    num += "; hover − %g × weakest closest to 0 at U = %d (vs %s): %s; yes at %d of %d U" % (
        TH_HOVER,
        uc,
        weakest[uc],
        pm(graded[uc].test.mean, graded[uc].test.ci95),
        yes,
        len(graded),
    )
    num += _per_u_tail(graded, compared)
    return (5, c, num, th, combine({u: g.verdict for u, g in graded.items()}))


def claim_energy_saving_small_fleets(stats: SweepStats) -> ClaimRow:
    """(6) The energy-saving orbit is good only for small fleets: good at a U if its paired
    difference to min-radius has a 95 % CI above 0; yes if good at the smallest U, not at the
    largest, and its EE falls between them beyond the (Welch) CI of the decrease; partly if
    it falls so but is still good at the largest U. Each test at 95 % (all must pass)."""
    c = "the energy-saving orbit is good only for small fleets"
    th = (
        "good at U = its paired EE − min-radius's 95 % CI > 0; yes if good at the smallest U, "
        "not at the largest, and its EE falls between them beyond the decrease's (Welch) CI; "
        "partly if it falls so but is still good at the largest U; else no"
    )
    fleets = stats.fleets()
    if not (stats.has(ENERGY_SAVING) and len(fleets) >= 2):
        return (6, c, "n/a (needs energy-saving at >= 2 fleet sizes)", th, "n/a")
    es = {
        u: stats.mean(u, ENERGY_SAVING) for u in fleets if np.isfinite(stats.mean(u, ENERGY_SAVING))
    }
    if len(es) < 2:
        return (6, c, "n/a", th, "n/a")
    u0, u1 = min(es), max(es)
    if stats.trials is None:
        num = "EE %s at U = %d, %s at U = %d; %s" % (f3(es[u0]), u0, f3(es[u1]), u1, NEEDS_TRIALS)
        return (6, c, num, th, "n/a")
    vs = compare(stats.trials, ENERGY_SAVING, BASELINE)
    w = welch_between(stats.trials, ENERGY_SAVING, u0, u1)
    if u0 not in vs or u1 not in vs or w is None:
        return (
            6,
            c,
            "n/a (needs energy-saving and min-radius trials at U = %d, %d)" % (u0, u1),
            th,
            "n/a",
        )
    t0, t1 = vs[u0].test, vs[u1].test
    good0 = t0.n >= 2 and t0.mean - t0.ci95 > 0
    good1 = t1.n >= 2 and t1.mean - t1.ci95 > 0
    dec = w[0]
    falls = dec.diff - dec.ci95 > 0
    num = (
        "EE − min-radius (paired): U = %d: %s (%s), U = %d: %s (%s); EE %s at U = %d -> %s at "
        "U = %d: decrease %s (Welch; %s)"
        % (
            u0,
            pm(t0.mean, t0.ci95),
            "good" if good0 else "not good",
            u1,
            pm(t1.mean, t1.ci95),
            "good" if good1 else "not good",
            f3(es[u0]),
            u0,
            f3(es[u1]),
            u1,
            pm(dec.diff, dec.ci95),
            "beyond its CI" if falls else "within its CI",
        )
    )
    holds = "yes" if good0 and not good1 and falls else ("partly" if good0 and falls else "no")
    return (6, c, num, th, holds)


def claim_overtaking(tr: Training | None, learner: str = LEARNED) -> ClaimRow:
    """(7) DDQN overtakes all heuristics after ~100 training episodes: the episode from which
    its rolling mean stays above every heuristic's (``Training.overtaking``), with the first
    crossing, the margin there and the share of episodes ahead after the first crossing."""
    n7 = number(7, learner)
    c = "%s overtakes all heuristics after ~100 training episodes" % label(learner)
    th = "overtaking episode <= %d" % TH_OVERTAKE
    ov = None if tr is None else tr.overtaking(learner)
    if tr is None or ov is None:
        return (n7, c, "n/a (no training.csv with %s)" % learner, th, "n/a")
    uu = "U = %d" % tr.uavs if tr.uavs is not None else "U = ?"
    if tr.seeds > 1:
        uu += ", mean of %d seeds" % tr.seeds
    where = "%s, %d episodes, rolling window %d episodes" % (uu, len(tr.episodes), tr.window)
    first = (
        "never ahead"
        if ov.first_ahead is None
        else "first ahead at episode %d; ahead in %.0f %% of the episodes from then on"
        % (ov.first_ahead, 100.0 * (ov.share_ahead or 0.0))
    )
    if ov.stays_ahead is None:
        return (n7, c, "never stays ahead (%s); %s" % (where, first), th, "no")
    num = "ahead of all heuristics from episode %d of %d (%s, rolling window %d episodes), by " % (
        ov.stays_ahead,
        len(tr.episodes),
        uu,
        tr.window,
    )
    num += "%+.4f there (rolling means, learner − best heuristic); %s" % (
        ov.margin if ov.margin is not None else math.nan,
        first,
    )
    return (n7, c, num, th, "yes" if ov.stays_ahead <= TH_OVERTAKE else "no")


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

    The headline is oracle-transit (the best static orbits found, flown from the start
    position), when the data has it; the oracle's (those orbits from t = 1) follows. Per trial
    EE_ddqn / EE_reference on the trials that have both, where the episodes.csv files are at
    hand; else the ratio of the sweep's means (whose ddqn mean also covers trials without an
    oracle run). Reported, not graded."""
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
        "%s reaches X %% of the EE of " + TRANSIT_TEXT + " (beyond the paper)"
        if present[0] != ORACLE
        else "%s reaches X %% of the oracle's EE (beyond the paper)"
    ) % label(learner)
    return (number(8, learner), claim, " — ".join(texts), "; ".join(dict.fromkeys(hows)), "n/a")


def claim_improved_share(stats: SweepStats) -> ClaimRow | None:
    """(9, beyond the paper) the improved learner (configs/improved.toml) within
    TH_IMPROVED of oracle-transit at every U; None without both in the data.

    Per U, the paired per-trial ratio EE_improved / EE_oracle-transit (bits/J) minus
    TH_IMPROVED, over training seeds when the data has several (``verdicts.compare``); yes at
    a U if significantly > 0, Holm over U, combined over U."""
    if not (stats.has(IMPROVED) and stats.has(ORACLE_TRANSIT)):
        return None
    c = "%s reaches >= %.0f %% of the EE of %s at every U (beyond the paper)" % (
        IMPROVED,
        100.0 * TH_IMPROVED,
        TRANSIT_TEXT,
    )
    th = (
        "per U, paired per trial: EE_%s / EE_%s − %.2f > 0 (EE in bits/J; over seeds when "
        "several), Holm over U; yes at every U: yes, at some: partly"
        % (IMPROVED, ORACLE_TRANSIT, TH_IMPROVED)
    )
    if stats.trials is None:
        parts, _, _ = _share_of(stats, ORACLE_TRANSIT, IMPROVED)
        ours = "; ".join(parts) + " (ratio of the sweep's means); " if parts else ""
        return (9, c, ours + NEEDS_TRIALS, th, "n/a")
    compared = compare(
        stats.trials,
        IMPROVED,
        ORACLE_TRANSIT,
        "ee_bits_per_j",
        diff=lambda x, y: x / y - TH_IMPROVED if y > 0 else math.nan,
    )
    if not compared:
        return (9, c, "n/a (no trial of %s paired with %s)" % (IMPROVED, ORACLE_TRANSIT), th, "n/a")
    graded = grade_per_u({u: x.test for u, x in compared.items()})
    ours = "; ".join(
        "U = %d: %.1f %% ± %.1f %s"
        % (u, 100.0 * (g.test.mean + TH_IMPROVED), 100.0 * g.test.ci95, g.verdict)
        for u, g in graded.items()
    )
    ours += _per_u_tail(graded, compared)
    return (9, c, ours, th, combine({u: g.verdict for u, g in graded.items()}))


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

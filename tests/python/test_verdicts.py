"""The grading rules of the claims check (fwuav.report.verdicts) and the claims built on them
(fwuav.report.claims), on hand-made data: every verdict's branch, with the arithmetic in the
comments. The p-values of 1 and 2 degrees of freedom have closed forms:
P(T_1 > t) = 1/2 - atan(t) / pi and P(T_2 > t) = 1/2 - t / (2 sqrt(t^2 + 2)), so a two-sided
p is 1 - 2 atan(t) / pi and 1 - t / sqrt(t^2 + 2)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from fwuav.report import claims as cl
from fwuav.report.layout import Layout
from fwuav.report.sweep import SweepStats, load_sweep
from fwuav.report.training import Training
from fwuav.report.trials import TrialTable
from fwuav.report.verdicts import (
    ONE_POLICY,
    OVER_SEEDS,
    OVER_TRIALS,
    Paired,
    combine,
    compare,
    grade_per_u,
    holm,
    paired_test,
    verdict,
)

HEADER = (
    "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
    "norm_throughput,norm_energy\n"
)


def write_run(folder: Path, seed: int, ee: dict[str, dict[int, list[float]]], first: int = 0):
    """An evaluation folder: episodes.csv and a config.json carrying ``seed`` (which names
    its trials). ee[strategy][U] = the normalised EE per trial (trial k: episode first + k,
    10 U users); ee_bits_per_j is the same number (min-radius's EE is 1 on every trial), and
    min-radius's rows (1.0) are added on every trial."""
    folder.mkdir(parents=True, exist_ok=True)
    fleets = sorted({u for per in ee.values() for u in per})
    rows = []
    for u in fleets:
        n = max(len(per.get(u, [])) for per in ee.values())
        for k in range(n):
            rows.append("%d,min-radius,%d,%d,1,1,1,1,1,1" % (first + k, u, 10 * u))
        for s, per in ee.items():
            for k, v in enumerate(per.get(u, [])):
                rows.append("%d,%s,%d,%d,1,1,%r,%r,1,1" % (first + k, s, u, 10 * u, v, v))
    (folder / "episodes.csv").write_text(HEADER + "\n".join(rows) + "\n")
    (folder / "config.json").write_text(json.dumps({"seed": seed}))


def sweep_of(root: Path, ee: dict[str, dict[int, list[float]]]) -> SweepStats:
    """A one-seed sweep: one folder uNN/ per fleet size, all with seed 1."""
    for u in sorted({u for per in ee.values() for u in per}):
        write_run(root / ("u%02d" % u), 1, {s: {u: per[u]} for s, per in ee.items() if u in per})
    return load_sweep(Layout(str(root)))


# -- paired_test ---------------------------------------------------------------------------
def test_paired_test_by_hand() -> None:
    # [1, 3]: mean 2, s = sqrt(2), se = s / sqrt(2) = 1: CI t_{0.975,1} x 1 = 12.706;
    # t = 2, p = 1 - 2 atan(2) / pi = 1 - 2 x 1.107149 / 3.141593 = 0.295167.
    r = paired_test([1.0, 3.0])
    assert (r.mean, r.n) == (2.0, 2)
    assert r.ci95 == pytest.approx(12.706)
    assert r.p == pytest.approx(1.0 - 2.0 * math.atan(2.0) / math.pi, rel=1e-9)
    assert r.p == pytest.approx(0.295167, abs=1e-6)
    assert r.t == pytest.approx(2.0)
    # [1, 2, 6]: mean 3, sum of squares 4 + 1 + 9 = 14, s^2 = 7, se = sqrt(7 / 3) = 1.527525:
    # CI 4.303 x 1.527525 = 6.572941; t = 3 / 1.527525 = 1.963961,
    # p = 1 - t / sqrt(t^2 + 2) = 1 - 1.963961 / 2.420189 = 0.188497.
    r = paired_test([1.0, 2.0, 6.0])
    assert r.ci95 == pytest.approx(6.572941, abs=1e-6)
    t = 3.0 / math.sqrt(7.0 / 3.0)
    assert r.p == pytest.approx(1.0 - t / math.sqrt(t * t + 2.0), rel=1e-9)
    assert r.p == pytest.approx(0.188497, abs=1e-6)
    # [1, 2, 3, 4]: mean 2.5, s^2 = 5 / 3, se = 0.645497: CI 3.182 x 0.645497 = 2.053972;
    # t = 3.872983 with 3 dof: P(T_3 > t) = 1/2 - (atan(a) + a / (1 + a^2)) / pi, a = t / sqrt(3)
    # (= 2.236068): p = 1 - 2 (1.150262 + 0.372678) / pi = 0.030466.
    r = paired_test([1.0, 2.0, 3.0, 4.0])
    assert r.ci95 == pytest.approx(2.053972, abs=1e-6)
    a = 3.872983346 / math.sqrt(3.0)
    assert r.p == pytest.approx(1.0 - 2.0 * (math.atan(a) + a / (1 + a * a)) / math.pi, rel=1e-8)
    assert r.p == pytest.approx(0.030466, abs=1e-6)


def test_paired_test_edge_cases() -> None:
    assert paired_test([0.4]) == Paired(0.4, 0.0, 1, 1.0)  # n < 2: nothing to test
    empty = paired_test([])
    assert empty.n == 0 and empty.p == 1.0 and math.isnan(empty.mean)
    assert paired_test([0.0, 0.0, 0.0]) == Paired(0.0, 0.0, 3, 1.0)  # no spread, mean 0
    r = paired_test([0.5, 0.5, 0.5])  # no spread around a non-zero mean: certain
    assert (r.mean, r.ci95, r.p, r.t) == (0.5, 0.0, 0.0, math.inf)
    r = paired_test([1.0, float("nan"), 3.0, float("inf")])  # the non-finite are dropped
    assert r.n == 2 and r.mean == 2.0
    # Against scipy on a larger sample: p = 2 sf(|t|, n - 1).
    from scipy import stats

    x = [0.3, -0.1, 0.25, 0.4, 0.05, 0.2, -0.05, 0.15]
    r = paired_test(x)
    t = np.mean(x) / (np.std(x, ddof=1) / math.sqrt(len(x)))
    assert r.p == pytest.approx(2 * stats.t.sf(abs(t), len(x) - 1), rel=1e-12)
    assert r.p == pytest.approx(stats.ttest_1samp(x, 0.0).pvalue, rel=1e-12)


# -- holm, verdict, combine ---------------------------------------------------------------------
def test_holm_by_hand() -> None:
    # Sorted: 0.01 (x 3 = 0.03), 0.03 (x 2 = 0.06), 0.04 (x 1 = 0.04, raised to the running
    # maximum 0.06); in input order [0.03, 0.06, 0.06].
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    # Capped at 1: 0.5 x 2 = 1.0, then max(1.0, 0.6) = 1.0.
    assert holm([0.6, 0.5]) == [1.0, 1.0]
    assert holm([0.02]) == [0.02] and holm([]) == []


def test_verdict_every_branch() -> None:
    up, down = Paired(0.1, 0.05, 10, 0.01), Paired(-0.1, 0.05, 10, 0.01)
    assert verdict(up, 0.04) == "yes"  # significant, in the claimed direction
    assert verdict(up, 0.04, direction=-1) == "no"  # significant, the other way
    assert verdict(down, 0.04) == "no" and verdict(down, 0.04, direction=-1) == "yes"
    assert verdict(up, 0.05) == "yes"  # <= 0.05
    assert verdict(up, 0.06) == "tied"  # not significant after the correction
    assert verdict(Paired(0.0, 0.0, 3, 1.0), 1.0) == "tied"


def test_combine_every_branch() -> None:
    assert combine({2: "yes", 4: "yes"}) == "yes"
    assert combine({2: "yes", 4: "tied"}) == "partly"
    assert combine({2: "yes", 4: "no"}) == "partly"
    assert combine({2: "tied", 4: "no"}) == "no"
    assert combine({2: "tied", 4: "tied"}) == "tied"
    assert combine({}) == "n/a"


def test_grade_per_u_applies_holm_over_the_fleet_sizes() -> None:
    # Raw p 0.03 and 0.04 both pass alone; Holm: 2 x 0.03 = 0.06, max(0.06, 0.04) = 0.06: tied.
    g = grade_per_u({2: Paired(0.1, 0.05, 9, 0.03), 4: Paired(0.1, 0.05, 9, 0.04)})
    assert [(x.p_holm, x.verdict) for x in g.values()] == [
        (pytest.approx(0.06), "tied"),
        (pytest.approx(0.06), "tied"),
    ]
    g = grade_per_u({2: Paired(-0.1, 0.05, 9, 0.01), 4: Paired(0.1, 0.05, 9, 0.04)}, -1)
    assert (g[2].verdict, g[4].verdict) == ("yes", "no")  # 0.02 and 0.04


# -- compare: over seeds, one trained policy, pooled heuristics -------------------------------
def seeded_root(tmp_path: Path) -> Path:
    """U = 2 with two training seeds (folders seed1/, seed2/, trials 0..2 and 10..12).
    ddqn - energy-saving per trial: seed 1 0.25, 0.375, 0.125 (mean 0.25); seed 2 -0.125, 0,
    -0.125 (mean -0.0833): the seeds rank the two the other way round."""
    root = tmp_path / "seeded"
    write_run(
        root / "u02" / "seed1",
        1,
        {"ddqn": {2: [1.75, 1.875, 1.625]}, "energy-saving": {2: [1.5] * 3}},
    )
    write_run(
        root / "u02" / "seed2",
        2,
        {"ddqn": {2: [1.375, 1.5, 1.375]}, "energy-saving": {2: [1.5] * 3}},
        first=10,
    )
    return root


def test_compare_over_seeds_one_policy_and_pooled(tmp_path: Path) -> None:
    root = seeded_root(tmp_path)
    files = [p for _, p in Layout(str(root)).leaves_with("episodes.csv")]
    table = TrialTable(files)
    # A learner over seeds: the per-seed means 0.25 and -1/12 (n = 2): mean 1/12, s =
    # (1/3) / sqrt(2), se = 1/6: CI 12.706 / 6 = 2.117667; t = 0.5, p = 1 - 2 atan(0.5) / pi.
    got = compare(table, "ddqn", "energy-saving")[2]
    assert got.over == OVER_SEEDS and got.test.n == 2
    assert got.seed_means == pytest.approx((0.25, -1 / 12))
    assert got.test.mean == pytest.approx(1 / 12)
    assert got.test.ci95 == pytest.approx(12.706 / 6)
    assert got.test.p == pytest.approx(1 - 2 * math.atan(0.5) / math.pi)
    assert got.flip  # seed 2's mean is below 0, the mean over seeds above
    # Over trials instead (over_seeds=False): the 6 differences pooled.
    pooled = compare(table, "ddqn", "energy-saving", over_seeds=False)[2]
    assert pooled.over == OVER_TRIALS and pooled.test.n == 6 and not pooled.flip
    # A heuristic pools the trials of both files: energy-saving - min-radius = 0.5 x 6.
    h = compare(table, "energy-saving", "min-radius")[2]
    assert h.over == OVER_TRIALS and h.test.n == 6 and h.test.mean == 0.5
    # One trained policy: seed 1's folder alone, tested over its 3 trials.
    one = compare(TrialTable([files[0]]), "ddqn", "energy-saving")[2]
    assert one.over == ONE_POLICY and one.test.n == 3 and one.test.mean == 0.25
    # A transform of the pair: ddqn / energy-saving - 1 = 1/6, 1/4, 1/12 (mean 1/6).
    r = compare(TrialTable([files[0]]), "ddqn", "energy-saving", diff=lambda x, y: x / y - 1)
    assert r[2].test.mean == pytest.approx(1 / 6)


# -- claim 1 -------------------------------------------------------------------------------
# ddqn against energy-saving (1.5 on every trial) and min-radius (1.0), 4 trials per U.
# U2_LEAD: differences 0.25, 0.375, 0.125, 0.25 to energy-saving: mean 0.25, s^2 = (1/32) / 3,
# se = sqrt(1/384) = 0.051031, CI 3.182 x 0.051031 = 0.162 (t = 4.899, 3 dof: p = 0.0163);
# against min-radius the differences are 0.5 larger (t = 14.7), so energy-saving is the rival.
U2_LEAD = [1.75, 1.875, 1.625, 1.75]
U4_LEAD = [1.875, 2.0, 1.75, 1.875]  # differences 0.375 +- the same: t = 7.35, p = 0.0052
U4_TIE = [1.625, 1.375, 1.5, 1.5]  # differences 0.125, -0.125, 0, 0: mean 0, p = 1


def test_claim_1_yes_partly_no(tmp_path: Path) -> None:
    # yes: Holm over U = 2, 4: sorted 0.0052 x 2 = 0.0104, then max(0.0104, 0.0163) = 0.0163.
    st = sweep_of(tmp_path / "yes", {"ddqn": {2: U2_LEAD, 4: U4_LEAD}, "energy-saving": es(2, 4)})
    row = cl.claim_best_everywhere(st)
    assert row[2] == (
        "U = 2: vs energy-saving +0.250 ± 0.162 yes; U = 4: vs energy-saving +0.375 ± 0.162 "
        "yes (one trained policy; CI over trials)"
    )
    assert row[4] == "yes"
    # partly: at U = 4 a tie (p = 1); Holm: 0.0163 x 2 = 0.0326 <= 0.05: yes at U = 2 still.
    st = sweep_of(tmp_path / "partly", {"ddqn": {2: U2_LEAD, 4: U4_TIE}, "energy-saving": es(2, 4)})
    row = cl.claim_best_everywhere(st)
    assert row[2] == (
        "U = 2: vs energy-saving +0.250 ± 0.162 yes; U = 4: vs energy-saving +0.000 ± 0.162 "
        "tied; tied at U = 4 (one trained policy; CI over trials)"
    )
    assert row[4] == "partly"
    # no: energy-saving at 2.0 beats ddqn by 0.25 on average (p = 0.0163): no at the only U.
    st = sweep_of(tmp_path / "no", {"ddqn": {2: U2_LEAD}, "energy-saving": {2: [2.0] * 4}})
    row = cl.claim_best_everywhere(st)
    assert row[2].startswith("U = 2: vs energy-saving -0.250 ± 0.162 no; no at U = 2")
    assert row[4] == "no"
    # tied: only the tie.
    st = sweep_of(tmp_path / "tied", {"ddqn": {4: U4_TIE}, "energy-saving": es(4)})
    assert cl.claim_best_everywhere(st)[4] == "tied"


def es(*fleets: int) -> dict[int, list[float]]:
    return {u: [1.5] * 4 for u in fleets}


def test_claim_1_over_seeds_names_the_ranking_flip(tmp_path: Path) -> None:
    # seeded_root: per-seed means 0.25 and -1/12 over 2 seeds: mean +0.083 ± 2.118, p = 0.705:
    # tied, and seed 2 ranks energy-saving first.
    st = load_sweep(Layout(str(seeded_root(tmp_path))))
    assert st.trials is not None
    row = cl.claim_best_everywhere(st)
    assert row[2] == (
        "U = 2: vs energy-saving +0.083 ± 2.118 tied; tied at U = 2; ranking flips for some "
        "seed at U = 2 (over 2 training seeds; CI over seeds)"
    )
    assert row[4] == "tied"


def test_claims_without_episodes_are_na(tmp_path: Path) -> None:
    from fwuav.csvio import SWEEP_COLUMNS

    lines = [",".join(SWEEP_COLUMNS)]
    for u in (2, 6):
        for s, m in (("ddqn", 1.7), ("min-radius", 1.0), ("hover", 0.26), ("energy-saving", 1.4)):
            lines.append("%d,%s,10,%g,0.01,1,0,1,0" % (u, s, m))
    (tmp_path / "sweep.csv").write_text("\n".join(lines) + "\n")
    st = load_sweep(Layout(str(tmp_path)))
    assert st.trials is None
    assert cl.claim_best_everywhere(st)[2:] == (
        cl.NEEDS_TRIALS,
        cl.claim_best_everywhere(st)[3],
        "n/a",
    )
    assert cl.claim_gain_drop(st)[2].endswith("(no CI: needs the episodes.csv files)")
    for row in (cl.claim_gain_drop(st), cl.claim_hover_far_below(st)):
        assert row[4] == "n/a"
    assert cl.claim_energy_saving_small_fleets(st)[4] == "n/a"
    assert cl.claim_max_gain(st)[4] == "yes"  # claim 2 reads the means: +70 %


# -- claim 3 -------------------------------------------------------------------------------
def test_claim_3_yes_no_exceeds(tmp_path: Path) -> None:
    # yes: x 100, U = 2 170, 172, 168 and U = 6 158, 160, 156: drop 12; each side s^2 = 4,
    # s^2 / n = 4/3; se = sqrt(8/3) = 1.633; Welch dof = (8/3)^2 / (2 (4/3)^2 / 2) = 4:
    # half-width 2.776 x 1.633 = 4.533, CI 7.5..16.5, which meets [5, 15].
    st = sweep_of(tmp_path / "yes", {"ddqn": {2: [1.70, 1.72, 1.68], 6: [1.58, 1.60, 1.56]}})
    row = cl.claim_gain_drop(st)
    assert row[2] == (
        "+70.0 % at U = 2 -> +58.0 % at U = 6: drop 12.0 ± 4.5 points (Welch 95 % CI "
        "7.5..16.5, one trained policy; CI over trials)"
    )
    assert row[4] == "yes"
    assert "[5, 15]" in row[3]
    # no: U = 6 140, 142, 138: drop 30 ± 4.5, CI 25.5..34.5, above 15: it falls by more.
    st = sweep_of(tmp_path / "no", {"ddqn": {2: [1.70, 1.72, 1.68], 6: [1.40, 1.42, 1.38]}})
    assert cl.claim_gain_drop(st)[4] == "no"
    assert "drop 30.0 ± 4.5 points" in cl.claim_gain_drop(st)[2]
    # exceeds: 170, 170.1, 169.9 and 169, 169.1, 168.9: s^2 = 0.01 per side, se =
    # sqrt(0.02 / 3) = 0.0816, 4 dof: half-width 0.227, CI 0.8..1.2, below 5: falls by less.
    st = sweep_of(
        tmp_path / "exceeds", {"ddqn": {2: [1.700, 1.701, 1.699], 6: [1.690, 1.691, 1.689]}}
    )
    row = cl.claim_gain_drop(st)
    assert "drop 1.0 ± 0.2 points (Welch 95 % CI 0.8..1.2" in row[2]
    assert row[4] == "exceeds"
    assert (cl.TH_DROP_PAPER, cl.TH_DROP_TOL) == (10.0, 5.0)


# -- claim 5 -------------------------------------------------------------------------------
# hover against 0.5 x min-radius (the only fixed-wing strategy: 1.0 on every trial).
HOVER_LOW = [0.26, 0.27, 0.25]  # -0.24, -0.23, -0.25: s = 0.01, t = -41.6, p = 0.00058
HOVER_TIE = [0.25, 0.75, 0.5]  # -0.25, 0.25, 0: mean 0, p = 1
HOVER_HIGH = [0.6, 0.61, 0.59]  # 0.1 +- 0.01: t = 17.3, p = 1 - t / sqrt(t^2 + 2) = 0.0033


def test_claim_5_yes_partly_no(tmp_path: Path) -> None:
    st = sweep_of(tmp_path / "yes", {"hover": {2: HOVER_LOW}})
    row = cl.claim_hover_far_below(st)
    # CI 4.303 x 0.01 / sqrt(3) = 0.0248.
    assert row[2] == (
        "hover EE 0.260..0.260; at most 0.26 x the weakest fixed-wing; hover − 0.5 × weakest "
        "closest to 0 at U = 2 (vs min-radius): -0.240 ± 0.025; yes at 1 of 1 U (trials pooled)"
    )
    assert row[4] == "yes"
    # partly: a tie at U = 4 (Holm: 2 x 0.00058 still passes at U = 2).
    st = sweep_of(tmp_path / "partly", {"hover": {2: HOVER_LOW, 4: HOVER_TIE}})
    row = cl.claim_hover_far_below(st)
    assert row[2].endswith("+0.000 ± 0.621; yes at 1 of 2 U; tied at U = 4 (trials pooled)")
    assert row[4] == "partly"
    # no: hover above half of min-radius at U = 4 (significantly, direction -1 wanted).
    st = sweep_of(tmp_path / "no", {"hover": {4: HOVER_HIGH}})
    row = cl.claim_hover_far_below(st)
    assert row[2].endswith("+0.100 ± 0.025; yes at 0 of 1 U; no at U = 4 (trials pooled)")
    assert row[4] == "no"


# -- claim 6 -------------------------------------------------------------------------------
def test_claim_6_yes_partly_no(tmp_path: Path) -> None:
    # yes: U = 2 1.5, 1.625, 1.375: paired +0.5, s = 0.125, CI 4.303 x 0.125 / sqrt(3) =
    # 0.311 (good); U = 6 0.875, 1.125, 1.0: +0 ± 0.311 (not good); decrease 0.5 with Welch
    # half-width 2.776 x sqrt(2 x (1/64) / 3) = 0.283 (4 dof): beyond its CI.
    st = sweep_of(
        tmp_path / "yes", {"energy-saving": {2: [1.5, 1.625, 1.375], 6: [0.875, 1.125, 1.0]}}
    )
    row = cl.claim_energy_saving_small_fleets(st)
    assert row[2] == (
        "EE − min-radius (paired): U = 2: +0.500 ± 0.311 (good), U = 6: +0.000 ± 0.311 "
        "(not good); EE 1.500 at U = 2 -> 1.000 at U = 6: decrease +0.500 ± 0.283 (Welch; "
        "beyond its CI)"
    )
    assert row[4] == "yes"
    # partly: s = 0.0625 on both sides (CI 0.155): U = 2 +0.5 (good), U = 6 +0.25 (good
    # still); decrease 0.25 against 2.776 x sqrt(2 x (1/256) / 3) = 0.142: beyond.
    st = sweep_of(
        tmp_path / "partly",
        {"energy-saving": {2: [1.5, 1.5625, 1.4375], 6: [1.25, 1.3125, 1.1875]}},
    )
    row = cl.claim_energy_saving_small_fleets(st)
    assert "U = 6: +0.250 ± 0.155 (good)" in row[2]
    assert "decrease +0.250 ± 0.142 (Welch; beyond its CI)" in row[2]
    assert row[4] == "partly"
    # no: U = 6 at 1.4375 (good), a decrease of 0.0625 < 0.142: within its CI.
    st = sweep_of(
        tmp_path / "no", {"energy-saving": {2: [1.5, 1.5625, 1.4375], 6: [1.4375, 1.5, 1.375]}}
    )
    row = cl.claim_energy_saving_small_fleets(st)
    assert "decrease +0.062 ± 0.142 (Welch; within its CI)" in row[2]
    assert row[4] == "no"


# -- claim 7 -------------------------------------------------------------------------------
def training(ddqn: list[float], first: int = 1) -> Training:
    """10 episodes (rolling window round(0.1 x 10) = 1: the rolling means are the values),
    energy-saving at 1.25 and min-radius at 1.0 throughout."""
    eps = np.arange(first, first + len(ddqn), dtype=float)
    series = {
        "ddqn": np.array(ddqn),
        "min-radius": np.ones(len(ddqn)),
        "energy-saving": np.full(len(ddqn), 1.25),
    }
    return Training(eps, series, 10, ["training.csv"])


CURVE = [0.5, 1.0, 1.5, 1.0, 1.5, 1.0, 1.375, 1.5, 1.5, 1.75]


def test_claim_7_overtaking_numbers() -> None:
    # Ahead of 1.25 at episodes 3, 5, 7, 8, 9, 10: first ahead at 3, stays ahead from 7 with a
    # margin of 1.375 - 1.25 = 0.125; from episode 3 on, 6 of the 8 episodes ahead: 75 %.
    tr = training(CURVE)
    assert tr.window == 1
    ov = tr.overtaking()
    assert ov is not None and tuple(ov) == (7, 3, 0.125, 0.75)
    row = cl.claim_overtaking(tr)
    assert row[2] == (
        "ahead of all heuristics from episode 7 of 10 (U = 10, rolling window 1 episodes), by "
        "+0.1250 there (rolling means, learner − best heuristic); first ahead at episode 3; "
        "ahead in 75 % of the episodes from then on"
    )
    assert row[4] == "yes"
    # The same curve from episode 200 on: stays ahead from 206 > 150: no.
    assert cl.claim_overtaking(training(CURVE, first=200))[4] == "no"
    # Behind at the last episode: never stays ahead; from episode 3 on 5 of 8 ahead (62 %).
    tr = training(CURVE[:-1] + [1.0])
    assert tuple(tr.overtaking() or ()) == (None, 3, None, 0.625)
    row = cl.claim_overtaking(tr)
    assert row[2] == (
        "never stays ahead (U = 10, 10 episodes, rolling window 1 episodes); first ahead at "
        "episode 3; ahead in 62 % of the episodes from then on"
    )
    assert row[4] == "no"
    row = cl.claim_overtaking(training([1.0] * 10))
    assert row[2].endswith("; never ahead") and row[4] == "no"


# -- claim 9 -------------------------------------------------------------------------------
# ddqn-improved against oracle-transit (EE 2.0 on every trial), per trial ratio - 0.95.
STRONG = [1.96, 1.98, 2.0, 1.98]  # 0.03, 0.04, 0.05, 0.04: t = 9.80, 3 dof, p = 0.0023
WEAK = [1.94, 1.96, 1.98]  # 0.02, 0.03, 0.04: t = 5.20, p = 1 - t / sqrt(t^2 + 2) = 0.0351
TIE = [1.8, 2.0, 1.9]  # -0.05, 0.05, 0: p = 1 (to rounding)
LOW = [1.8, 1.82, 1.78]  # -0.05 +- 0.01: t = -8.66, p = 1 - t / sqrt(t^2 + 2) = 0.0131


def improved(tmp_path: Path, name: str, per_u: dict[int, list[float]]) -> SweepStats:
    return sweep_of(
        tmp_path / name,
        {
            "ddqn-improved": per_u,
            "oracle-transit": {u: [2.0] * len(v) for u, v in per_u.items()},
        },
    )


def test_claim_9_yes_partly_tied_no(tmp_path: Path) -> None:
    # yes: WEAK alone: 98.0 % ± 100 x 4.303 x 0.01 / sqrt(3) = 2.5 points, p = 0.0351.
    row = cl.claim_improved_share(improved(tmp_path, "yes", {2: WEAK}))
    assert row is not None
    assert row[2] == "U = 2: 98.0 % ± 2.5 yes (one trained policy; CI over trials)"
    assert row[4] == "yes"
    # Holm makes the difference: beside a tie, WEAK's 0.0351 becomes 2 x 0.0351 = 0.070: tied.
    row = cl.claim_improved_share(improved(tmp_path, "tied", {2: WEAK, 4: TIE}))
    assert row is not None and row[4] == "tied"
    assert row[2].startswith("U = 2: 98.0 % ± 2.5 tied; U = 4: 95.0 % ± ")
    # partly: STRONG (2 x 0.0023 = 0.0045) beside the tie: 99.0 % ± 100 x 3.182 x 0.00408.
    row = cl.claim_improved_share(improved(tmp_path, "partly", {2: STRONG, 4: TIE}))
    assert row is not None and row[4] == "partly"
    assert row[2].startswith("U = 2: 99.0 % ± 1.3 yes; U = 4: 95.0 % ± ")
    assert row[2].endswith(" tied; tied at U = 4 (one trained policy; CI over trials)")
    # no: 90 % ± 2.5, significantly below 95 %.
    row = cl.claim_improved_share(improved(tmp_path, "no", {4: LOW}))
    assert row is not None
    assert row[2] == "U = 4: 90.0 % ± 2.5 no; no at U = 4 (one trained policy; CI over trials)"
    assert row[4] == "no"
    assert "optimum" not in row[1] and "best static orbits found" in row[1]

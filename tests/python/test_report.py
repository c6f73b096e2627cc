"""fwuav report (python -m fwuav.report) on synthetic runs (make_fake_runs.py):
figures, report.md sections, claims-check numbers, folder kinds and bad input.

Ported from tests/plot/test_plot.py (unittest); every assertion kept.
"""

import csv
import os
import re
import struct

import pytest

from conftest import Result, run_plot

FIGURES = [
    "fig2_orbits",
    "fig3_training",
    "fig4_ee",
    "fig5_throughput",
    "fig6_energy",
    "fig7_transit",
]


def claims_table(report_text: str) -> dict[str, tuple[str, str, str, str]]:
    """{'1': (claim, ours, threshold, holds), ...} from the claims-check table."""
    sec = report_text.split("## Claims check", 1)[1]
    rows = {}
    for line in sec.splitlines():
        m = re.match(r"^\| (\w+) \| (.*) \| (.*) \| (.*) \| (\S+) \|$", line)
        if m and m.group(1) != "#":
            rows[m.group(1)] = (m.group(2), m.group(3), m.group(4), m.group(5))
    return rows


def png_size(path: str) -> tuple[int, int]:
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


def overtake_by_hand(training_csv: str) -> tuple[int | None, int, int]:
    """Independent re-computation of claim 7: centred rolling mean (window 10 % of the
    episodes, truncated at the ends), first episode from which ddqn stays above every
    heuristic (every strategy except ddqn and oracle)."""
    return overtaking_by_hand(training_csv)[:3]


def overtaking_by_hand(
    training_csv: str,
) -> tuple[int | None, int, int, int | None, float | None, float | None]:
    """Claim 7 by hand: (stays-ahead episode, episodes, window, first episode ahead, margin
    ddqn - best heuristic at the stays-ahead episode, share of the episodes from the first
    crossing on with ddqn ahead)."""
    series: dict[str, dict[int, float]] = {}
    with open(training_csv) as f:
        for r in csv.DictReader(f):
            series.setdefault(r["strategy"], {})[int(r["episode"])] = float(r["norm_ee"])
    eps = sorted(series["ddqn"])
    n = len(eps)
    w = max(1, int(round(0.1 * n)))

    def roll(s: str) -> list[float]:
        y = [series[s][e] for e in eps]
        out = []
        for i in range(n):
            lo, hi = max(0, i - (w - 1) // 2), min(n, i + w // 2 + 1)
            out.append(sum(y[lo:hi]) / (hi - lo))
        return out

    dd = roll("ddqn")
    heur = [roll(s) for s in series if s not in ("ddqn", "oracle")]
    best = [max(h[i] for h in heur) for i in range(n)]
    ahead = [dd[i] > best[i] for i in range(n)]
    first = next((i for i in range(n) if ahead[i]), None)
    share = None if first is None else sum(ahead[first:]) / (n - first)
    first_ep = None if first is None else eps[first]
    if not ahead[-1]:
        return None, n, w, first_ep, None, share
    k = n - 1
    while k > 0 and ahead[k - 1]:
        k -= 1
    return eps[k], n, w, first_ep, dd[k] - best[k], share


def claim7_text(training_csv: str, uu: str) -> str:
    """Claim 7's "our number" for a curve that stays ahead, from ``overtaking_by_hand``."""
    ep, n, w, first, margin, share = overtaking_by_hand(training_csv)
    assert ep is not None and first is not None and margin is not None and share is not None
    return (
        "ahead of all heuristics from episode %d of %d (%s, rolling window %d episodes), by "
        "%+.4f there (rolling means, learner − best heuristic); first ahead at episode %d; "
        "ahead in %.0f %% of the episodes from then on" % (ep, n, uu, w, margin, first, 100 * share)
    )


def episode_values(path: str, metric: str = "norm_ee") -> dict[str, dict[int, float]]:
    """{strategy: {episode: value}} of an episodes.csv."""
    out: dict[str, dict[int, float]] = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            out.setdefault(r["strategy"], {})[int(r["episode"])] = float(r[metric])
    return out


def t_test_by_hand(d: list[float]) -> tuple[float, float, float, float]:
    """(mean, 95 % CI half-width, t, two-sided p) of paired differences: s / sqrt(n) times
    the Student-t table value, p = 2 P(T_{n-1} > |t|) from scipy."""
    from scipy import stats

    from fwuav.stats import student_t975

    n = len(d)
    m = sum(d) / n
    se = (sum((x - m) ** 2 for x in d) / (n - 1) / n) ** 0.5
    t = m / se
    return m, student_t975(n - 1) * se, t, float(2 * stats.t.sf(abs(t), n - 1))


def welch_by_hand(a: list[float], b: list[float]) -> tuple[float, float]:
    """mean(a) - mean(b) and its Welch 95 % CI half-width (dof truncated, the t table)."""
    from fwuav.stats import student_t975

    def mv(x: list[float]) -> tuple[float, float]:
        m = sum(x) / len(x)
        return m, sum((v - m) ** 2 for v in x) / (len(x) - 1) / len(x)

    (ma, va), (mb, vb) = mv(a), mv(b)
    dof = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    return ma - mb, student_t975(max(1, int(dof))) * (va + vb) ** 0.5


def assert_figures(outdir: str, names: list[str]) -> None:
    for name in names:
        for ext in ("png", "pdf"):
            p = os.path.join(outdir, "%s.%s" % (name, ext))
            assert os.path.isfile(p), p
            assert os.path.getsize(p) > 1000, p
        with open(os.path.join(outdir, name + ".pdf"), "rb") as f:
            assert f.read(5) == b"%PDF-"
        w, h = png_size(os.path.join(outdir, name + ".png"))
        assert w == 700, name  # 3.5 in at 200 dpi
        tall = name == "fig7_transit"  # two panels: 4 in high
        assert (h == 800) if tall else (500 <= h <= 600), (name, h)  # else 2.5 .. 3 in
    leftovers = [f for f in os.listdir(outdir) if ".tmp" in f]
    assert leftovers == []


def read_report(root: str) -> str:
    with open(os.path.join(root, "report.md")) as f:
        return f.read()


@pytest.fixture(scope="module")
def sweep(fake_runs: str) -> tuple[str, Result]:
    """The one-seed sweep folder and the result of `fwuav_plot.py SWEEP --report`."""
    root = os.path.join(fake_runs, "one", "sweep")
    return root, run_plot(root, "--report")


# -- full sweep ------------------------------------------------------------------------
def test_sweep_all_figures(sweep: tuple[str, Result]) -> None:
    root, (rc, out, err) = sweep
    assert rc == 0, err
    assert_figures(os.path.join(root, "figures"), FIGURES)
    assert os.path.isfile(os.path.join(root, "report.md"))
    # Only the expected warning: no U = 10 training run in this sweep.
    assert "using U = 6" in err
    assert "skipped" not in err
    # stdout: one line per figure (its PNG), then report.md.
    assert out.splitlines() == [os.path.join(root, "figures", f + ".png") for f in FIGURES] + [
        os.path.join(root, "report.md")
    ]


def test_report_sections(sweep: tuple[str, Result]) -> None:
    text = read_report(sweep[0])
    assert "seed **7**" in text
    assert "version **0.0.0-fake**" in text
    for name in FIGURES:
        assert "](figures/%s.png)" % name in text
    # Sweep table: mean +- CI per strategy per U (design values of make_fake_runs).
    assert re.search(r"\| 2 \| 1\.700 ± 0\.0\d\d \| 1\.000 ± 0\.000 \| 0\.270 ± ", text)
    assert re.search(r"\| 6 \| 0\.620 ± 0\.00\d \| 1\.000 ± 0\.000 \| 3\.830 ± ", text)


def test_claims_numbers(sweep: tuple[str, Result]) -> None:
    root = sweep[0]
    text = read_report(root)
    c = claims_table(text)
    ep_file = {u: os.path.join(root, "u%02d" % u, "episodes.csv") for u in (2, 4, 6)}
    ee = {u: episode_values(p) for u, p in ep_file.items()}
    # (1) Per U, ddqn - each heuristic per trial (40 trials, one trained policy); the rival is
    # the heuristic with the smallest t. By design energy-saving (1.75) beats ddqn (1.70) at
    # U = 2: a paired difference of exactly -0.050 (both sets of noise have mean 0), whose
    # p (about 0.02) is the largest of the three, so Holm leaves it as it is: "no" at U = 2;
    # at U = 4 and 6 ddqn leads by 0.4 to 0.6 with t ~ 30: "yes". One U yes, one no: partly.
    tests = {}
    for u in (2, 4, 6):
        got = []
        for h in ("min-radius", "hover", "random-walk", "energy-saving"):
            d = [ee[u]["ddqn"][e] - ee[u][h][e] for e in sorted(ee[u]["ddqn"])]
            got.append((t_test_by_hand(d), h))
        tests[u] = min(got, key=lambda x: x[0][2])  # smallest t
    assert tests[2][1] == "energy-saving" and abs(tests[2][0][0] + 0.05) < 1e-12
    ps = sorted((tests[u][0][3], u) for u in tests)
    holm, running = {}, 0.0
    for j, (p, u) in enumerate(ps):  # Holm: (m - j) p_(j), running maximum
        running = max(running, min(1.0, (3 - j) * p))
        holm[u] = running
    assert holm[2] == tests[2][0][3] <= 0.05 and max(holm[4], holm[6]) < 1e-6
    verdicts = {2: "no", 4: "yes", 6: "yes"}
    assert c["1"][1] == (
        "; ".join(
            "U = %d: vs %s %+.3f ± %.3f %s"
            % (u, tests[u][1], tests[u][0][0], tests[u][0][1], verdicts[u])
            for u in (2, 4, 6)
        )
        + "; no at U = 2 (one trained policy; CI over trials)"
    )
    assert c["1"][3] == "partly"
    # (2) gains 70, 62, 56 % -> max +70 % at U = 2, ± 100 x sweep.csv's CI there.
    with open(os.path.join(root, "sweep.csv")) as f:
        row = next(r for r in csv.DictReader(f) if (r["uavs"], r["strategy"]) == ("2", "ddqn"))
    assert c["2"][1] == "max +70.0 %% ± %.1f at U = 2" % (100 * float(row["norm_ee_ci95"]))
    assert c["2"][3] == "yes"
    # (3) 70 - 56 = 14 points, Welch over the 40 + 40 trials (x 100): a CI of about ± 3.3,
    # inside [5, 15] at its lower end (10.7): yes.
    drop, half = welch_by_hand(
        [100 * v for v in ee[2]["ddqn"].values()], [100 * v for v in ee[6]["ddqn"].values()]
    )
    assert abs(drop - 14.0) < 1e-9 and drop - half < 15.0
    assert c["3"][1] == (
        "+70.0 %% at U = 2 -> +56.0 %% at U = 6: drop 14.0 ± %.1f points (Welch 95 %% CI "
        "%.1f..%.1f, one trained policy; CI over trials)" % (half, drop - half, drop + half)
    )
    assert c["3"][3] == "yes"
    # (4a) energies 0.58, 0.60, 0.62 -> -40 %; (4b) 0.98, 0.975, 0.97 -> -2.5 %.
    assert "= -40.0 %" in c["4a"][1]
    assert c["4a"][3] == "yes"
    assert "= -2.5 %" in c["4b"][1]
    assert c["4b"][3] == "yes"
    # (5) hover 0.26..0.27; worst ratio 0.26 / 0.93 (energy-saving at U = 6) = 0.28. Paired
    # hover - 0.5 x the weakest fixed-wing: 0.27 - 0.5 = -0.23 at U = 2 and 4 (min-radius),
    # 0.26 - 0.465 = -0.205 at U = 6 (energy-saving), each with t far below -10: yes.
    assert "hover EE 0.260..0.270" in c["5"][1]
    assert "at most 0.28 x" in c["5"][1]
    d5 = [ee[6]["hover"][e] - 0.5 * ee[6]["energy-saving"][e] for e in sorted(ee[6]["hover"])]
    m5, h5, _, _ = t_test_by_hand(d5)
    assert (
        "hover − 0.5 × weakest closest to 0 at U = 6 (vs energy-saving): %+.3f ± %.3f; "
        "yes at 3 of 3 U (trials pooled)" % (m5, h5)
    ) in c["5"][1]
    assert c["5"][3] == "yes"
    # (6) energy-saving 1.75 at U = 2 (paired +0.75 over min-radius: good), 0.93 at U = 6
    # (-0.07: not good), a decrease of 0.82, far beyond its Welch CI: yes.
    m2, h2, _, _ = t_test_by_hand([v - 1.0 for v in ee[2]["energy-saving"].values()])
    m6, h6, _, _ = t_test_by_hand([v - 1.0 for v in ee[6]["energy-saving"].values()])
    dec, hdec = welch_by_hand(
        list(ee[2]["energy-saving"].values()), list(ee[6]["energy-saving"].values())
    )
    assert c["6"][1] == (
        "EE − min-radius (paired): U = 2: %+.3f ± %.3f (good), U = 6: %+.3f ± %.3f (not good); "
        "EE 1.750 at U = 2 -> 0.930 at U = 6: decrease %+.3f ± %.3f (Welch; beyond its CI)"
        % (m2, h2, m6, h6, dec, hdec)
    )
    assert c["6"][3] == "yes"
    # (7) from u06/training.csv (nearest to U = 10).
    ep, n, w = overtake_by_hand(os.path.join(root, "u06", "training.csv"))
    assert ep is not None
    assert c["7"][1] == claim7_text(os.path.join(root, "u06", "training.csv"), "U = 6")
    assert c["7"][3] == ("yes" if ep <= 150 else "no")
    assert "8" not in c  # no oracle in the data
    # How the verdicts are graded: said once, below the table.
    note = text.split("## Claims check", 1)[1].split("\n| 7 |", 1)[1].split("\n\n", 1)[1]
    assert note.startswith("How the verdicts are graded") and "Holm" in note
    assert text.count("How the verdicts are graded") == 1


# -- oracle: claim 8 pairs ddqn and oracle on the same trials ----------------------------
def test_oracle_ratio_is_per_trial_on_the_oracle_trials(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "oracle_sweep")
    os.makedirs(os.path.join(root, "u02"), exist_ok=True)
    header = (
        "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
        "norm_throughput,norm_energy\n"
    )
    # EE [bits/J] per trial: min-radius 1, ddqn 3 / 4 / 9, oracle 4 / 5 on trials 0 and 1
    # only. Per trial ddqn / oracle = 0.75 and 0.8: mean 77.5 %, CI half-width
    # t(1) * s / sqrt(2) = 12.706 * 0.035355 / 1.41421 = 0.31765 (31.8 points). The ratio of
    # the mean normalised EEs would be (16 / 3) / 4.5 = 118.5 %, trial 2 included.
    rows = []
    for e, (d, o) in enumerate([(3, 4), (4, 5), (9, None)]):
        rows.append("%d,ddqn,2,10,1,1,%g,%g,1,1" % (e, d, d))
        rows.append("%d,min-radius,2,10,1,1,1,1,1,1" % e)
        if o is not None:
            rows.append("%d,oracle,2,10,1,1,%g,%g,1,1" % (e, o, o))
    with open(os.path.join(root, "u02", "episodes.csv"), "w") as f:
        f.write(header + "\n".join(rows) + "\n")
    rc, out, err = run_plot(root, "--report")
    assert rc == 0, err
    c = claims_table(read_report(root))
    assert "U = 2: 77.5 % ± 31.8" in c["8"][1]
    assert "on the 2 trials with an oracle run" in c["8"][2]
    assert "Evaluation episodes per cell: 3 (oracle: 2)." in read_report(root)


def test_claim_8_headline_is_oracle_transit_and_shows_both(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "transit_sweep")
    os.makedirs(os.path.join(root, "u04"), exist_ok=True)
    header = (
        "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
        "norm_throughput,norm_energy\n"
    )
    # EE per trial: ddqn 9 / 8, oracle-transit 10 / 10, oracle 12 / 10. Per trial ddqn /
    # oracle-transit = 0.9, 0.8: mean 85 %, half-width 12.706 * 0.070711 / 1.41421 = 0.6353
    # (63.5 points); ddqn / oracle = 0.75, 0.8: mean 77.5 %, half-width 31.8 points.
    rows = []
    for e, (d, t, o) in enumerate([(9, 10, 12), (8, 10, 10)]):
        rows.append("%d,ddqn,4,10,1,1,%g,%g,1,1" % (e, d, d))
        rows.append("%d,min-radius,4,10,1,1,1,1,1,1" % e)
        rows.append("%d,oracle-transit,4,10,1,1,%g,%g,1,1" % (e, t, t))
        rows.append("%d,oracle,4,10,1,1,%g,%g,1,1" % (e, o, o))
    with open(os.path.join(root, "u04", "episodes.csv"), "w") as f:
        f.write(header + "\n".join(rows) + "\n")
    rc, out, err = run_plot(root, "--report")
    assert rc == 0, err
    c = claims_table(read_report(root))
    assert (
        "oracle-transit (the best static orbits found, flown from the start position)" in c["8"][0]
    )
    assert "reachable" not in c["8"][0] and "optimum" not in read_report(root)
    assert c["8"][1] == (
        "vs oracle-transit: U = 4: 85.0 % ± 63.5 — vs oracle: U = 4: 77.5 % ± 31.8"
    )
    # The oracles are references, not rivals: claim 1 compares ddqn with the heuristics only.
    assert "oracle" not in c["1"][1]


# -- claim 9: ddqn-improved, evaluated in uNN/improved/, paired with uNN/'s oracle rows ----
def _write_job(folder: str, eval_seed: int, rows: list[str]) -> None:
    os.makedirs(folder, exist_ok=True)
    header = (
        "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
        "norm_throughput,norm_energy\n"
    )
    with open(os.path.join(folder, "episodes.csv"), "w") as f:
        f.write(header + "\n".join(rows) + "\n")
    # A sweep job's config.json: its own train seed, the evaluation seed both learners share.
    with open(os.path.join(folder, "config.json"), "w") as f:
        f.write(
            '{"command": "sweep", "seed": 5, "flight": {"steps": 250}, '
            '"run": {"eval_seed": %d, "uavs": 4}}' % eval_seed
        )


def test_claim_9_pairs_the_improved_learner_across_folders(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "improved_sweep")
    # U = 4 and U = 6, trials 0 and 1. oracle-transit EE 10 / 20 in u04/ (with ddqn 9 / 16);
    # u04/improved/ has ddqn-improved 9.8 / 19 on the same evaluation seed: per trial 0.98,
    # 0.95, mean 96.5 %, half-width t(1) s / sqrt(2) = 12.706 * 0.021213 / 1.41421 = 0.1906
    # (19.1 points). U = 6: oracle-transit 10 / 10, ddqn-improved 9 / 9.2 -> 0.90, 0.92:
    # mean 91.0 % < 95 %. Graded paired, ratio - 0.95 per trial: U = 4 differences 0.03, 0
    # (t = 0.015 / 0.015 = 1, p = 2 P(T_1 > 1) = 1 - 2 atan(1) / pi = 0.5); U = 6 -0.05,
    # -0.03 (t = -0.04 / 0.01 = -4, p = 1 - 2 atan(4) / pi = 0.156). Holm over the two U:
    # 2 x 0.156 = 0.312 and max(0.312, 0.5) = 0.5: neither significant, so both are tied
    # (two trials cannot tell 91 % from 95 %), and so is the claim.

    def rows(u: int, pairs: list[tuple[str, list[float]]]) -> list[str]:
        out = []
        for s, ee in pairs:
            out += ["%d,%s,%d,10,1,1,%g,%g,1,1" % (e, s, u, v, v) for e, v in enumerate(ee)]
        return out + ["%d,min-radius,%d,10,1,1,1,1,1,1" % (e, u) for e in range(2)]

    _write_job(
        os.path.join(root, "u04"), 77, rows(4, [("ddqn", [9, 16]), ("oracle-transit", [10, 20])])
    )
    _write_job(os.path.join(root, "u04", "improved"), 77, rows(4, [("ddqn-improved", [9.8, 19])]))
    _write_job(
        os.path.join(root, "u06"), 78, rows(6, [("ddqn", [8, 8]), ("oracle-transit", [10, 10])])
    )
    _write_job(os.path.join(root, "u06", "improved"), 78, rows(6, [("ddqn-improved", [9, 9.2])]))
    # Another evaluation seed's trials are not the oracle's: this folder must not be paired
    # (its ratio would be 5 / 10 = 50 %, pulling U = 4 down).
    _write_job(os.path.join(root, "u04", "other"), 79, rows(4, [("ddqn-other", [5, 5])]))
    rc, out, err = run_plot(root, "--report")
    assert rc == 0, err
    c = claims_table(read_report(root))
    assert c["9"][1] == (
        "U = 4: 96.5 % ± 19.1 tied; U = 6: 91.0 % ± 12.7 tied; tied at U = 4, 6 "
        "(one trained policy; CI over trials)"
    )
    assert c["9"][3] == "tied"
    assert "oracle-transit (the best static orbits found" in c["9"][0]
    # Claim 8 stays the paper's ddqn: 9 / 10, 16 / 20 -> 85 % at U = 4.
    assert "U = 4: 85.0 %" in c["8"][1]
    assert "ddqn-other" not in " ".join(c["9"])
    # ddqn-other is a learner too: it enters the learner claims in its own rows, and claim 8
    # (its share of the oracles) finds no oracle rows on its evaluation seed's trials.
    text = read_report(root)
    assert "| 1 (ddqn-other) | ddqn-other has the best normalised EE" in text
    row8 = [line for line in text.splitlines() if line.startswith("| 8 (ddqn-other) |")]
    assert len(row8) == 1 and "ratio of the sweep's mean normalised EEs" in row8[0]


# -- train folder only -------------------------------------------------------------------
def test_train_folder(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "one", "train10")
    rc, out, err = run_plot(root, "--report")
    assert rc == 0, err
    assert_figures(os.path.join(root, "figures"), ["fig3_training"])
    for name in ["fig2_orbits", "fig4_ee"]:
        assert not os.path.exists(os.path.join(root, "figures", name + ".png"))
    assert "warning: fig2_orbits skipped" in err
    assert "warning: fig4_ee, fig5_throughput, fig6_energy skipped" in err
    c = claims_table(read_report(root))
    ep, n, w = overtake_by_hand(os.path.join(root, "training.csv"))
    assert (n, w) == (500, 50)
    # Designed to cross at about episode 100 (logistic learning curve).
    assert ep is not None and 60 <= ep <= 110, ep
    assert c["7"][1] == claim7_text(os.path.join(root, "training.csv"), "U = 10")
    assert "from episode %d of 500 (U = 10, rolling window 50 episodes)" % ep in c["7"][1]
    assert c["7"][3] == "yes"
    for k in ("1", "2", "3", "4a", "4b", "5", "6"):
        assert c[k][3] == "n/a", k


# -- evaluation folder without steps.csv / training.csv -----------------------------------
def test_eval_folder(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "one", "eval06")
    out_dir = os.path.join(fake_runs, "eval06_figs")
    rc, out, err = run_plot(root, "--out", out_dir)
    assert rc == 0, err
    assert_figures(out_dir, ["fig4_ee", "fig5_throughput", "fig6_energy"])
    assert "warning: fig2_orbits skipped" in err
    assert "warning: fig3_training skipped" in err
    assert not os.path.exists(os.path.join(root, "figures"))
    assert not os.path.exists(os.path.join(root, "report.md"))


# -- sweep with seed subfolders ------------------------------------------------------------
def test_multi_seed_sweep(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "two", "sweep")
    rc, out, err = run_plot(root, "--report")
    assert rc == 0, err
    assert_figures(os.path.join(root, "figures"), FIGURES)
    c = claims_table(read_report(root))
    assert "U = 6, mean of 2 seeds" in c["7"][1]
    assert c["2"][1].startswith("max +70.0 % ± ") and c["2"][1].endswith(" at U = 2")
    # Claim 1 over the 2 training seeds: each seed's mean difference over its 40 trials
    # (exactly -0.05 against energy-saving at U = 2 in both, by design), tested over the two.
    # No spread: significant, "no" at U = 2; neither seed ranks the other way.
    assert "U = 2: vs energy-saving -0.050 ± 0.000 no" in c["1"][1]
    assert c["1"][1].endswith("no ranking flip for any seed (over 2 training seeds; CI over seeds)")
    assert c["1"][3] == "partly"
    # Claim 3 over the per-seed means (the same 70 and 56 % in both seeds): 14.0 ± 0.0.
    assert "drop 14.0 ± 0.0 points" in c["3"][1] and "over per-seed means" in c["3"][1]
    assert c["3"][3] == "yes"


# -- fig2 fallback when steps.csv has no ddqn rows ------------------------------------------
def test_orbits_fallback_strategy(fake_runs: str, sweep: tuple[str, Result]) -> None:
    root = os.path.join(fake_runs, "nodqn")
    os.makedirs(root, exist_ok=True)
    src = os.path.join(sweep[0], "u06", "steps.csv")
    with open(src) as f, open(os.path.join(root, "steps.csv"), "w") as g:
        for i, line in enumerate(f):
            if i == 0 or ",min-radius," in line:
                g.write(line)
    rc, out, err = run_plot(root)
    assert rc == 0, err
    assert_figures(os.path.join(root, "figures"), ["fig2_orbits"])
    assert "showing strategy 'min-radius'" in err


# -- fig7: transit --------------------------------------------------------------------------
def test_transit_means_by_hand(tmp_path) -> None:
    """load_transit averages radius and height over UAVs and episodes at each t; the hovering
    quadcopter is left out."""
    from fwuav.report.flights import load_transit
    from fwuav.report.layout import Layout

    rows = [  # episode, strategy, t, uav, radius, height
        (0, "ddqn", 1, 0, 50, 100),
        (0, "ddqn", 1, 1, 50, 100),
        (0, "ddqn", 2, 0, 60, 100),
        (0, "ddqn", 2, 1, 50, 95),
        (1, "ddqn", 1, 0, 50, 100),
        (1, "ddqn", 1, 1, 50, 100),
        (1, "ddqn", 2, 0, 60, 105),
        (1, "ddqn", 2, 1, 70, 100),
        (0, "hover", 1, 0, 0, 100),
        (0, "min-radius", 1, 0, 50, 100),
    ]
    header = "episode,strategy,t,uav,x_m,y_m,radius_m,height_m,speed_mps,action"
    (tmp_path / "steps.csv").write_text(
        header + "\n" + "".join("%d,%s,%d,%d,0,0,%g,%g,20,0\n" % r for r in rows)
    )
    tr = load_transit(Layout(str(tmp_path)))
    assert tr is not None and tr.strategies == ["ddqn", "min-radius"] and tr.episodes == 2
    t, radius, height = tr.series["ddqn"]
    assert t.tolist() == [1, 2]
    # t = 2: radius (60 + 50 + 60 + 70) / 4 = 60, height (100 + 95 + 105 + 100) / 4 = 100.
    assert radius.tolist() == [50.0, 60.0] and height.tolist() == [100.0, 100.0]
    no_learner = tmp_path / "no_learner"
    no_learner.mkdir()
    (no_learner / "steps.csv").write_text(header + "\n0,min-radius,1,0,0,0,50,100,20,0\n")
    assert load_transit(Layout(str(no_learner))) is None
    # A sweep's learners log into their own folders of one U; the figure takes them all.
    sweep = tmp_path / "sweep"
    (sweep / "u06" / "ddqn-improved").mkdir(parents=True)
    (sweep / "u06" / "steps.csv").write_text(
        header + "\n0,ddqn,1,0,0,0,50,100,20,0\n0,min-radius,1,0,0,0,50,100,20,0\n"
    )
    (sweep / "u06" / "ddqn-improved" / "steps.csv").write_text(
        header + "\n0,ddqn-improved,1,0,0,0,60,95,20,1\n"
    )
    tr = load_transit(Layout(str(sweep)))
    assert tr is not None and tr.uavs == 6
    assert tr.strategies == ["ddqn", "ddqn-improved", "min-radius"]
    assert tr.series["ddqn-improved"][1].tolist() == [60.0]


# -- bad input -------------------------------------------------------------------------------
def test_empty_dir_exits_2(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "empty")
    os.makedirs(root, exist_ok=True)
    rc, out, err = run_plot(root)
    assert rc == 2
    assert len(err.strip().splitlines()) == 1, err
    assert root in err
    assert not os.path.exists(os.path.join(root, "figures"))


def test_missing_dir_exits_2(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "does-not-exist")
    rc, out, err = run_plot(root)
    assert rc == 2
    assert root in err


def test_malformed_csv_exits_2(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "bad")
    os.makedirs(root, exist_ok=True)
    with open(os.path.join(root, "training.csv"), "w") as f:
        f.write("episode,strategy,foo\n1,ddqn,2\n")
    rc, out, err = run_plot(root)
    assert rc == 2
    assert len(err.strip().splitlines()) == 1, err
    assert os.path.join(root, "training.csv") in err
    assert "missing column 'norm_ee'" in err


def test_short_row_exits_2_before_any_figure(fake_runs: str, sweep: tuple[str, Result]) -> None:
    # A good steps.csv (Fig. 2 could be drawn) but a truncated sweep.csv: everything is read
    # before anything is written, so no figures/ folder appears.
    root = os.path.join(fake_runs, "short_row")
    os.makedirs(root, exist_ok=True)
    with (
        open(os.path.join(sweep[0], "u06", "steps.csv")) as f,
        open(os.path.join(root, "steps.csv"), "w") as g,
    ):
        g.write(f.read())
    with open(os.path.join(sweep[0], "sweep.csv")) as f:
        lines = f.read().splitlines()
    with open(os.path.join(root, "sweep.csv"), "w") as f:
        f.write("\n".join(lines[:2] + ["2,ddqn"]) + "\n")
    rc, out, err = run_plot(root, "--report")
    assert rc == 2 and out == ""
    assert err == "fwuav plot: error: %s:3: expected 9 fields, got 2\n" % os.path.join(
        root, "sweep.csv"
    )
    assert not os.path.exists(os.path.join(root, "figures"))
    assert not os.path.exists(os.path.join(root, "report.md"))


def test_non_numeric_column_exits_2(fake_runs: str) -> None:
    root = os.path.join(fake_runs, "text_column")
    os.makedirs(root, exist_ok=True)
    with open(os.path.join(root, "training.csv"), "w") as f:
        f.write("episode,strategy,norm_ee\n1,ddqn,high\n2,ddqn,low\n")
    rc, out, err = run_plot(root)
    assert rc == 2
    assert err == "fwuav plot: error: %s: column 'norm_ee' is not numeric\n" % os.path.join(
        root, "training.csv"
    )


def test_unknown_strategies_get_distinct_styles(monkeypatch: pytest.MonkeyPatch) -> None:
    # Names beyond STRATEGY_ORDER get the extra colours in sorted order, whatever order
    # they are styled in ("alpha" first, then "beta"). A fresh process's state: no name seen
    # or styled yet (other tests in this one have drawn learners of their own).
    from fwuav import strategies
    from fwuav.report import figures
    from fwuav.strategies import order_strategies

    monkeypatch.setattr(strategies, "_seen", set())
    monkeypatch.setattr(figures, "_EXTRA_INDEX", {})
    monkeypatch.setattr(figures, "STYLE", {k: figures.STYLE[k] for k in figures._BUILTIN_STYLES})

    order_strategies(["ddqn", "zeta-test", "beta-test", "alpha-test"])
    b, a = figures.style_for("beta-test"), figures.style_for("alpha-test")
    assert (a["color"], a["marker"]) == ("#8c564b", "X")  # ("#e08a00", "P") is ddqn-improved's
    assert (b["color"], b["marker"]) == ("#17becf", "h")
    assert figures.style_for("zeta-test")["color"] == "#bcbd22"
    assert figures.style_for("ddqn")["label"] == "DDQN (ours)"
    # Twelve learners seen later (a MARL comparison's size) take k = 3..14 in sorted order:
    # no two of the fifteen look alike, and the three above keep theirs. k = 3: colour 3,
    # marker 3, solid; k = 5: colour 0 again, marker 5, dashed.
    names = ["learner-%02d" % k for k in range(12)]
    order_strategies(names)
    styles = [figures.style_for(n) for n in ["alpha-test", "beta-test", "zeta-test"] + names]
    assert len({(st["color"], st["marker"]) for st in styles}) == 15
    assert (styles[0]["color"], styles[2]["color"]) == ("#8c564b", "#bcbd22")
    assert (styles[3]["color"], styles[3]["marker"], styles[3]["ls"]) == ("#e377c2", "<", "-")
    assert (styles[5]["color"], styles[5]["marker"], styles[5]["ls"]) == (
        "#8c564b",
        "d",
        (0, (4, 1)),
    )


def test_flatten_names_the_items_of_a_list_of_objects() -> None:
    from fwuav.report.layout import flatten

    cfg = {
        "sweep": {
            "uavs": [2, 4],
            "learners": [
                {"name": "ddqn", "ddqn": {"reward": "a"}},
                {"spec": "x", "ddqn": {"n_step": 3}},
            ],
        }
    }
    assert flatten(cfg) == [
        ("sweep.uavs", [2, 4]),
        ("sweep.learners[ddqn].name", "ddqn"),
        ("sweep.learners[ddqn].ddqn.reward", "a"),
        ("sweep.learners[1].spec", "x"),
        ("sweep.learners[1].ddqn.n_step", 3),
    ]


def test_training_curves_of_a_second_learner_are_not_a_second_seed(tmp_path) -> None:
    from fwuav.report.layout import Layout
    from fwuav.report.training import load_training

    header = (
        "episode,epsilon,strategy,ee_bits_per_j,throughput_bits,energy_j,norm_ee,"
        "norm_throughput,norm_energy\n"
    )

    def write(folder: str, learner: str, learned: list[float]) -> None:
        os.makedirs(folder, exist_ok=True)
        rows = []
        for e, v in enumerate(learned):
            rows += [
                "%d,0.5,%s,1,1,1,%g,1,1" % (e, learner, v),
                "%d,0.5,min-radius,1,1,1,1,1,1" % e,
                "%d,0.5,energy-saving,1,1,1,1.5,1,1" % e,
            ]
        with open(os.path.join(folder, "training.csv"), "w") as f:
            f.write(header + "\n".join(rows) + "\n")

    root = str(tmp_path)
    write(os.path.join(root, "u10"), "ddqn", [1.2, 1.4, 1.6, 1.6])
    write(os.path.join(root, "u10", "ddqn-improved"), "ddqn-improved", [1.6, 1.7, 1.7, 1.8])
    tr = load_training(Layout(root))
    assert tr is not None and tr.seeds == 1
    # Each learner's own curve (not averaged with the other's), the heuristics once.
    assert tr.series["ddqn"].tolist() == [1.2, 1.4, 1.6, 1.6]
    assert tr.series["ddqn-improved"].tolist() == [1.6, 1.7, 1.7, 1.8]
    assert tr.series["energy-saving"].tolist() == [1.5] * 4
    # Claim 7 compares the paper's ddqn with the heuristics only, not with another learner.
    assert tr.heuristics() == ["min-radius", "energy-saving"]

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
    ahead = [dd[i] > max(h[i] for h in heur) for i in range(n)]
    if not ahead[-1]:
        return None, n, w
    k = n - 1
    while k > 0 and ahead[k - 1]:
        k -= 1
    return eps[k], n, w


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
    c = claims_table(read_report(root))
    # (1) energy-saving 1.75 > ddqn 1.70 at U = 2.
    assert "best at 2 of 3 U" in c["1"][1]
    assert "not at U = 2 (energy-saving 1.750 vs 1.700)" in c["1"][1]
    assert c["1"][3] == "no"
    # (2) gains 70, 62, 56 % -> max +70 % at U = 2.
    assert "max +70.0 % at U = 2" in c["2"][1]
    assert c["2"][3] == "yes"
    # (3) 70 - 56 = 14 points.
    assert "drop 14.0 points" in c["3"][1]
    assert c["3"][3] == "yes"
    # (4a) energies 0.58, 0.60, 0.62 -> -40 %; (4b) 0.98, 0.975, 0.97 -> -2.5 %.
    assert "= -40.0 %" in c["4a"][1]
    assert c["4a"][3] == "yes"
    assert "= -2.5 %" in c["4b"][1]
    assert c["4b"][3] == "yes"
    # (5) hover 0.26..0.27; worst ratio 0.26 / 0.93 (energy-saving at U = 6) = 0.28.
    assert "hover EE 0.260..0.270" in c["5"][1]
    assert "at most 0.28 x" in c["5"][1]
    assert c["5"][3] == "yes"
    # (6) energy-saving 1.75 at U = 2 (beats), 0.93 at U = 6 (does not).
    assert "EE 1.750 at U = 2, 0.930 at U = 6" in c["6"][1]
    assert c["6"][3] == "yes"
    # (7) from u06/training.csv (nearest to U = 10).
    ep, n, w = overtake_by_hand(os.path.join(root, "u06", "training.csv"))
    assert ep is not None
    assert "from episode %d of %d (U = 6, rolling window %d)" % (ep, n, w) in c["7"][1]
    assert c["7"][3] == ("yes" if ep <= 150 else "no")
    assert "8" not in c  # no oracle in the data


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
    assert "reachable oracle" in c["8"][0]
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
    # mean 91.0 % < 95 %, so the claim fails at U = 6 only.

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
    assert c["9"][1] == "U = 4: 96.5 % ± 19.1; U = 6: 91.0 % ± 12.7; below at U = 6"
    assert c["9"][3] == "no"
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
    assert "from episode %d of 500 (U = 10, rolling window 50)" % ep in c["7"][1]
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
    assert "max +70.0 % at U = 2" in c["2"][1]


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


def test_unknown_strategies_get_distinct_styles() -> None:
    # Names beyond STRATEGY_ORDER get the extra colours in sorted order, whatever order
    # they are styled in ("alpha" first, then "beta").
    from fwuav.report import figures
    from fwuav.strategies import order_strategies

    order_strategies(["ddqn", "zeta-test", "beta-test", "alpha-test"])
    b, a = figures.style_for("beta-test"), figures.style_for("alpha-test")
    assert (a["color"], a["marker"]) == ("#8c564b", "X")  # ("#e08a00", "P") is ddqn-improved's
    assert (b["color"], b["marker"]) == ("#17becf", "h")
    assert figures.style_for("zeta-test")["color"] == "#bcbd22"
    assert figures.style_for("ddqn")["label"] == "DDQN (ours)"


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

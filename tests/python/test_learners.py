"""Python learners in the report: fwuav.TrainingLog writes training.csv as `fwuav train` does
(byte for byte) and Fig. 3 draws it; `fwuav report` on a sweep plus a Python learner's
fwuav.evaluate folder draws the learner in Figs. 3-6, the sweep table and its own claims rows;
rows on trials other than the sweep's are refused (exit 2, one line naming the file, the
strategy and the trial)."""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fwuav
from conftest import FAKE_RUNS, read_csv, run_plot
from fwuav.stats import mean_ci95, student_t975
from fwuav.strategies import is_learner, learners, order_strategies

FLEETS = (2, 4, 6)  # make_fake_runs' fleet sizes
EVAL_EPISODES, EVAL_SEED, STEPS = 5, 31, 20


@pytest.fixture(autouse=True)
def private_styles(monkeypatch) -> None:
    """The strategy names seen and the styles given in this module's tests stay here (the
    figures colour unknown names by their rank among all names seen in the process)."""
    from fwuav import strategies
    from fwuav.report import figures

    monkeypatch.setattr(strategies, "_seen", set(strategies._seen))
    monkeypatch.setattr(figures, "STYLE", dict(figures.STYLE))


class Widen:
    """A stand-in Python learner: widens its orbit to r >= 0.3 r_max, then descends to
    h <= 0.2 h_max, then keeps it (observation entries t0.own.radius, t0.own.height)."""

    def act(self, agent: str, observation: np.ndarray) -> int:
        if observation[0] < 0.3:
            return 1
        return 4 if observation[1] > 0.2 else 0


def fly_totals(env, seed: int, episode: int, policy: Widen) -> tuple[float, float]:
    """(throughput, energy) of one episode flown by `policy`, summed from the infos."""
    obs, infos = env.reset(seed=seed, options={"episode": episode})
    bits = sum(i["throughput_bits"] for i in infos.values())
    joules = sum(i["energy_j"] for i in infos.values())
    while env.agents:
        obs, _, _, _, infos = env.step({a: policy.act(a, obs[a]) for a in env.agents})
        bits += sum(i["throughput_bits"] for i in infos.values())
        joules += sum(i["energy_j"] for i in infos.values())
    return bits, joules


def test_training_log_writes_the_cli_schema_byte_for_byte(cli, tmp_path: Path) -> None:
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    cli(
        "train",
        "--uavs",
        "2",
        "--episodes",
        "3",
        "--steps",
        "12",
        "--seed",
        "5",
        "--set",
        "ddqn.batch_size=8",
        "--set",
        "ddqn.warmup_transitions=8",
        "--out",
        str(cli_dir),
        "--threads",
        "1",
    )
    log = fwuav.TrainingLog(py_dir, "ddqn", uavs=2, seed=5, steps=12)
    for row in read_csv(cli_dir / "training.csv"):
        if row["strategy"] == "ddqn":  # the learner's totals and epsilon, as the CLI had them
            rows = log.add(
                int(row["episode"]),
                float(row["throughput_bits"]),
                float(row["energy_j"]),
                epsilon=float(row["epsilon"]),
            )
            assert [r["strategy"] for r in rows] == [
                "ddqn",
                "min-radius",
                "hover",
                "random-walk",
                "energy-saving",
            ]
    # The heuristics flown by the log on the same trials, normalised alike: the same bytes.
    assert (py_dir / "training.csv").read_text() == (cli_dir / "training.csv").read_text()
    cfg = json.loads((py_dir / "config.json").read_text())
    assert cfg["command"] == "train" and cfg["seed"] == 5 and cfg["run"]["uavs"] == 2
    with pytest.raises(FileExistsError, match="training.csv"):
        fwuav.TrainingLog(py_dir, "ddqn", uavs=2, seed=5, steps=12)
    with pytest.raises(ValueError, match="heuristic or oracle"):
        fwuav.TrainingLog(tmp_path / "x", "hover", uavs=2, seed=5)
    with pytest.raises(ValueError, match="energy > 0"):
        fwuav.TrainingLog(tmp_path / "y", "ppo", uavs=2, seed=5, steps=12).add(0, 1.0, 0.0)


def test_training_log_is_read_and_drawn(tmp_path: Path, monkeypatch) -> None:
    from fwuav.report import figures
    from fwuav.report.layout import Layout
    from fwuav.report.training import load_training

    policy = Widen()
    env = fwuav.parallel_env(uavs=3, steps=STEPS)
    log = fwuav.TrainingLog(tmp_path, "ppo", uavs=3, seed=8, steps=STEPS)
    expected = []
    for k in range(6):
        bits, joules = fly_totals(env, 8, k, policy)
        expected.append(log.add(k, bits, joules, epsilon=1.0 - 0.1 * k)[0]["norm_ee"])
    tr = load_training(Layout(str(tmp_path)))
    assert tr is not None and tr.uavs == 3  # from the log's config.json
    assert tr.episodes.tolist() == list(range(6))
    assert tr.learners() == ["ppo"]
    assert tr.series["ppo"].tolist() == expected
    assert tr.heuristics() == ["min-radius", "hover", "random-walk", "energy-saving"]
    assert tr.series["min-radius"].tolist() == [1.0] * 6
    drawn = {}

    def capture(fig, outdir, name):
        drawn[name] = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        return [name]

    monkeypatch.setattr(figures, "save", capture)
    figures.setup_matplotlib()
    figures.fig_training(tr, str(tmp_path))
    assert "ppo" in drawn["fig3_training"] and "ppo (per episode)" in drawn["fig3_training"]


def test_strategy_kinds() -> None:
    for s in ("ddqn", "ddqn-improved", "ppo", "independent-dqn"):
        assert is_learner(s)
    for s in ("min-radius", "hover", "random-walk", "energy-saving", "oracle", "oracle-transit"):
        assert not is_learner(s)
    names = ["oracle", "hover", "ppo", "min-radius", "ddqn", "a2c", "ddqn-improved"]
    assert order_strategies(names) == [
        "ddqn",
        "ddqn-improved",
        "a2c",
        "ppo",
        "min-radius",
        "hover",
        "oracle",
    ]
    assert learners(names) == ["ddqn", "ddqn-improved", "a2c", "ppo"]


def claims_rows(text: str) -> dict[str, tuple[str, ...]]:
    """{'1': cells, '1 (ppo)': cells, ...} of the claims-check table."""
    sec = text.split("## Claims check", 1)[1]
    rows = {}
    for line in sec.splitlines():
        if line.startswith("| ") and not line.startswith("| # ") and not line.startswith("|---"):
            cells = tuple(c.strip() for c in line.strip("|").split(" | "))
            rows[cells[0]] = cells[1:]
    return rows


@pytest.fixture(scope="module")
def learner_sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """make_fake_runs' sweep on the trials a Python learner ("ppo") was evaluated on by
    fwuav.evaluate (in uNN/ppo/), with its TrainingLog in u06/ppo/ (U = 6: nearest to 10)."""
    root = tmp_path_factory.mktemp("learner_sweep")
    staged = root / "staged"
    trials = {}
    for u in FLEETS:
        rows = fwuav.evaluate(
            Widen(),
            uavs=u,
            episodes=EVAL_EPISODES,
            seed=EVAL_SEED,
            steps=STEPS,
            name="ppo",
            out=staged / ("u%02d" % u),
        )
        trials[u] = [[r["episode"], r["users"]] for r in rows]
    (root / "trials.json").write_text(json.dumps(trials))
    subprocess.run(
        [sys.executable, FAKE_RUNS, str(root / "fake"), "--trials", str(root / "trials.json")],
        check=True,
    )
    sweep = root / "fake" / "sweep"
    for u in FLEETS:
        shutil.move(str(staged / ("u%02d" % u)), str(sweep / ("u%02d" % u) / "ppo"))
    log = fwuav.TrainingLog(sweep / "u06" / "ppo" / "train", "ppo", uavs=6, seed=3, steps=STEPS)
    env = fwuav.parallel_env(uavs=6, steps=STEPS)
    for k in range(1, 201):  # the fake training curves' episodes, 1..200
        if k % 25 == 1:  # a few of them, the others nan
            log.add(k, *fly_totals(env, 3, k, Widen()))
    return sweep


def test_report_draws_a_python_learner_beside_the_sweep(learner_sweep: Path) -> None:
    root = str(learner_sweep)
    rc, out, err = run_plot(root, "--report")
    assert rc == 0, err
    for name in ("fig3_training", "fig4_ee", "fig5_throughput", "fig6_energy"):
        assert os.path.isfile(os.path.join(root, "figures", name + ".png"))
    text = open(os.path.join(root, "report.md")).read()
    # The sweep table: a ppo column, mean ± CI of its own episodes.csv per U.
    means, cis, ppo_ee = {}, {}, {}
    for metric in ("norm_ee", "norm_throughput", "norm_energy"):
        section = text.split("**Normalised %s**" % metric[5:].replace("ee", "EE"), 1)[1]
        header = section.split("\n\n", 2)[1].splitlines()[0]
        columns = [c.strip() for c in header.strip("|").split("|")]
        assert columns[1:3] == ["ddqn", "ppo"], columns
        for u in FLEETS:
            rows = read_csv(learner_sweep / ("u%02d" % u) / "ppo" / "episodes.csv")
            values = [float(r[metric]) for r in rows]
            m, ci, n = mean_ci95(values)
            assert n == EVAL_EPISODES
            line = next(x for x in section.splitlines() if x.startswith("| %d | " % u))
            assert line.split(" | ")[2] == "%.3f ± %.3f" % (m, ci), (metric, u, line)
            means[(metric, u)] = m
            cis[(metric, u)] = ci
            if metric == "norm_ee":
                ppo_ee[u] = values
    assert "ppo aggregated from `u02/ppo/episodes.csv`, `u04/ppo/episodes.csv`, " in text
    # Its claims rows, by hand from those means.
    c = claims_rows(text)
    gains = {u: 100.0 * (means[("norm_ee", u)] - 1.0) for u in FLEETS}
    best_u = max(FLEETS, key=lambda u: gains[u])
    assert c["2 (ppo)"][0] == "ppo EE gain over min-radius up to ~+70 %"
    assert c["2 (ppo)"][1] == "max %+.1f %% ± %.1f at U = %d" % (
        gains[best_u],
        100.0 * cis[("norm_ee", best_u)],
        best_u,
    )
    # Claim 3: the drop of the gain from U = 2 to U = 6 with its Welch CI over ppo's 5 + 5
    # trials (x 100; one trained policy): s^2 / n per side, the Welch-Satterthwaite dof
    # truncated, the t table; yes if the CI meets [5, 15], no above, exceeds below.
    drop = gains[2] - gains[6]
    var = [np.var(100.0 * np.array(ppo_ee[u]), ddof=1) / EVAL_EPISODES for u in (2, 6)]
    dof = sum(var) ** 2 / sum(v**2 / (EVAL_EPISODES - 1) for v in var)
    half = student_t975(max(1, int(dof))) * np.sqrt(sum(var))
    assert c["3 (ppo)"][1].endswith(
        "drop %.1f ± %.1f points (Welch 95 %% CI %.1f..%.1f, one trained policy; CI over "
        "trials)" % (drop, half, drop - half, drop + half)
    )
    lo, hi = drop - half, drop + half
    assert c["3 (ppo)"][3] == ("no" if lo > 15 else "exceeds" if hi < 5 else "yes")
    energy = np.mean([100.0 * (means[("norm_energy", u)] - 1.0) for u in FLEETS])
    assert c["4a (ppo)"][1].startswith("mean norm energy - 1 = %+.1f %%" % energy)
    assert c["1 (ppo)"][0] == "ppo has the best normalised EE of all strategies at every U"
    # Claim 1 pairs by trial_key: the fake sweep's config.json is not the world fwuav.evaluate
    # wrote into ppo's, so no ppo row pairs with a heuristic's here (the real sweep below
    # pairs them).
    assert c["1 (ppo)"][1:] == (
        "n/a (no trial of ppo paired with a heuristic)",
        c["1"][2].replace("DDQN", "ppo"),
        "n/a",
    )
    # Claim 7 from its training log: one episode in 25 logged, so the rolling windows (20
    # episodes) at the end of training hold none of its episodes: it never stays ahead.
    assert c["7 (ppo)"][0] == "ppo overtakes all heuristics after ~100 training episodes"
    assert c["7 (ppo)"][1].startswith(
        "never stays ahead (U = 6, 200 episodes, rolling window 20 episodes); "
    )
    tail = c["7 (ppo)"][1].split("; ", 1)[1]
    assert tail == "never ahead" or re.fullmatch(
        r"first ahead at episode \d+; ahead in \d+ % of the episodes from then on", tail
    ), tail
    assert c["7 (ppo)"][2:] == ("overtaking episode <= 150", "no")
    # The paper's claims stay about ddqn (ppo is not one of its rivals), as without ppo:
    # energy-saving's 1.75 against ddqn's 1.70 at U = 2, a paired difference of -0.050 over
    # the 5 trials.
    assert "U = 2: vs energy-saving -0.050 ± " in c["1"][1] and "ppo" not in c["1"][1]
    assert "max +70.0 % ± " in c["2"][1] and c["2"][1].endswith(" at U = 2")
    assert "8 (ppo)" not in c  # no oracle in the data
    assert (
        "Learners (every strategy that is neither a heuristic nor an oracle): `ddqn` enters "
        "claims 1–4b and 7 (the paper's DDQN); `ppo` enters claims 1–4b and 7 "
        '(its rows "N (ppo)").'
    ) in text
    assert "`u06/ppo/train/training.csv`" in text.split("Fig. 3 -", 1)[1].split("\n", 1)[0]


def test_figures_show_the_python_learner(learner_sweep: Path, monkeypatch) -> None:
    from fwuav.report import figures
    from fwuav.report.layout import Layout
    from fwuav.report.sweep import load_sweep
    from fwuav.report.training import load_training

    layout = Layout(str(learner_sweep))
    stats = load_sweep(layout)
    assert stats.learners() == ["ddqn", "ppo"] and stats.fleets() == list(FLEETS)
    tr = load_training(layout)
    assert tr is not None and tr.learners() == ["ddqn", "ppo"]
    log = read_csv(learner_sweep / "u06" / "ppo" / "train" / "training.csv")
    ppo = {int(r["episode"]): float(r["norm_ee"]) for r in log if r["strategy"] == "ppo"}
    assert len(ppo) == 8
    for e, v in ppo.items():
        assert tr.series["ppo"][tr.episodes.tolist().index(e)] == v
    legends = {}

    def capture(fig, outdir, name):
        legends[name] = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        return [name]

    monkeypatch.setattr(figures, "save", capture)
    figures.setup_matplotlib()
    figures.fig_training(tr, "unused")
    for metric, name in (("norm_ee", "a"), ("norm_throughput", "b"), ("norm_energy", "c")):
        figures.fig_sweep(stats, metric, "unused", name)
    for name in ("fig3_training", "a", "b", "c"):
        assert "ppo" in legends[name] and "DDQN (ours)" in legends[name], (name, legends[name])


def _copy_sweep(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("figures", "report.md"))
    return dst


def _rewrite(path: Path, edit) -> None:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    rows = [rows[0]] + [r for r in (edit(r) for r in rows[1:]) if r is not None]
    with open(path, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


def test_report_refuses_rows_on_other_trials(learner_sweep: Path, tmp_path: Path) -> None:
    first = read_csv(learner_sweep / "u04" / "ppo" / "episodes.csv")[1]
    # A row whose trial is not the sweep's: users = 999.
    root = _copy_sweep(learner_sweep, tmp_path / "users999")
    bad = root / "u04" / "ppo" / "episodes.csv"
    _rewrite(bad, lambda r: r[:3] + ["999"] + r[4:] if r[0] == first["episode"] else r)
    rc, out, err = run_plot(str(root), "--report")
    assert rc == 2 and out == ""
    assert err == (
        "fwuav plot: error: %s: strategy 'ppo', trial (episode %s, users 999) at U = 4 is "
        "not a trial of min-radius's at U = 4 (flown with another seed or configuration?)\n"
        % (bad, first["episode"])
    )
    assert not (root / "figures").exists() and not (root / "report.md").exists()
    # A trial the learner lacks.
    root = _copy_sweep(learner_sweep, tmp_path / "missing")
    bad = root / "u04" / "ppo" / "episodes.csv"
    _rewrite(bad, lambda r: None if r[0] == first["episode"] else r)
    rc, out, err = run_plot(str(root))
    assert rc == 2 and len(err.splitlines()) == 1
    assert err.startswith(
        "fwuav plot: error: %s: strategy 'ppo' has no row for trial (episode %s, users %s) "
        "at U = 4, which min-radius has (in %s)"
        % (bad, first["episode"], first["users"], root / "u04" / "episodes.csv")
    ), err
    # The oracles run on the first K trials only: fewer trials are theirs to have.
    root = _copy_sweep(learner_sweep, tmp_path / "oracle")
    oracle = [r for r in read_csv(root / "u04" / "episodes.csv") if r["strategy"] == "ddqn"][:2]
    with open(root / "u04" / "episodes.csv", "a") as f:
        for r in oracle:
            f.write(",".join([r["episode"], "oracle"] + list(r.values())[2:]) + "\n")
    rc, out, err = run_plot(str(root))
    assert rc == 0, err


def test_a_real_sweep_accepts_its_trials_and_refuses_another_seeds(cli, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep"
    cli(
        "sweep",
        "--uavs",
        "2,3",
        "--train-episodes",
        "2",
        "--eval-episodes",
        "3",
        "--seeds",
        "1",
        "--steps",
        "10",
        "--threads",
        "1",
        "--set",
        "ddqn.batch_size=8",
        "--set",
        "ddqn.warmup_transitions=8",
        "--out",
        str(sweep),
    )
    for u in (2, 3):
        job = json.loads((sweep / ("u%02d" % u) / "config.json").read_text())
        fwuav.evaluate(
            Widen(),
            uavs=u,
            episodes=3,
            seed=job["run"]["eval_seed"],
            steps=10,
            name="ppo",
            out=sweep / ("u%02d" % u) / "ppo",
        )
    rc, out, err = run_plot(str(sweep), "--report")
    assert rc == 0, err
    text = (sweep / "report.md").read_text()
    assert "| 1 (ppo) |" in text and "| U | ddqn | ppo | min-radius |" in text
    # ppo's rows pair with the sweep's heuristics on the evaluation seed's trials: claim 1 is
    # graded per U for it, over its 3 trials (one trained policy).
    row1 = next(x for x in text.splitlines() if x.startswith("| 1 (ppo) |"))
    assert "U = 2: vs " in row1 and "U = 3: vs " in row1, row1
    assert "(one trained policy; CI over trials)" in row1
    # The same learner evaluated on another seed's trials at U = 3: refused.
    job = json.loads((sweep / "u03" / "config.json").read_text())
    fwuav.evaluate(
        Widen(),
        uavs=3,
        episodes=3,
        seed=job["run"]["eval_seed"] + 1,
        steps=10,
        name="ppo",
        out=sweep / "u03" / "ppo",
    )
    rc, out, err = run_plot(str(sweep))
    assert rc == 2 and len(err.splitlines()) == 1
    assert "u03/ppo/episodes.csv: strategy 'ppo'" in err and "at U = 3" in err, err

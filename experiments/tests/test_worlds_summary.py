"""experiments/worlds_summary.py on a hand-made world folder (two seeds, two trials each): the
per-seed means and their CI over seeds, the paired ddqn − energy-saving verdict, the shares of
oracle-transit on the shared trials, the orbits, and bad input as one line with exit status 2."""

import json
import os
import shutil
import sys

import pytest
from exp_util import EXPERIMENTS, run_cmd
from test_doc_numbers import driver

WORLDS = os.path.join(EXPERIMENTS, "worlds_summary.py")
HEADER = "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
HEADER += "norm_throughput,norm_energy\n"


def write_episodes(folder: str, rows: list[tuple[int, str, float, float]], seed: int) -> None:
    """episodes.csv of (episode, strategy, ee_bits_per_j, norm_ee) rows at U = 2, and a
    config.json naming the evaluation seed (what trial_key pairs files on)."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "episodes.csv"), "w", encoding="utf-8") as f:
        f.write(HEADER)
        for e, s, ee, norm in rows:
            f.write("%d,%s,2,90,1,1,%r,%r,1,1\n" % (e, s, ee, norm))
    with open(os.path.join(folder, "config.json"), "w", encoding="utf-8") as f:
        json.dump({"seed": seed}, f)


@pytest.fixture(scope="module")
def world(tmp_path_factory: pytest.TempPathFactory) -> str:
    root = str(tmp_path_factory.mktemp("worlds"))
    w = os.path.join(root, "urban")
    # The sweep: each seed's own two trials (evaluation seeds 11 and 12); ddqn's normalised EE
    # per trial, energy-saving 1.2 and min-radius 1.0 on every trial.
    for k, ddqn in enumerate(((1.5, 1.7), (1.4, 1.6))):
        rows = []
        for e, value in enumerate(ddqn):
            rows += [(e, "ddqn", 1, value), (e, "energy-saving", 1, 1.2), (e, "min-radius", 1, 1.0)]
        write_episodes(os.path.join(w, "u02", "seed%d" % k), rows, 11 + k)
    # The shared trials (seed 2323): the reference run and each seed's ddqn.
    o = os.path.join(w, "oracle", "u02")
    write_episodes(
        os.path.join(o, "reference"),
        [
            (0, "oracle-transit", 100.0, 2.0),
            (0, "energy-saving", 80.0, 1.6),
            (1, "oracle-transit", 200.0, 2.0),
            (1, "energy-saving", 150.0, 1.5),
        ],
        2323,
    )
    write_episodes(
        os.path.join(o, "ddqn-seed0"), [(0, "ddqn", 90.0, 1.8), (1, "ddqn", 180.0, 1.8)], 2323
    )
    write_episodes(
        os.path.join(o, "ddqn-seed1"), [(0, "ddqn", 100.0, 2.0), (1, "ddqn", 180.0, 1.8)], 2323
    )
    return w


def test_world_table_ci_over_seeds_and_paired_verdict(world: str) -> None:
    ws = driver("worlds_summary")
    text = ws.world_section(world)
    # ddqn: seed means 1.6 and 1.5 -> 1.55; s = 0.070711, / sqrt(2) = 0.05, x t(1) 12.706 =
    # 0.635. energy-saving 1.2 on every trial: +- 0. ddqn - energy-saving per seed: 0.4, 0.3 ->
    # 0.35 +- 0.635: the CI covers 0, "tied".
    assert "| U | ddqn | min-radius | energy-saving | ddqn − energy-saving (paired) |" in text
    assert "| 2 | 1.550 ± 0.635 | 1.000 ± 0.000 | 1.200 ± 0.000 | 0.350 ± 0.635 (tied) |" in text


def test_oracle_shares(world: str) -> None:
    ws = driver("worlds_summary")
    text = ws.world_section(world)
    # ddqn / oracle-transit: seed 0 0.9, 0.9 -> 0.9; seed 1 1.0, 0.9 -> 0.95; mean 92.5 %,
    # s = 0.035355, / sqrt(2) = 0.025, x 12.706 = 0.3177 (31.8 points), CI over the seeds.
    # energy-saving: 0.8, 0.75 over the 2 trials: 77.5 %, the same s: 31.8 points.
    assert "| U | ddqn | energy-saving |" in text
    assert "| 2 | 92.5 ± 31.8 | 77.5 ± 31.8 |" in text


def test_orbits_csv(tmp_path) -> None:  # type: ignore[no-untyped-def]
    ws = driver("worlds_summary")
    d = tmp_path / "oracle" / "u06" / "ddqn-seed0"
    d.mkdir(parents=True)
    # T = 4: only t = 3, 4 count (t > T/2); UAV 0 at r = 100, 120, UAV 1 at 60, 80, all at
    # h = 150 but t = 4 of UAV 1 at 170: radius (100 + 120 + 60 + 80) / 4 = 90.0, height 155.0.
    rows = ["episode,strategy,t,uav,radius_m,height_m"]
    for t, r0, r1, h1 in ((1, 50, 50, 100), (2, 50, 50, 100), (3, 100, 60, 150), (4, 120, 80, 170)):
        rows += ["0,ddqn,%d,0,%d,150" % (t, r0) if t > 2 else "0,ddqn,%d,0,%d,100" % (t, r0)]
        rows += ["0,ddqn,%d,1,%d,%d" % (t, r1, h1)]
    (d / "steps.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    assert ws.orbits_csv(str(tmp_path)).splitlines() == [
        "file,strategy,episodes,radius_m,height_m",
        "ddqn-seed0,ddqn,1,90.0,155.0",
    ]


def test_bad_input_is_one_line(tmp_path) -> None:  # type: ignore[no-untyped-def]
    rc, out, err = run_cmd([sys.executable, WORLDS, str(tmp_path / "nope.md"), str(tmp_path)])
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and "nope.md: no such file" in err
    rc, out, err = run_cmd([sys.executable, WORLDS, "--orbits", str(tmp_path)])
    assert rc == 2 and out == "" and "no oracle/u06/*/steps.csv" in err


def test_an_unfinished_world_says_what_is_committed(world: str) -> None:
    # The fixture's world has 2 sweep jobs and 3 oracle-trial runs but no sweep.csv / report.md.
    ws = driver("worlds_summary")
    parts = ws.sections(os.path.dirname(world))
    assert parts["world-urban"].startswith(
        "In progress: 2 sweep jobs and 3 oracle-trial runs committed so far (of 24 and 28"
    )
    assert parts["world-paper"].startswith("Not yet run")
    assert parts["overview"] == "No world run yet."


def test_across_puts_the_paper_first(world: str, tmp_path) -> None:  # type: ignore[no-untyped-def]
    ws = driver("worlds_summary")
    for w in ("urban", "paper"):
        shutil.copytree(world, str(tmp_path / w))
    # The paper world's orbits: ddqn's two seeds at radius 100 and 120 m, both at 150 m: 110 m,
    # s = 14.142, / sqrt(2) = 10, x t(1) 12.706 = 127 m; heights 150 +- 0. urban has none.
    (tmp_path / "paper" / "orbits.csv").write_text(
        "file,strategy,episodes,radius_m,height_m\n"
        "ddqn-seed0,ddqn,10,100.0,150.0\nddqn-seed1,ddqn,10,120.0,150.0\n",
        encoding="utf-8",
    )
    lines = ws.across(str(tmp_path), ["urban", "paper"]).splitlines()
    rows = [line for line in lines if line.startswith(("| paper", "| urban"))]
    # Orbits first (paper, then urban), then the shares of oracle-transit (U = 2 only: 92.5 %
    # +- 31.8 as in test_oracle_shares; no ddqn-improved in the fixture).
    assert rows == [
        "| paper | 110 ± 127 | 150 ± 0 | – | – | – | – |",
        "| urban | – | – | – | – | – | – |",
        "| paper | 92.5 ± 31.8 | – |",
        "| urban | 92.5 ± 31.8 | – |",
    ]
    assert "| world | ddqn U = 2 | ddqn-improved U = 2 |" in lines


def test_job_hours_counts_a_resumed_jobs_lost_episodes(tmp_path) -> None:  # type: ignore[no-untyped-def]
    ws = driver("worlds_summary")
    p = tmp_path / "timing.json"
    # Resumed from episode 30: the 120 episodes it ran took 1800 s (15 s each), so the 30 lost
    # ones count 30 x 15 = 450 s; with 90 s of evaluation: (1800 + 450 + 90) / 3600 = 0.65 h.
    p.write_text(
        json.dumps(
            {
                "train_s": 1800.0,
                "train_s_per_episode": 15.0,
                "resumed_from_episode": 30,
                "eval_s": 90.0,
            }
        ),
        encoding="utf-8",
    )
    hours, cpu = ws.job_hours(str(p))
    assert abs(hours - 0.65) < 1e-12 and cpu == "?"  # no "cpu" key: named "?"
    p.write_text(json.dumps({"train_s": 1800.0}), encoding="utf-8")
    with pytest.raises(ws.InputError, match="timing.json: no train_s"):
        ws.job_hours(str(p))

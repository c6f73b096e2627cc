"""experiments/marl_summary.py on a hand-made run folder (U = 2, two evaluation trials, three
training seeds of ddqn and mappo, one of sb3-ppo): the seeds' means and their CI, the paired
difference to ddqn seed by seed, the shares of oracle-transit, the cost columns, "not yet run",
the status table, docs/results-marl.md against the committed data, and bad input as one line
with exit status 2."""

from __future__ import annotations

import json
import os
import shutil
import sys
from typing import Any

import pytest
from exp_util import EXPERIMENTS, REPO, run_cmd
from test_doc_numbers import driver

from fwuav.errors import InputError

SUMMARY = os.path.join(EXPERIMENTS, "marl_summary.py")
HEADER = "episode,strategy,uavs,users,throughput_bits,energy_j,ee_bits_per_j,norm_ee,"
HEADER += "norm_throughput,norm_energy\n"


def write_job(
    folder: str,
    rows: list[tuple[int, str, float, float]],
    seed: int,
    config: dict[str, Any] | None = None,
    timing: dict[str, Any] | None = None,
) -> None:
    """episodes.csv of (episode, strategy, ee_bits_per_j, norm_ee) rows at U = 2, config.json
    naming the trials' seed (what trial_key pairs files on), optionally timing.json."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "episodes.csv"), "w", encoding="utf-8") as f:
        f.write(HEADER)
        for e, s, ee, norm in rows:
            f.write("%d,%s,2,90,1,1,%r,%r,1,1\n" % (e, s, ee, norm))
    with open(os.path.join(folder, "config.json"), "w", encoding="utf-8") as f:
        json.dump(dict(config or {}, seed=seed), f)
    if timing is not None:
        with open(os.path.join(folder, "timing.json"), "w", encoding="utf-8") as f:
            json.dump(timing, f)


DDQN = {0: (1.5, 1.7), 1: (1.4, 1.6), 2: (1.5, 1.5)}  # seed means 1.6, 1.5, 1.5
MAPPO = {0: (1.8, 2.0), 1: (1.7, 1.9), 2: (1.9, 1.9)}  # seed means 1.9, 1.8, 1.9
# train_s, env steps/s, env share
MAPPO_TIMING = {0: (120.0, 300.0, 0.2), 1: (180.0, 200.0, 0.1), 2: (150.0, 250.0, 0.15)}


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> str:
    root = str(tmp_path_factory.mktemp("marl"))
    u = os.path.join(root, "u02")
    heuristics = [(e, "min-radius", 1.0, 1.0) for e in (0, 1)]
    heuristics += [(0, "energy-saving", 1.0, 1.2), (1, "energy-saving", 1.0, 1.4)]
    write_job(os.path.join(u, "heuristics"), heuristics, 11)
    for k, (a, b) in DDQN.items():
        write_job(
            os.path.join(u, "ddqn", "seed%d" % k),
            [(0, "ddqn", 1, a), (1, "ddqn", 1, b)],
            11,
            {"ddqn": {"reward": "local-change"}},
        )
    for k, (a, b) in MAPPO.items():
        train_s, rate, env_share = MAPPO_TIMING[k]
        write_job(
            os.path.join(u, "mappo", "seed%d" % k),
            [(0, "mappo", 1, a), (1, "mappo", 1, b)],
            11,
            {"run": {"eval_seed": 11, "marl": {"reward": "team"}}},
            {
                "train_s": train_s,
                "env_steps_per_s": rate,
                "env_share": env_share,
                "cpu": "Test CPU",
            },
        )
    write_job(
        os.path.join(u, "sb3-ppo", "seed0"),
        [(0, "sb3-ppo", 1, 1.1), (1, "sb3-ppo", 1, 1.3)],
        11,
        {"run": {"marl": {"reward": "local-change"}}},
    )
    # The shared trials (seed 2323): the reference run, ddqn's three seeds, mappo's first two.
    o = os.path.join(root, "oracle", "u02")
    write_job(
        os.path.join(o, "reference"),
        [
            (0, "oracle-transit", 100.0, 2.0),
            (0, "energy-saving", 80.0, 1.6),
            (1, "oracle-transit", 200.0, 2.0),
            (1, "energy-saving", 150.0, 1.5),
        ],
        2323,
    )
    for name, k, a, b in (
        ("ddqn", 0, 90.0, 180.0),
        ("ddqn", 1, 100.0, 180.0),
        ("ddqn", 2, 80.0, 160.0),
        ("mappo", 0, 95.0, 190.0),
        ("mappo", 1, 85.0, 170.0),
    ):
        write_job(
            os.path.join(o, "%s-seed%d" % (name, k)), [(0, name, a, 1.0), (1, name, b, 1.0)], 2323
        )
    return root


def row(text: str, name: str) -> str:
    [line] = [x for x in text.splitlines() if x.startswith("| %s |" % name)]
    return line


def test_learner_rows(run: str) -> None:
    ms = driver("marl_summary")
    text = ms.fleet_table(run, 2)
    assert "on the same 2 trials of seed 11" in text
    # ddqn: seed means 1.6, 1.5, 1.5 -> 1.5333; deviations 0.0667, -0.0333, -0.0333, sum of
    # squares 0.006667, / 2 / 3 = 0.001111, sqrt 0.03333 x t(2) 4.303 = 0.1434. Its shares of
    # oracle-transit per seed: 0.9 (90/100, 180/200), 0.95 (1.0, 0.9), 0.8 -> 88.3 %; deviations
    # 0.0167, 0.0667, -0.0833, sum of squares 0.011667, / 2 / 3, sqrt 0.044096 x 4.303 = 19.0
    # points. No timing.json: "–".
    assert row(text, "ddqn") == (
        "| ddqn | local-change | 3 | 1.533 ± 0.143 | — | 88.3 ± 19.0 | – | – | – |"
    )
    # mappo: seed means 1.9, 1.8, 1.9 -> 1.8667 with the same deviations (+- 0.143). Paired
    # with ddqn's seed k: 0.3, 0.3 (seed 0), 0.3, 0.3, 0.4, 0.4 -> 0.3, 0.3, 0.4: 0.3333 +-
    # 0.143, above 0: higher. Shares: 0.95, 0.85 (two seeds) -> 90 %, s = 0.0707 / sqrt 2 x
    # t(1) 12.706 = 63.5 points. Training: (120 + 180 + 150) / 3 = 150 s = 2.5 min; 250 steps/s;
    # env share (0.2 + 0.1 + 0.15) / 3 = 15 %.
    assert row(text, "mappo") == (
        "| mappo | team | 3 | 1.867 ± 0.143 | 0.333 ± 0.143 (higher) | 90.0 ± 63.5 | 2.5 | 250 "
        "| 15 % |"
    )
    # sb3-ppo: one seed, 1.2; against ddqn seed 0 only: -0.4 on both trials.
    assert row(text, "sb3-ppo") == (
        "| sb3-ppo | local-change | 1 | 1.200 | -0.400 (1 seed) | – | – | – | – |"
    )
    # Expected learners without data have a row saying so.
    assert row(text, "ddqn-previous") == (
        "| ddqn-previous | – | 0 | not yet run | – | – | – | – | – |"
    )
    assert row(text, "qmix") == "| qmix | – | 0 | not yet run | – | – | – | – | – |"
    assert "Jobs ran on: Test CPU." in text


def test_a_row_whose_seeds_ran_on_two_cpus_is_marked(run: str, tmp_path) -> None:
    import json
    import shutil

    ms = driver("marl_summary")
    moved = str(tmp_path / "run")
    shutil.copytree(run, moved)
    path = os.path.join(moved, "u02", "mappo", "seed2", "timing.json")
    with open(path) as f:
        timing = json.load(f)
    timing["cpu"] = "Other CPU"
    with open(path, "w") as f:
        json.dump(timing, f)
    text = ms.fleet_table(moved, 2)
    # The same means as in test_learner_rows (2.5 min, 250 steps/s), marked: seed 2 trained on
    # another CPU, so the mean mixes two machines' wall times.
    assert "| 2.5 † | 250 † | 15 % |" in row(text, "mappo")
    assert "Jobs ran on (learner and seed): Other CPU: mappo 2; Test CPU: mappo 0, mappo 1." in text


def test_library_algorithms_against_ddqn_improved(run: str, tmp_path) -> None:
    import shutil

    ms = driver("marl_summary")
    assert "Against ddqn-improved" not in ms.fleet_table(run, 2)  # no ddqn-improved: no line
    moved = str(tmp_path / "run")
    shutil.copytree(run, moved)
    for k in range(3):
        write_job(
            os.path.join(moved, "u02", "ddqn-improved", "seed%d" % k),
            [(0, "ddqn-improved", 1, 2.0), (1, "ddqn-improved", 1, 2.0)],
            11,
            {"ddqn": {"reward": "difference"}},
        )
    text = ms.fleet_table(moved, 2)
    # mappo's seed means 1.9, 1.8, 1.9 against 2.0 on every trial: -0.1, -0.2, -0.1 -> -0.1333;
    # deviations 0.0333, -0.0667, 0.0333, sum of squares 0.006667, / 2 / 3, sqrt 0.03333 x
    # t(2) 4.303 = 0.143: the interval reaches above 0 (-0.133 + 0.143 = 0.010), tied. sb3-ppo's
    # one seed, 1.2 against 2.0: -0.8. The C++ learners (ddqn) are not in the line.
    assert (
        "Against ddqn-improved (paired as Δ vs ddqn): mappo -0.133 ± 0.143 (tied); "
        "sb3-ppo -0.800 (1 seed)."
    ) in text


def test_a_larger_budget_against_the_quick_one(run: str, tmp_path) -> None:
    import shutil

    ms = driver("marl_summary")
    moved = str(tmp_path / "run")
    shutil.copytree(run, moved)
    u = os.path.join(moved, "u02")
    for k in range(3):
        write_job(
            os.path.join(u, "ddqn-improved", "seed%d" % k),
            [(0, "ddqn-improved", 1, 2.0), (1, "ddqn-improved", 1, 2.0)],
            11,
        )
    for k, (a, b) in {0: (2.0, 2.2), 1: (1.9, 2.1), 2: (2.2, 2.2)}.items():
        write_job(
            os.path.join(u, "mappo-x10", "seed%d" % k),
            [(0, "mappo-x10", 1, a), (1, "mappo-x10", 1, b)],
            11,
        )
    write_job(
        os.path.join(u, "ddqn-x10", "seed0"), [(0, "ddqn-x10", 1, 1.6), (1, "ddqn-x10", 1, 1.8)], 11
    )
    text = ms.fleet_table(moved, 2)
    # mappo-x10 against ddqn-x10 (its budget's ddqn; one seed, 1.7): seed 0's 2.1 - 1.7 = 0.4.
    assert "| vs ddqn-x10: 0.400 (1 seed) |" in row(text, "mappo-x10")
    # Against the quick budget, seed by seed: ddqn-x10 seed 0 (1.6, 1.8) - ddqn's (1.5, 1.7) =
    # 0.1 (one seed). mappo-x10 - mappo (1.8, 2.0 / 1.7, 1.9 / 1.9, 1.9): 0.2, 0.2, 0.3 ->
    # 0.2333; deviations -0.0333, -0.0333, 0.0667, sum of squares 0.006667, / 2 / 3, sqrt
    # 0.03333 x t(2) 4.303 = 0.143; 0.233 - 0.143 > 0: higher.
    assert (
        "Against the quick budget (NAME-xK − NAME, NAME-xK-TAG − NAME-TAG; paired as Δ vs ddqn): "
        "ddqn-x10 0.100 (1 seed); mappo-x10 0.233 ± 0.143 (higher)."
    ) in text
    # Against ddqn-improved's 2.0: ddqn-x10 seed 0 (1.6, 1.8) -> -0.3 (one seed); mappo-x10
    # 0.1, 0.0, 0.2 -> 0.1; deviations 0, -0.1, 0.1, sum of squares 0.02, / 2 / 3, sqrt
    # 0.05774 x 4.303 = 0.248: tied. Not in the quick budget's line against ddqn-improved.
    assert (
        "Against ddqn-improved at the quick budget (paired alike): ddqn-x10 -0.300 (1 seed); "
        "mappo-x10 0.100 ± 0.248 (tied)."
    ) in text
    assert (
        "mappo-x10"
        not in [x for x in text.splitlines() if x.startswith("Against ddqn-improved (")][0]
    )


def test_a_tagged_larger_budget_against_its_tag_at_the_quick_budget(run: str, tmp_path) -> None:
    import shutil

    ms = driver("marl_summary")
    moved = str(tmp_path / "run")
    shutil.copytree(run, moved)
    u = os.path.join(moved, "u02")
    # mappo-lr1e3 (one seed: 1.6, 1.8) and mappo-x10-lr1e3 (one seed: 1.5, 1.5): the same
    # settings at two budgets; and mappo-x2init, whose tag only starts like a budget.
    for name, a, b in (
        ("mappo-lr1e3", 1.6, 1.8),
        ("mappo-x10-lr1e3", 1.5, 1.5),
        ("mappo-x2init", 1.0, 1.0),
    ):
        write_job(os.path.join(u, name, "seed0"), [(0, name, 1, a), (1, name, 1, b)], 11)
    text = ms.fleet_table(moved, 2)
    # mappo-x10-lr1e3 - mappo-lr1e3: (1.5 - 1.6 + 1.5 - 1.8) / 2 = -0.2 (one seed); not against
    # mappo (1.8, 2.0: that would be -0.4), and mappo-x2init is no budget variant (no line, and
    # its row is against ddqn, not a ddqn-x2).
    [line] = [x for x in text.splitlines() if x.startswith("Against the quick budget")]
    assert line.endswith(": mappo-x10-lr1e3 -0.200 (1 seed).")
    assert "vs ddqn-x2" not in row(text, "mappo-x2init")


def test_heuristic_rows(run: str) -> None:
    ms = driver("marl_summary")
    text = ms.fleet_table(run, 2)
    # energy-saving: 1.2, 1.4 over the trials -> 1.3, s = 0.1414 / sqrt 2 x 12.706 = 1.271.
    # Against each ddqn seed: (-0.3, -0.3), (-0.2, -0.2), (-0.3, -0.1) -> -0.3, -0.2, -0.2:
    # -0.2333 +- 0.143, below 0: lower. Share on the shared trials: 0.8, 0.75 -> 77.5 % +- 31.8
    # (CI over the trials: s = 0.03536 / sqrt 2 x 12.706 = 0.3177).
    assert row(text, "energy-saving") == (
        "| energy-saving | – | – | 1.300 ± 1.271 | -0.233 ± 0.143 (lower) | 77.5 ± 31.8 "
        "| – | – | – |"
    )
    # min-radius: 1 everywhere; against ddqn: -0.6, -0.5, -0.5 -> -0.533 +- 0.143.
    assert row(text, "min-radius") == (
        "| min-radius | – | – | 1.000 ± 0.000 | -0.533 ± 0.143 (lower) | – | – | – | – |"
    )


def test_status_and_not_yet_run(run: str) -> None:
    ms = driver("marl_summary")
    status = ms.status(run)
    names = "ddqn | ddqn-improved | ddqn-previous | mappo | ippo | qmix | vdn | sb3-ppo"
    assert "| U | %s | heuristics |" % names in status
    assert "| 2 | 3/3 | 0/3 | 0/3 | 3/3 | 0/3 | 0/3 | 0/3 | 1/3 | done |" in status
    assert "| 6 | not yet run |" in status
    assert ms.fleet_table(run, 6).startswith("U = 6: not yet run")
    assert ms.tuning(None).startswith("TODO: the tuning pass has not been run")
    # A tuning folder: its learners only, no row for every expected learner.
    assert "| ddqn-previous |" not in ms.tuning(run) and "| mappo | team | 3 |" in ms.tuning(run)


def test_unpaired_trials_are_bad_input(run: str, tmp_path: Any) -> None:
    ms = driver("marl_summary")
    bad = str(tmp_path / "run")
    shutil.copytree(run, bad)
    write_job(  # flown on other trials (evaluation seed 12) than the heuristics'
        os.path.join(bad, "u02", "vdn", "seed0"), [(0, "vdn", 1, 1.5), (1, "vdn", 1, 1.5)], 12
    )
    with pytest.raises(InputError, match="vdn/seed0/episodes.csv.*'vdn' row but no 'min-radius'"):
        ms.fleet_table(bad, 2)
    doc = tmp_path / "doc.md"
    doc.write_text("<!-- generated: status -->\n<!-- end generated: status -->\n")
    rc, out, err = run_cmd([sys.executable, SUMMARY, str(doc), bad])
    assert rc == 2 and out == "" and err.count("\n") == 1 and "marl_summary: error:" in err


def test_doc_is_written_between_markers(run: str, tmp_path: Any) -> None:
    doc = tmp_path / "doc.md"
    src = os.path.join(REPO, "docs", "results-marl.md")
    shutil.copy(src, doc)
    rc, out, err = run_cmd([sys.executable, SUMMARY, str(doc), run])
    assert rc == 0, err
    text = doc.read_text(encoding="utf-8")
    assert "| 2 | 3/3 | 0/3 | 0/3 | 3/3 |" in text and "| mappo | team | 3 |" in text
    assert "U = 6: not yet run" in text


def test_bad_input_is_one_line(tmp_path: Any) -> None:
    rc, out, err = run_cmd([sys.executable, SUMMARY, str(tmp_path / "nope.md"), str(tmp_path)])
    assert rc == 2 and out == "" and err.count("\n") == 1 and "nope.md: no such file" in err
    doc = tmp_path / "doc.md"
    doc.write_text("no markers\n")
    rc, out, err = run_cmd([sys.executable, SUMMARY, str(doc), str(tmp_path / "none")])
    assert rc == 2 and err.count("\n") == 1 and "none: no such folder" in err
    rc, out, err = run_cmd([sys.executable, SUMMARY, str(doc), str(tmp_path)])
    assert rc == 2 and err.count("\n") == 1 and "no '<!-- generated: status -->'" in err
    assert doc.read_text() == "no markers\n"
    rc, out, err = run_cmd([sys.executable, SUMMARY, str(doc)])
    assert rc == 2 and err.startswith("usage: marl_summary.py")


def test_doc_sections_are_the_committed_data() -> None:
    """docs/results-marl.md's generated sections are what the summary writes from the
    committed data (docs/data/marl, docs/data/marl-tuning; "not yet run" before they exist)."""
    ms = driver("marl_summary")
    data = os.path.join(REPO, "docs", "data")
    parts = ms.sections(os.path.join(data, "marl"), os.path.join(data, "marl-tuning"))
    with open(os.path.join(REPO, "docs", "results-marl.md"), encoding="utf-8") as f:
        doc = f.read()
    for name, body in parts.items():
        start = "<!-- generated: %s -->\n" % name
        end = "<!-- end generated: %s -->" % name
        assert doc.split(start, 1)[1].split(end, 1)[0] == body + "\n", name


def test_best_two(tmp_path: Any) -> None:
    ms = driver("marl_summary")
    root = str(tmp_path)
    # One trial per job at U = 6 and 20; seed means (norm EE) per algorithm and fleet size.
    means = {
        "mappo": {6: (1.6, 1.7, 1.8), 20: (1.2, 1.3, 1.4)},  # 1.7, 1.3 -> 1.5
        "ippo": {6: (1.9, 1.9, 1.9), 20: (1.0, 1.0, 1.0)},  # 1.9, 1.0 -> 1.45
        "qmix": {6: (1.4, 1.5, 1.6), 20: (1.5, 1.6, 1.7)},  # 1.5, 1.6 -> 1.55
    }
    for name, per_u in means.items():
        for u, vals in per_u.items():
            for k, v in enumerate(vals):
                write_job(
                    os.path.join(root, "u%02d" % u, name, "seed%d" % k), [(0, name, 1, v)], 11
                )
    text = ms.best_two(root, candidates=("mappo", "ippo", "qmix"))
    # Ranked qmix 1.55, mappo 1.50, ippo 1.45: qmix and mappo, though ippo is best at U = 6.
    assert "| qmix | 1.550 |\n| mappo | 1.500 |\n| ippo | 1.450 |" in text
    assert text.endswith("The 10x budget goes to **qmix** and **mappo**.")
    # An algorithm short of a seed at one fleet size: no choice yet, and the gap named.
    shutil.rmtree(os.path.join(root, "u20", "ippo", "seed2"))
    text = ms.best_two(root, candidates=("mappo", "ippo", "qmix", "vdn"))
    assert text == (
        "The choice waits for: ippo at U = 20 (2/3 seeds); vdn at U = 6 (0/3 seeds); "
        "vdn at U = 20 (0/3 seeds)."
    )

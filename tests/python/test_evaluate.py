"""fwuav.evaluate: a Python policy flown on the trials of `fwuav evaluate --seed S` gives the
CLI's episodes.csv rows byte for byte (the heuristics and oracles through it against
`fwuav simulate --strategy X`, a C++ checkpoint against `fwuav evaluate --checkpoint`), honours
the policy's start, writes config.json for the report's pairing, and refuses bad policies and
names without writing anything."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

import fwuav
from conftest import read_csv
from fwuav.policies import HeuristicPolicy

UAVS, EPISODES, SEED, STEPS = 3, 3, 4, 20


def simulate(cli, out: Path, strategy: str, episodes: int = EPISODES, *extra: str) -> str:
    cli(
        "simulate",
        "--strategy",
        strategy,
        "--uavs",
        str(UAVS),
        "--episodes",
        str(episodes),
        "--seed",
        str(SEED),
        "--steps",
        str(STEPS),
        "--out",
        str(out),
        "--threads",
        "1",
        *extra,
    )
    return (out / "episodes.csv").read_text()


def renamed(text: str, old: str, new: str) -> str:
    """episodes.csv text with strategy `old` called `new` (the second column only)."""
    lines = text.splitlines(keepends=True)
    out = [lines[0]]
    for line in lines[1:]:
        cells = line.split(",")
        assert cells[1] == old, line
        cells[1] = new
        out.append(",".join(cells))
    return "".join(out)


@pytest.mark.parametrize(
    "strategy,protocol,episodes",
    [
        ("min-radius", "parallel", EPISODES),
        ("hover", "parallel", EPISODES),
        ("random-walk", "parallel", EPISODES),
        ("energy-saving", "parallel", EPISODES),
        ("random-walk", "aec", EPISODES),  # one joint action per timestep, asked U times
        ("energy-saving", "aec", EPISODES),
        ("oracle-transit", "parallel", 2),
        ("oracle", "aec", 2),
    ],
)
def test_every_heuristic_through_evaluate_equals_simulate(
    cli, tmp_path: Path, strategy: str, protocol: str, episodes: int
) -> None:
    expected = simulate(cli, tmp_path / "cli", strategy, episodes)
    out = tmp_path / "py"
    rows = fwuav.evaluate(
        HeuristicPolicy(strategy),
        uavs=UAVS,
        episodes=episodes,
        seed=SEED,
        steps=STEPS,
        name="py-" + strategy,
        out=out,
        protocol=protocol,
    )
    written = (out / "episodes.csv").read_text()
    # Byte for byte the CLI's file, but for the strategy's name.
    assert written == renamed(expected, strategy, "py-" + strategy)
    assert len(rows) == episodes
    for row, cli_row in zip(rows, read_csv(tmp_path / "cli" / "episodes.csv"), strict=True):
        assert row["strategy"] == "py-" + strategy
        assert row["episode"] == int(cli_row["episode"]) and row["users"] == int(cli_row["users"])
        for col in ("throughput_bits", "energy_j", "ee_bits_per_j", "norm_ee"):
            assert row[col] == float(cli_row[col]), (col, row[col], cli_row[col])
    if strategy != "min-radius":  # the test is not passed by the baseline
        assert any(r["norm_ee"] != 1.0 for r in rows)
    assert sorted(os.listdir(out)) == ["config.json", "episodes.csv"]


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory, cli) -> Path:
    out = tmp_path_factory.mktemp("ckpt") / "train"
    cli(
        "train",
        "--uavs",
        "2",
        "--episodes",
        "2",
        "--steps",
        "10",
        "--seed",
        "3",
        "--set",
        "ddqn.batch_size=8",
        "--set",
        "ddqn.warmup_transitions=8",
        "--out",
        str(out),
        "--threads",
        "1",
    )
    return out


def test_checkpoint_through_aec_equals_fwuav_evaluate_to_the_bit(
    cli, checkpoint: Path, tmp_path: Path
) -> None:
    cli(
        "evaluate",
        "--checkpoint",
        str(checkpoint),
        "--episodes",
        "3",
        "--seed",
        "9",
        "--out",
        str(tmp_path / "cli"),
        "--threads",
        "1",
    )
    cli_lines = (tmp_path / "cli" / "episodes.csv").read_text().splitlines()
    ddqn_lines = [line for line in cli_lines if line.split(",")[1] == "ddqn"]
    assert len(ddqn_lines) == 3
    policy = fwuav.load_policy(checkpoint)
    # No config given: the checkpoint's own (T = 10), as `fwuav evaluate` does.
    rows = fwuav.evaluate(
        policy, uavs=2, episodes=3, seed=9, name="ddqn", out=tmp_path / "py", protocol="aec"
    )
    py_lines = (tmp_path / "py" / "episodes.csv").read_text().splitlines()
    assert py_lines == [cli_lines[0]] + ddqn_lines
    assert any(r["norm_ee"] != 1.0 for r in rows)  # the fleet does not only keep its orbits
    # Under another name: the same numbers.
    other = fwuav.evaluate(policy, uavs=2, episodes=3, seed=9, name="mine", protocol="aec")
    assert [dict(r, strategy="ddqn") for r in other] == rows
    # The parallel protocol shows neighbours their previous actions: another flight.
    par = fwuav.evaluate(policy, uavs=2, episodes=3, seed=9, name="ddqn", protocol="parallel")
    assert [r["energy_j"] for r in par] != [r["energy_j"] for r in rows]
    with pytest.raises(ValueError, match="uavs = 3: the checkpoint's fleet has 2 UAVs"):
        fwuav.evaluate(policy, uavs=3, episodes=1, seed=9, name="ddqn")


class Keep:
    """A policy that always keeps its orbit, starting as `start` says."""

    def __init__(self, start: str | None = None) -> None:
        self.start = start
        self.calls = 0

    def act(self, agent: str, observation: np.ndarray) -> int:
        assert observation.dtype == np.float32 and observation.ndim == 1
        self.calls += 1
        return 0


def test_start_selects_the_strategy_start(cli, tmp_path: Path) -> None:
    # energy-saving and hover keep their orbits: a keep policy from their start is them.
    for start in ("energy-saving", "hover"):
        expected = simulate(cli, tmp_path / start, start)
        rows = fwuav.evaluate(
            Keep(start),
            uavs=UAVS,
            episodes=EPISODES,
            seed=SEED,
            steps=STEPS,
            name="keep",
            out=tmp_path / ("py-" + start),
        )
        assert (tmp_path / ("py-" + start) / "episodes.csv").read_text() == renamed(
            expected, start, "keep"
        )
        assert all(r["norm_ee"] != 1.0 for r in rows)
    # The learners' start (no start): the keep policy is the min-radius orbit itself.
    policy = Keep()
    rows = fwuav.evaluate(policy, uavs=UAVS, episodes=EPISODES, seed=SEED, steps=STEPS, name="keep")
    assert [(r["norm_ee"], r["norm_throughput"], r["norm_energy"]) for r in rows] == [
        (1.0, 1.0, 1.0)
    ] * EPISODES
    assert policy.calls == EPISODES * (STEPS - 1) * UAVS
    # A plain callable is a policy too.
    same = fwuav.evaluate(
        lambda agent, obs: 0, uavs=UAVS, episodes=EPISODES, seed=SEED, steps=STEPS, name="keep"
    )
    assert same == rows


def test_config_json_pairs_with_the_cli_runs_of_the_same_seed(cli, tmp_path: Path) -> None:
    from fwuav.report.trials import trial_key

    simulate(cli, tmp_path / "cli", "min-radius")
    fwuav.evaluate(
        Keep(),
        uavs=UAVS,
        episodes=EPISODES,
        seed=SEED,
        steps=STEPS,
        name="keep",
        out=tmp_path / "py",
    )
    cfg = json.loads((tmp_path / "py" / "config.json").read_text())
    assert cfg["seed"] == SEED and cfg["command"] == "evaluate"
    assert cfg["run"]["strategies"] == ["keep"] and cfg["run"]["eval_seed"] == SEED
    assert cfg["run"]["uavs"] == UAVS and cfg["run"]["episodes"] == EPISODES
    assert cfg["flight"]["steps"] == STEPS
    key = trial_key(str(tmp_path / "py" / "episodes.csv"))
    assert key[0] == "seed"
    assert key == trial_key(str(tmp_path / "cli" / "episodes.csv"))
    fwuav.evaluate(
        Keep(), uavs=UAVS, episodes=1, seed=SEED + 1, steps=STEPS, name="k", out=tmp_path / "o"
    )
    assert trial_key(str(tmp_path / "o" / "episodes.csv")) != key
    # Both record the machine's CPU alike (util/machine.h's CpuModel, which the package calls).
    cli_cfg = json.loads((tmp_path / "cli" / "config.json").read_text())
    assert cfg["run"]["machine"]["cpu"] == cli_cfg["run"]["machine"]["cpu"]


def test_cpu_model_names_the_first_processors_family_and_model(tmp_path: Path) -> None:
    from fwuav.evaluation import cpu_model

    info = tmp_path / "cpuinfo"
    block = "processor\t: {0}\ncpu family\t: {1}\nmodel\t\t: {2}\nmodel name\t: AMD EPYC\n\n"
    info.write_text(block.format(0, 26, 2) + block.format(1, 25, 1))
    assert cpu_model(str(info)) == "AMD EPYC (family 26, model 2)"
    info.write_text("processor\t: 0\nmodel name\t: Neoverse-V2\n")
    assert cpu_model(str(info)) == "Neoverse-V2"
    info.write_text("processor\t: 0\nBogoMIPS\t: 50.00\n")
    assert cpu_model(str(info)) == "unknown"
    assert cpu_model(str(tmp_path / "absent")) == "unknown"  # as the C++ CpuModel


class Faulty:
    """Keeps its orbit, but at episode `episode`, timestep `t` gives `bad` to agent uav_1."""

    def __init__(self, bad: object, episode: int = 1, t: int = 5) -> None:
        self.bad, self.episode, self.t = bad, episode, t
        self.current = -1
        self.steps = 0

    def act(self, agent: str, observation: np.ndarray) -> object:
        if agent == "uav_0":
            self.steps += 1
        # uav_0 acts first in the parallel protocol: count its calls per episode.
        episode, t = divmod(self.steps - 1, STEPS - 1)
        if agent == "uav_1" and episode == self.episode and t + 1 == self.t:
            if isinstance(self.bad, BaseException):
                raise self.bad
            return self.bad
        return 0


@pytest.mark.parametrize(
    "bad,message",
    [
        (7, "action of uav_1 = 7: must be in 0..4"),
        (-1, "action of uav_1 = -1: must be in 0..4"),
        (None, "the policy returned None, not an action in 0..4"),
        (2.0, "action of uav_1 = 2.0: expected an integer"),
        ("1", "action of uav_1 = '1': expected an integer"),
        (True, "action of uav_1 = True: expected an integer"),
        (np.array([1, 2]), "action of uav_1: expected a scalar"),
        (ZeroDivisionError("boom"), "the policy raised ZeroDivisionError: boom"),
    ],
)
def test_bad_policy_output_names_agent_and_episode_and_writes_nothing(
    tmp_path: Path, bad: object, message: str
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "episodes.csv").write_text("old\n")  # an earlier evaluation stays intact
    fresh = tmp_path / "fresh"
    for folder in (out, fresh):
        with pytest.raises(fwuav.PolicyError) as info:
            fwuav.evaluate(
                Faulty(bad),
                uavs=UAVS,
                episodes=EPISODES,
                seed=SEED,
                steps=STEPS,
                name="faulty",
                out=folder,
            )
        text = str(info.value)
        assert text.startswith("policy 'faulty', uav_1, episode 1 (seed 4): "), text
        assert message in text, text
    if isinstance(bad, BaseException):
        assert info.value.__cause__ is bad
    assert (out / "episodes.csv").read_text() == "old\n"
    assert sorted(os.listdir(out)) == ["episodes.csv"]
    assert not fresh.exists()


def test_integer_scalars_are_actions(tmp_path: Path) -> None:
    for action in (np.int64(0), np.int8(0), np.array(0), np.uint16(0)):
        rows = fwuav.evaluate(
            lambda agent, obs, a=action: a,
            uavs=2,
            episodes=1,
            seed=SEED,
            steps=STEPS,
            name="keep",
        )
        assert rows[0]["norm_ee"] == 1.0


def test_bad_arguments_are_refused(tmp_path: Path) -> None:
    ok = dict(uavs=2, episodes=1, seed=1, steps=STEPS, name="mine")
    for name in ("min-radius", "hover", "random-walk", "energy-saving", "oracle"):
        with pytest.raises(ValueError, match="heuristic or oracle"):
            fwuav.evaluate(Keep(), **dict(ok, name=name))
    with pytest.raises(ValueError, match="oracle"):
        fwuav.evaluate(HeuristicPolicy("oracle-transit"), **dict(ok, name="oracle-transit"))
    for name in ("", "a,b", "new\nline", "a b", "x" * 41, 3):
        with pytest.raises(ValueError, match="name = "):
            fwuav.evaluate(Keep(), **dict(ok, name=name))
    with pytest.raises(ValueError, match="protocol = 'both'"):
        fwuav.evaluate(Keep(), **ok, protocol="both")
    for key, value in (("episodes", 0), ("uavs", 0), ("seed", -1), ("episodes", 1.5)):
        with pytest.raises(ValueError, match=key):
            fwuav.evaluate(Keep(), **dict(ok, **{key: value}))
    with pytest.raises(ValueError, match="policy start = 'teleport'"):
        fwuav.evaluate(Keep("teleport"), **ok)
    with pytest.raises(TypeError, match="act"):
        fwuav.evaluate(5, **ok)
    with pytest.raises(ValueError, match="no such file"):
        fwuav.evaluate(Keep(), **ok, config=tmp_path / "missing.toml")
    with pytest.raises(RuntimeError, match="bind"):
        HeuristicPolicy("hover").act("uav_0", np.zeros(64, np.float32))
    assert not any(tmp_path.iterdir())


def test_bad_action_in_the_aec_protocol_names_the_deciding_agent() -> None:
    seen: list[str] = []

    def policy(agent: str, observation: np.ndarray) -> int:
        seen.append(agent)
        return 9 if len(seen) == (STEPS - 1) * UAVS + 1 else 0  # episode 1's first decision

    with pytest.raises(fwuav.PolicyError) as info:
        fwuav.evaluate(
            policy, uavs=UAVS, episodes=2, seed=SEED, steps=STEPS, name="p", protocol="aec"
        )
    assert str(info.value) == (
        "policy 'p', %s, episode 1 (seed 4): action of %s = 9: must be in 0..4"
        % (seen[-1], seen[-1])
    )
    # The turn order is the paper's random permutation: every agent decides each timestep.
    first = seen[:UAVS]
    assert sorted(first) == ["uav_0", "uav_1", "uav_2"]


def test_a_record_without_a_newer_key_names_the_trials_of_one_with_its_default(
    cli, tmp_path: Path
) -> None:
    """config.json written before trial.users existed (docs/data/paper's) pairs with today's
    record at the default, ppp, and not with one that has thomas users."""
    from fwuav.report.trials import trial_key

    simulate(cli, tmp_path / "new", "min-radius")
    new = json.loads((tmp_path / "new" / "config.json").read_text())
    assert new["trial"]["users"] == "ppp"
    for name, edit in (("old", None), ("thomas", "thomas")):
        cfg = json.loads(json.dumps(new))
        if edit is None:
            for key in ("users", "cluster_density_per_km2", "cluster_sigma_m"):
                del cfg["trial"][key]
        else:
            cfg["trial"]["users"] = edit
        (tmp_path / name).mkdir()
        (tmp_path / name / "config.json").write_text(json.dumps(cfg))
        (tmp_path / name / "episodes.csv").write_text("")
    key = trial_key(str(tmp_path / "new" / "episodes.csv"))
    assert trial_key(str(tmp_path / "old" / "episodes.csv")) == key
    assert trial_key(str(tmp_path / "thomas" / "episodes.csv")) != key

"""examples/python/rllib_ppo.py: RLlib's ParallelPettingZooEnv over fwuav.parallel_env flies
the same trials (observations, rewards, truncations) as parallel_env, its env runner's copy i
flies episodes 0, 1, ... of seed + i (remote runners renumbered so no two copies share
trials), the greedy policy is RLlib's deterministic action and valid for every agent, one
training iteration changes the shared module's weights, the --smoke run trains and evaluates
through fwuav.evaluate, and bad input is one line with exit status 2. About 30 s (ray's start
is most of it); skipped without ray[rllib] (scripts/rllib_smoke.sh's venv has it)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

pytest.importorskip("ray")
pytest.importorskip("ray.rllib")

import fwuav  # noqa: E402
from conftest import load_example  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "python" / "rllib_ppo.py"


@pytest.fixture(scope="module")
def rllib_ppo() -> ModuleType:
    return load_example("rllib_ppo")


@pytest.fixture(scope="module")
def ray_session(rllib_ppo: ModuleType) -> Iterator[None]:
    """ray started once for the file (main() then leaves it running)."""
    import ray

    rllib_ppo.quiet()
    started = rllib_ppo.start_ray()
    rllib_ppo.quiet()
    rllib_ppo.register()
    yield
    if started:
        ray.shutdown()


def replay(uavs: int, steps: int, seed: int, episode: int, actions: list[dict[str, int]]) -> Any:
    """parallel_env's observations (t = 1 ...) and rewards of trial `episode` of `seed` under
    `actions`, per agent."""
    env = fwuav.parallel_env(uavs=uavs, preset="quick", steps=steps)
    o, _ = env.reset(seed=seed, options={"episode": episode})
    obs = {a: [o[a]] for a in env.possible_agents}
    rewards: dict[str, list[float]] = {a: [] for a in env.possible_agents}
    for act in actions:
        o, r, _, _, _ = env.step(act)
        for a in env.possible_agents:
            obs[a].append(o[a])
            rewards[a].append(r[a])
    return obs, rewards


def test_wrapped_env_is_parallel_env(rllib_ppo: ModuleType) -> None:
    from ray.rllib.env.env_context import EnvContext

    uavs, steps, seed = 3, 5, 17
    env = rllib_ppo.make_env({"uavs": uavs, "steps": steps, "preset": "quick"})
    par = fwuav.parallel_env(uavs=uavs, preset="quick", steps=steps)
    rng = np.random.default_rng(0)
    obs, infos = env.reset(seed=seed)
    o, i = par.reset(seed=seed, options={"episode": 0})
    for episode in range(2):  # reset() without a seed: the next episode of the same seed
        assert sorted(obs) == sorted(o) == list(par.possible_agents)
        for a in par.possible_agents:
            np.testing.assert_array_equal(obs[a], o[a])
            assert infos[a]["throughput_bits"] == i[a]["throughput_bits"]
        for t in range(steps - 1):
            actions = {a: int(rng.integers(0, 5)) for a in par.possible_agents}
            obs, rewards, terms, truncs, _ = env.step(actions)
            o, r, _, _, _ = par.step(actions)
            for a in par.possible_agents:
                np.testing.assert_array_equal(obs[a], o[a])
                assert rewards[a] == r[a]
            last = t == steps - 2
            assert terms["__all__"] is False and truncs["__all__"] is last
            assert all(truncs[a] is last and terms[a] is False for a in par.possible_agents)
        obs, infos = env.reset()
        o, i = par.reset(seed=seed, options={"episode": episode + 1})
    # A remote runner w = 2 of 3 copies each seeds sub-env 1 with seed + 2 + 1: copy 4.
    ctx = EnvContext({"uavs": uavs, "steps": steps, "preset": "quick", "copies": 3}, 2)
    remote = rllib_ppo.make_env(ctx)
    obs, _ = remote.reset(seed=seed + 2 + 1)
    o, _ = par.reset(seed=seed + 3 + 1, options={"episode": 0})
    np.testing.assert_array_equal(obs["uav_0"], o["uav_0"])


@pytest.mark.filterwarnings("ignore:.*Overriding environment rllib-multi-agent-env")
def test_one_iteration_runner_trials_and_greedy(rllib_ppo: ModuleType, ray_session: None) -> None:
    args = rllib_ppo.parse_args(["--smoke"])
    uavs, steps, copies, seed = args.uavs, args.steps, args.copies, args.seed
    algo = rllib_ppo.build_config(args).build_algo()
    try:
        # One iteration: 2 copies x 20 env steps, U = 2 agents each; the weights move.
        before = algo.learner_group.get_weights()[rllib_ppo.POLICY]
        result = algo.train()
        assert rllib_ppo.sampled_steps(result) == (copies * 20, copies * 20 * uavs)
        after = algo.learner_group.get_weights()[rllib_ppo.POLICY]
        moved = [k for k in before if not np.array_equal(before[k], after[k])]
        assert any(k.startswith("pi.") for k in moved) and any(k.startswith("vf.") for k in moved)
        runner = algo.get_module(rllib_ppo.POLICY).state_dict()  # synced to the env runner
        for k in (k for k in moved if k.startswith("pi.")):
            np.testing.assert_array_equal(runner[k].detach().numpy(), after[k])
        # The trials: envs made afresh are reset with the seed on the next sample; 12 env
        # steps per copy: episode 0 (T - 1 = 10 steps) done, 2 steps of episode 1.
        algo.env_runner.make_env()
        episodes = algo.env_runner.sample(num_timesteps=copies * 12, explore=True)
        assert [(len(e), e.is_done) for e in episodes] == [(10, True)] * 2 + [(2, False)] * 2
        for n, e in enumerate(episodes):
            copy, episode = n % copies, n // copies  # done ones first, each in copy order
            agents = sorted(e.agent_ids)
            assert agents == ["uav_%d" % k for k in range(uavs)]
            acts = e.get_actions(slice(0, len(e)), return_list=True)
            obs, rewards = replay(uavs, steps, seed + copy, episode, acts)
            for a in agents:
                sa = e.agent_episodes[a]
                np.testing.assert_array_equal(sa.get_observations(slice(0, len(sa) + 1)), obs[a])
                np.testing.assert_allclose(sa.get_rewards(), rewards[a], rtol=0, atol=0)
        # The greedy policy: RLlib's explore=False actions, valid for every agent.
        policy = rllib_ppo.GreedyPolicy(algo.get_module(rllib_ppo.POLICY))
        (episode,) = algo.env_runner.sample(num_episodes=1, explore=False)
        for sa in episode.agent_episodes.values():
            obs = np.asarray(sa.get_observations(slice(0, len(sa))))
            greedy = policy.actions(obs)
            assert greedy.dtype == np.int64 and greedy.shape == (steps - 1,)
            np.testing.assert_array_equal(greedy, sa.get_actions())
        env = fwuav.parallel_env(uavs=uavs, preset="quick", steps=steps)
        o, _ = env.reset(seed=5)
        while env.agents:
            actions = {a: policy.act(a, o[a]) for a in env.agents}
            assert all(type(v) is int and 0 <= v <= 4 for v in actions.values())
            o, _, _, _, _ = env.step(actions)
    finally:
        algo.stop()


def test_remote_runners_fly_distinct_trials(rllib_ppo: ModuleType, ray_session: None) -> None:
    args = rllib_ppo.parse_args(["--smoke", "--env-runners", "2"])
    algo = rllib_ppo.build_config(args).build_algo()

    def first_observations(runner: Any) -> tuple[int, list[np.ndarray]]:
        episodes = runner.sample(num_timesteps=args.copies * 3, explore=True)
        return runner.worker_index, [e.get_observations(0)["uav_0"] for e in episodes]

    try:
        found = algo.env_runner_group.foreach_env_runner(first_observations, local_env_runner=False)
    finally:
        algo.stop()
    env = fwuav.parallel_env(uavs=args.uavs, preset="quick", steps=args.steps)
    assert sorted(w for w, _ in found) == [1, 2]
    for w, observations in found:  # runner w's sub-env i: copy (w - 1) copies + i
        assert len(observations) == args.copies
        for i, obs in enumerate(observations):
            o, _ = env.reset(seed=args.seed + (w - 1) * args.copies + i, options={"episode": 0})
            np.testing.assert_array_equal(obs, o["uav_0"])


@pytest.mark.filterwarnings("ignore:.*Overriding environment rllib-multi-agent-env")
def test_smoke_run(rllib_ppo: ModuleType, ray_session: None, tmp_path: Path) -> None:
    import torch

    threads = torch.get_num_threads()
    out = tmp_path / "ppo"
    try:
        result = rllib_ppo.main(["--smoke", "--out", str(out)])
    finally:
        torch.set_num_threads(threads)  # main sets 1
    assert result["agent_steps"] == 2 * 2 * 20 * 2 and result["env_steps"] == 2 * 2 * 20
    assert result["eval_episodes"] == 2
    assert math.isfinite(result["norm_ee"]) and result["norm_ee"] > 0
    csv = (out / "episodes.csv").read_text().splitlines()
    assert csv[0].startswith("episode,strategy,uavs,users,")
    assert [line.split(",")[:3] for line in csv[1:]] == [
        ["0", "rllib-ppo", "2"],
        ["1", "rllib-ppo", "2"],
    ]
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["run"]["eval_seed"] == 424242 and cfg["flight"]["steps"] == 11
    rl = cfg["run"]["rllib"]
    assert rl["budget"]["trained_agent_steps"] == 160 and rl["versions"]["ray"]
    assert rl["settings"]["num_env_runners"] == 0 and rl["settings"]["gamma"] == 0.9
    timing = json.loads((out / "timing.json").read_text())
    assert timing["agent_steps"] == 2 * timing["env_steps"] == 160
    assert timing["train_s"] > 0 and timing["eval_s"] > 0 and timing["env_steps_per_s"] > 0


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--uavs", "0"], "--uavs = 0: must be >= 1"),
        (["--seed", "-1"], "--seed = -1: must be in 0..4294967293"),
        (["--env-runners", "3"], "--env-runners = 3: must be in 0..2"),
        (["--gamma", "0"], "--gamma = 0.0: must be in (0, 1]"),
        (["--lr", "nan"], "--lr = nan: must be > 0"),
        (["--preset", "nope"], "preset = 'nope': expected one of"),
        (["--steps", "1"], "--steps = 1: must be >= 2"),
        (["--n-epochs", "x"], "argument --n-epochs: invalid int value: 'x'"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_bad_input(
    rllib_ppo: ModuleType, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    with pytest.raises(SystemExit) as e:
        rllib_ppo.main(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rllib_ppo: error: ") and message in err


def test_bad_input_command_line() -> None:
    run = subprocess.run(
        [sys.executable, str(EXAMPLE), "--uavs", "0"], capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr == "rllib_ppo: error: --uavs = 0: must be >= 1\n"

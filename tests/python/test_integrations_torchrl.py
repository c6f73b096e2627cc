"""fwuav.integrations.torchrl: the batched TorchRL env equals parallel_env trial by trial, its
specs hold, it truncates at T and hands out the auto-reset's first observation on reset."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("torchrl")  # first: no torch import where TorchRL is missing

import torch  # noqa: E402
from torchrl.envs.utils import check_env_specs  # noqa: E402

import fwuav  # noqa: E402
from fwuav.integrations.torchrl import FwuavEnv  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True, scope="module")
def _one_torch_thread() -> Any:
    """Tiny networks: torch's second thread only waits for a core here (2 cores, shared with
    the C++ worker threads), which made each small op take milliseconds on a loaded machine."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def _stack(obs: dict[str, np.ndarray], env: fwuav.parallel_env) -> np.ndarray:
    return np.stack([obs[a] for a in env.possible_agents])


def test_equals_parallel_env_with_autoreset() -> None:
    """Same seeds, episodes and actions: the same observations, rewards, infos and global
    states as N parallel_envs, through two episodes (the second after the auto-reset)."""
    n, u, steps, seed = 3, 2, 6, 7
    env = FwuavEnv(n, uavs=u, preset="quick", steps=steps, seed=seed, threads=2)
    par = [fwuav.parallel_env(uavs=u, preset="quick", steps=steps) for _ in range(n)]
    td = env.reset()
    episodes = list(range(n))
    for k, p in enumerate(par):
        o, inf = p.reset(seed=seed, options={"episode": k})
        np.testing.assert_array_equal(td["agents", "observation"][k].numpy(), _stack(o, p))
        np.testing.assert_array_equal(td["state"][k].numpy(), p.state())
        np.testing.assert_array_equal(
            td["agents", "info", "energy_j"][k, :, 0].numpy(),
            [inf[a]["energy_j"] for a in p.possible_agents],
        )
    np.testing.assert_array_equal(env.episodes, [0, 1, 2])
    rng = np.random.default_rng(1)
    ends = 0
    for step in range(2 * (steps - 1)):
        actions = rng.integers(0, 5, size=(n, u))
        td.set(("agents", "action"), torch.as_tensor(actions))
        out = env.step(td)["next"]
        done = out["done"][:, 0].numpy()
        assert done.tolist() == [step % (steps - 1) == steps - 2] * n
        np.testing.assert_array_equal(out["truncated"].numpy(), out["done"].numpy())
        assert not out["terminated"].any()
        for k, p in enumerate(par):
            o, r, _, tr, inf = p.step({f"uav_{i}": int(actions[k, i]) for i in range(u)})
            np.testing.assert_array_equal(out["agents", "observation"][k].numpy(), _stack(o, p))
            np.testing.assert_array_equal(
                out["agents", "reward"][k, :, 0].numpy(),
                np.float32([r[a] for a in p.possible_agents]),
            )
            np.testing.assert_array_equal(
                out["agents", "info", "throughput_bits"][k, :, 0].numpy(),
                [inf[a]["throughput_bits"] for a in p.possible_agents],
            )
            # The last state of an episode too (computed from its measurement: exact here).
            np.testing.assert_array_equal(out["state"][k].numpy(), p.state())
            assert bool(done[k]) == all(tr.values())
        if done.all():
            ends += 1
            np.testing.assert_array_equal(env.episodes, episodes)  # the ended ones
            td = env.reset(out.select("done", "terminated", "truncated").set("_reset", out["done"]))
            for k, p in enumerate(par):
                episodes[k] += n  # env k goes on to episode k + N
                o, _ = p.reset(seed=seed, options={"episode": episodes[k]})
                np.testing.assert_array_equal(td["agents", "observation"][k].numpy(), _stack(o, p))
                np.testing.assert_array_equal(td["state"][k].numpy(), p.state())
            np.testing.assert_array_equal(env.episodes, episodes)
            assert not td["done"].any()
        else:
            td = out
    assert ends == 2


def test_seed_episode_and_reproducibility() -> None:
    env = FwuavEnv(2, uavs=3, preset="quick", steps=5, seed=4, episode=10)
    first = env.reset()
    p = fwuav.parallel_env(uavs=3, preset="quick", steps=5)
    for k in range(2):
        o, _ = p.reset(seed=4, options={"episode": 10 + k})
        np.testing.assert_array_equal(first["agents", "observation"][k].numpy(), _stack(o, p))
    np.testing.assert_array_equal(env.episodes, [10, 11])
    env.set_seed(4)  # rollout's reset: episodes 10, 11 again
    torch.manual_seed(0)
    a = env.rollout(9, break_when_any_done=False)
    np.testing.assert_array_equal(a["state"][:, 0].numpy(), first["state"].numpy())
    env.set_seed(4)
    torch.manual_seed(0)
    b = env.rollout(9, break_when_any_done=False)
    assert (a == b).all()
    # 9 steps of episodes of 4: ends after steps 4 and 8, episodes 12, 13 then 14, 15.
    np.testing.assert_array_equal(env.episodes, [14, 15])
    # Without a new seed, reset() goes on to the next episodes (as VectorEnv's reset()).
    env.reset()
    np.testing.assert_array_equal(env.episodes, [16, 17])
    other = FwuavEnv(2, uavs=3, preset="quick", steps=5, seed=5, episode=10).reset()
    assert not torch.equal(other["agents", "observation"], first["agents", "observation"])


@pytest.mark.parametrize("categorical", [True, False])
def test_check_env_specs(categorical: bool) -> None:
    env = FwuavEnv(4, uavs=3, preset="quick", steps=8, seed=1, categorical_actions=categorical)
    check_env_specs(env)
    spec = env.full_action_spec["agents", "action"]
    assert spec.shape == ((4, 3) if categorical else (4, 3, 5))
    assert env.observation_spec["agents", "observation"].shape == (4, 3, 64)
    assert env.observation_spec["state"].shape == (4, 7 * 3 + 1)
    assert env.full_reward_spec["agents", "reward"].shape == (4, 3, 1)
    assert set(env.done_keys) == {"done", "terminated", "truncated"}
    assert env.reward_keys == [("agents", "reward")]
    bare = FwuavEnv(2, uavs=2, preset="quick", steps=4, state=False, info=False)
    check_env_specs(bare)
    assert "state" not in bare.reset().keys()


def test_random_rollout_truncates_at_t() -> None:
    """A few hundred steps of a random policy: done (by truncation) exactly every T - 1 steps,
    rewards and energies real, observations in their space, the energy as VectorEnv's."""
    n, u, steps, length = 4, 3, 50, 300
    env = FwuavEnv(n, uavs=u, preset="quick", steps=steps, seed=2)
    assert env.max_steps == steps - 1
    torch.manual_seed(3)
    assert env.env_seconds == 0.0
    start = time.perf_counter()
    td = env.rollout(length, break_when_any_done=False)
    wall = time.perf_counter() - start
    assert td.batch_size == (n, length)
    # The env's own seconds (reset and 300 steps) are real and a part of the rollout's wall time.
    assert 0.0 < env.env_seconds < wall
    done = td["next", "done"][..., 0]
    expected = (torch.arange(length) % (steps - 1)) == steps - 2
    assert torch.equal(done, expected.expand(n, length))
    assert torch.equal(td["next", "truncated"], td["next", "done"])
    assert not td["next", "terminated"].any()
    assert torch.isfinite(td["next", "agents", "reward"]).all()
    obs = td["next", "agents", "observation"].numpy()
    space = env.vector_env.single_observation_space
    assert ((obs >= space.low) & (obs <= space.high)).all()
    # After each end the next step starts at t = 1 of a new episode: state's t = 1 / T.
    t = td["state"][..., -1]
    assert torch.allclose(t[:, 0], torch.tensor(1 / steps))
    assert torch.allclose(td["next", "state"][..., -1][done], torch.tensor(1.0))
    after = torch.nonzero(expected).flatten() + 1
    assert torch.allclose(t[:, after[after < length]], torch.tensor(1 / steps))
    # The same actions through VectorEnv give the same energies.
    vec = fwuav.VectorEnv(n, uavs=u, preset="quick", steps=steps)
    vec.reset(seed=2)
    actions = td["agents", "action"].numpy()
    joules = np.stack([vec.step(actions[:, s])[4]["energy_j"] for s in range(length)], axis=1)
    np.testing.assert_array_equal(td["next", "agents", "info", "energy_j"][..., 0].numpy(), joules)
    assert (joules > 0).all()


def test_collector_and_partial_reset() -> None:
    try:
        from torchrl.collectors import Collector
    except ImportError:  # torchrl < 0.11
        from torchrl.collectors import SyncDataCollector as Collector

    env = FwuavEnv(2, uavs=2, preset="quick", steps=10, seed=1)
    collector = Collector(env, None, frames_per_batch=40, total_frames=80)
    batches = [b for b in collector]
    collector.shutdown()
    assert len(batches) == 2 and batches[0].batch_size == (2, 20)
    assert int(batches[0]["next", "done"].sum()) == 2 * 2  # steps 9 and 18 of each env
    from tensordict import TensorDict

    first = env.reset()
    episodes = env.episodes
    with pytest.raises(RuntimeError, match="together"):
        env.reset(TensorDict({"_reset": torch.tensor([[True], [False]])}, batch_size=[2]))
    same = env.reset(first.clone().set("_reset", torch.tensor([[False], [False]])))
    assert torch.equal(same["agents", "observation"], first["agents", "observation"])
    np.testing.assert_array_equal(env.episodes, episodes)


def test_one_hot_actions_and_scenario_state() -> None:
    """One-hot actions act as their argmax; on a scenario the last state of an episode is read
    back to float32 precision."""
    scenario = REPO / "fuzz" / "corpus" / "scenario" / "two_uavs.json"
    env = FwuavEnv(2, scenario=scenario, steps=4, seed=3, categorical_actions=False)
    par = fwuav.parallel_env(scenario=scenario, steps=4)
    td = env.reset()
    par.reset(seed=3, options={"episode": 0})
    actions = np.array([[1, 3], [2, 4]])
    for _ in range(3):
        td.set(("agents", "action"), torch.nn.functional.one_hot(torch.as_tensor(actions), 5))
        out = env.step(td)["next"]
        par.step({"uav_0": 1, "uav_1": 3})
        np.testing.assert_allclose(out["state"][0].numpy(), par.state(), rtol=1e-6, atol=1e-7)
        td = out
    assert out["done"].all()

"""examples/python/sb3_ppo.py: the SB3 VecEnv over SuperSuit marks fwuav's time-limit ends as
truncations (so SB3 bootstraps) with the episode's last observation, seeds copy i with seed + i,
and the --smoke run trains and evaluates through fwuav.evaluate."""

from __future__ import annotations

import math
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("supersuit")

import fwuav  # noqa: E402
from conftest import load_example  # noqa: E402


@pytest.fixture(scope="module")
def sb3_ppo() -> ModuleType:
    return load_example("sb3_ppo")


def test_truncations_marked_with_last_observation(sb3_ppo: ModuleType) -> None:
    uavs, copies, steps, seed = 3, 2, 5, 11
    venv = sb3_ppo.make_vec_env(uavs, copies, seed, steps=steps)
    assert venv.num_envs == copies * uavs
    par = [fwuav.parallel_env(uavs=uavs, preset="quick", steps=steps) for _ in range(copies)]
    obs = venv.reset()
    for c, p in enumerate(par):  # copy c flies seed + c
        o, _ = p.reset(seed=seed + c, options={"episode": 0})
        np.testing.assert_array_equal(obs[c * uavs : (c + 1) * uavs], [o[a] for a in p.agents])
    rng = np.random.default_rng(0)
    for step in range(2 * (steps - 1)):
        actions = rng.integers(0, 5, size=copies * uavs)
        venv.step_async(actions)
        obs, rewards, dones, infos = venv.step_wait()
        end = step % (steps - 1) == steps - 2
        assert dones.tolist() == [end] * venv.num_envs
        for c, p in enumerate(par):
            o, r, _, _, _ = p.step({f"uav_{i}": int(actions[c * uavs + i]) for i in range(uavs)})
            np.testing.assert_allclose(
                rewards[c * uavs : (c + 1) * uavs], [r[a] for a in p.possible_agents], rtol=1e-6
            )
            for i, a in enumerate(p.possible_agents):
                info = infos[c * uavs + i]
                if end:
                    assert info["TimeLimit.truncated"] is True
                    np.testing.assert_array_equal(info["terminal_observation"], o[a])
                else:
                    assert "TimeLimit.truncated" not in info
            if end:
                o, _ = p.reset()  # the next episode of the same seed, as SuperSuit's reset
            np.testing.assert_array_equal(
                obs[c * uavs : (c + 1) * uavs], [o[a] for a in p.possible_agents]
            )
    # SB3's seeding goes to the next reset: copy c on seed 5 + c.
    venv.seed(5)
    obs = venv.reset()
    o, _ = par[1].reset(seed=6, options={"episode": 0})
    np.testing.assert_array_equal(obs[uavs:], [o[a] for a in par[1].possible_agents])


def test_smoke_run(sb3_ppo: ModuleType, tmp_path: Path) -> None:
    import torch

    threads = torch.get_num_threads()
    try:
        result = sb3_ppo.main(["--smoke", "--uavs", "2", "--out", str(tmp_path / "ppo")])
    finally:
        torch.set_num_threads(threads)  # main sets 1
    assert result["agent_steps"] == 2 * 20 * 2 * 2 and result["eval_episodes"] == 2
    assert math.isfinite(result["norm_ee"]) and result["norm_ee"] > 0
    csv = (tmp_path / "ppo" / "episodes.csv").read_text().splitlines()
    assert csv[0].startswith("episode,strategy,uavs,users,")
    assert [line.split(",")[:3] for line in csv[1:]] == [
        ["0", "sb3-ppo", "2"],
        ["1", "sb3-ppo", "2"],
    ]

"""experiments/marl.py's Stable-Baselines3 training (sb3-ppo): shared-parameter PPO over
SuperSuit's vector env of fwuav.parallel_env copies, each flying its own episodes of the
training seed, their totals handed to a fwuav.TrainingLog, the policy for fwuav.evaluate
through examples/python/sb3_ppo.py's SB3Policy."""

from __future__ import annotations

import os
import sys
import time
from typing import Any

from marl_common import PRESET, REPO, SB3, Progress, train_seed
from marl_configs import apply_settings, sb3_defaults
from marl_plan import Plan


def load_sb3_example() -> Any:
    """examples/python/sb3_ppo.py as a module (its TruncationVecEnv and SB3Policy)."""
    import importlib.util

    path = os.path.join(REPO, "examples", "python", "sb3_ppo.py")
    spec = importlib.util.spec_from_file_location("fwuav_sb3_ppo_example", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def episode_trials_class() -> Any:
    """EpisodeTrials (needs pettingzoo): see its docstring."""
    from pettingzoo.utils import BaseParallelWrapper

    class EpisodeTrials(BaseParallelWrapper):  # type: ignore[misc]
        """A fwuav.parallel_env that flies episodes i, i + C, i + 2 C, ... of one seed, copy i
        of C (SuperSuit's concat_vec_envs resets copy i with seed + i: i is read from it), as
        BenchMARL's envs do; and puts each finished episode's (episode, bits, joules), summed
        over its measurements, into the first agent's info of its last step
        ("fwuav_episode")."""

        def __init__(self, env: Any, seed: int, copies: int) -> None:
            super().__init__(env)
            self.base, self.copies = seed, copies
            self.episode = -1
            self.totals = [0.0, 0.0]

        def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> Any:
            if seed is not None:
                i = seed - self.base
                if not 0 <= i < self.copies:
                    raise ValueError("seed %d: not a copy of seed %d" % (seed, self.base))
                self.episode = i
            elif self.episode < 0:
                raise ValueError("EpisodeTrials: the first reset needs the copy's seed")
            else:
                self.episode += self.copies
            obs, infos = self.env.reset(seed=self.base, options={"episode": self.episode})
            self.totals = [
                sum(i["throughput_bits"] for i in infos.values()),
                sum(i["energy_j"] for i in infos.values()),
            ]
            return obs, infos

        def step(self, actions: Any) -> Any:
            obs, rewards, terms, truncs, infos = self.env.step(actions)
            self.totals[0] += sum(i["throughput_bits"] for i in infos.values())
            self.totals[1] += sum(i["energy_j"] for i in infos.values())
            if all(terms.values()) or all(truncs.values()):
                first = self.env.possible_agents[0]
                infos[first]["fwuav_episode"] = (self.episode, *self.totals)
            return obs, rewards, terms, truncs, infos

    return EpisodeTrials


def train_sb3(plan: Plan, u: int, k: int, folder: str, name: str) -> Any:
    """Trains shared-parameter PPO (SB3 over SuperSuit); returns (policy, settings, record)."""
    import supersuit as ss
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    import fwuav

    example = load_sb3_example()
    args = sb3_defaults(plan)
    apply_settings(plan, SB3, {"sb3": args})
    copies, net_arch = int(args.pop("copies")), args.pop("net_arch")
    if net_arch is not None:
        args["policy_kwargs"] = dict(args.get("policy_kwargs") or {}, net_arch=net_arch)
    overrides = plan.env_overrides(SB3)
    seed = train_seed(k)
    env = episode_trials_class()(
        fwuav.parallel_env(uavs=u, steps=plan.horizon, preset=PRESET, overrides=overrides),
        seed,
        copies,
    )
    markov = ss.pettingzoo_env_to_vec_env_v1(env)
    concat = ss.concat_vec_envs_v1(markov, copies, num_cpus=0, base_class="gymnasium")
    venv = example.TruncationVecEnv(concat, seed=seed)
    train_log = fwuav.TrainingLog(
        folder, name, uavs=u, seed=seed, preset=PRESET, overrides=overrides, steps=plan.horizon
    )
    budget = plan.frames() * u
    progress = Progress("%s U = %d seed %d" % (name, u, k), budget, "agent-steps")
    spent = [0.0, 0]

    class LogEpisodes(BaseCallback):  # type: ignore[misc]
        def _on_step(self) -> bool:
            ended = [i["fwuav_episode"] for i in self.locals["infos"] if "fwuav_episode" in i]
            if ended:
                start = time.perf_counter()
                for episode, bits, joules in sorted(ended):
                    train_log.add(episode, bits, joules)
                spent[0] += time.perf_counter() - start
                spent[1] += len(ended)
            return True

        def _on_rollout_start(self) -> None:  # the last rollout collected and learnt
            if self.num_timesteps:
                progress.update(self.num_timesteps)

    model = PPO("MlpPolicy", venv, seed=seed, device="cpu", verbose=0, **args)
    start = time.time()
    model.learn(total_timesteps=budget, callback=LogEpisodes())
    wall = time.time() - start
    progress.update(int(model.num_timesteps))
    model.save(os.path.join(folder, "sb3-ppo.zip"))
    agent_steps = int(model.num_timesteps)
    record = {
        "train_wall_s": wall,
        "log_s": spent[0],
        "train_s": wall - spent[0],
        "env_steps": agent_steps // u,
        "agent_steps": agent_steps,
        "training_episodes": spent[1],
    }
    settings = {
        "library": "stable-baselines3",
        "policy": "MlpPolicy",
        "sb3": dict(args, copies=copies, net_arch=net_arch),
        "vec_env": "supersuit pettingzoo_env_to_vec_env_v1 + concat_vec_envs_v1 (num_cpus=0) + "
        "examples/python/sb3_ppo.py TruncationVecEnv",
    }
    return example.SB3Policy(model), settings, record

#!/usr/bin/env python3
"""Shared-parameter PPO (Stable-Baselines3) on fwuav, through SuperSuit (PettingZoo's route).

Every UAV of every copy of ``fwuav.parallel_env`` is one SB3 env: SuperSuit's
``pettingzoo_env_to_vec_env_v1`` makes the U agents of a parallel_env U envs of one vector env,
``concat_vec_envs_v1`` stacks ``--copies`` of it (copy i flies episodes 0, 1, ... of seed
``--seed`` + i), and one PPO policy acts for all of them (parameters shared by every UAV, each
acting on its own observation). :class:`TruncationVecEnv` replaces SuperSuit's SB3 adapter by
one that keeps the time-limit ends: fwuav's episodes end by truncation after T - 1 steps, which
SuperSuit folds into ``dones`` without ``TimeLimit.truncated``, so SB3 would take them as
terminal and not bootstrap from the last observation.

Then the greedy fleet (``deterministic=True``) flies the trials of ``fwuav evaluate --seed
--eval-seed`` through ``fwuav.evaluate`` (normalised to min-radius on each trial, as the CLI),
written to OUT/episodes.csv under strategy "sb3-ppo" with ``--out``.

    PYTHONPATH=build/release/python python examples/python/sb3_ppo.py --uavs 4 \\
        --timesteps 400000 --out runs/sb3-ppo
    ... --smoke    # a few hundred steps: what scripts/marl_smoke.sh runs

``--timesteps`` counts agent-steps (SB3 steps each of the copies x U envs once per env step):
one episode of one trial is U (T - 1) of them. Prints one JSON line (means over the evaluation
trials).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
import supersuit as ss
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

import fwuav

NAME = "sb3-ppo"


class TruncationVecEnv(VecEnvWrapper):  # type: ignore[misc]
    """An SB3 ``VecEnv`` over SuperSuit's (gymnasium-style) concatenated vector env that marks
    time-limit ends: on a step where an env's episode ended by truncation (and not by
    termination) its info gets ``TimeLimit.truncated = True`` beside SuperSuit's
    ``terminal_observation``, so SB3 bootstraps from that observation's value.

    ``seed(s)`` (which SB3 calls with the model's seed) applies at the next ``reset``: copy i
    of the parallel env then starts on episode 0 of seed s + i."""

    def __init__(self, venv: Any, seed: int | None = None) -> None:
        super().__init__(venv, venv.observation_space, venv.action_space)
        self._seed = seed
        self.reset_infos: list[dict[str, Any]] = []

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        self._seed = seed
        return [None if seed is None else seed + i for i in range(self.num_envs)]

    def reset(self) -> np.ndarray:
        obs, self.reset_infos = self.venv.reset(seed=self._seed)
        self._seed = None
        return np.asarray(obs)

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(actions)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, terminations, truncations, infos = self.venv.step_wait()
        terminated = np.asarray(terminations, dtype=bool)
        truncated = np.asarray(truncations, dtype=bool)
        dones = terminated | truncated
        for i in np.flatnonzero(dones):
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        return np.asarray(obs), np.asarray(rewards, dtype=np.float32), dones, list(infos)

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * self.num_envs

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        if attr_name == "render_mode":
            return [None] * self.num_envs
        return [getattr(self.venv, attr_name)] * self.num_envs


def make_vec_env(
    uavs: int,
    copies: int,
    seed: int,
    steps: int | None = None,
    preset: str | None = "quick",
    overrides: dict[str, Any] | None = None,
) -> VecEnv:
    """``copies`` x U SB3 envs: the agents of ``copies`` fwuav.parallel_envs."""
    env = fwuav.parallel_env(uavs=uavs, steps=steps, preset=preset, overrides=overrides)
    markov = ss.pettingzoo_env_to_vec_env_v1(env)
    concat = ss.concat_vec_envs_v1(markov, copies, num_cpus=0, base_class="gymnasium")
    return TruncationVecEnv(concat, seed=seed)


class SB3Policy:
    """A trained SB3 model as a fwuav policy: ``act(agent, observation) -> int``, greedy."""

    def __init__(self, model: PPO) -> None:
        self.model = model

    def act(self, agent: str, observation: np.ndarray) -> int:
        action, _ = self.model.predict(observation, deterministic=True)
        return int(action)


def evaluate(policy: SB3Policy, args: argparse.Namespace) -> list[dict[str, Any]]:
    """The policy on the CLI's evaluation trials (episode k = trial k of --eval-seed)."""
    kwargs: dict[str, Any] = dict(
        uavs=args.uavs,
        episodes=args.eval_episodes,
        seed=args.eval_seed,
        name=NAME,
        out=args.out,
        preset=args.preset,
        steps=args.steps,
    )
    try:
        evaluate_fn = fwuav.evaluate
    except AttributeError:
        evaluate_fn = None
    if evaluate_fn is not None:
        rows: list[dict[str, Any]] = evaluate_fn(policy, **kwargs)
        return rows
    return _evaluate_parallel(policy, args)  # an fwuav without fwuav.evaluate


def _evaluate_parallel(policy: SB3Policy, args: argparse.Namespace) -> list[dict[str, Any]]:
    """Without fwuav.evaluate: the trials through parallel_env, episodes.csv's columns that
    need no min-radius reference (the norm_* columns are nan)."""
    env = fwuav.parallel_env(uavs=args.uavs, steps=args.steps, preset=args.preset)
    rows = []
    for k in range(args.eval_episodes):
        obs, infos = env.reset(seed=args.eval_seed, options={"episode": k})
        bits = sum(i["throughput_bits"] for i in infos.values())
        joules = sum(i["energy_j"] for i in infos.values())
        users = sum(i["users_served"] for i in infos.values())
        while env.agents:
            actions = {a: policy.act(a, obs[a]) for a in env.agents}
            obs, _, _, _, infos = env.step(actions)
            bits += sum(i["throughput_bits"] for i in infos.values())
            joules += sum(i["energy_j"] for i in infos.values())
        nan = math.nan
        rows.append(
            dict(episode=k, strategy=NAME, uavs=args.uavs, users=users, throughput_bits=bits,
                 energy_j=joules, ee_bits_per_j=bits / joules, norm_ee=nan,
                 norm_throughput=nan, norm_energy=nan)
        )  # fmt: skip
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        cols = list(rows[0])
        with open(os.path.join(args.out, "episodes.csv"), "w") as f:
            f.write(",".join(cols) + "\n")
            for r in rows:
                f.write(
                    ",".join("%.17g" % v if isinstance(v, float) else str(v) for v in r.values())
                )
                f.write("\n")
    return rows


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--seed", type=int, default=1, help="training seed (trials, torch, numpy)")
    p.add_argument("--uavs", type=int, default=4)
    p.add_argument("--steps", type=int, default=None, help="T (the preset's: 250 in quick)")
    p.add_argument("--preset", default="quick")
    p.add_argument("--copies", type=int, default=4, help="parallel_envs (x U SB3 envs)")
    p.add_argument("--timesteps", type=int, default=400_000, help="agent-steps to train")
    p.add_argument("--n-steps", type=int, default=250, help="PPO rollout per SB3 env")
    p.add_argument("--batch-size", type=int, default=250)
    p.add_argument("--n-epochs", type=int, default=10)
    p.add_argument(
        "--gamma",
        type=float,
        default=0.9,
        help="PPO's discount: this example's own choice (the C++ DDQN's ddqn.discount is 0.1)",
    )
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--eval-seed", type=int, default=424242, help="held-out trials' seed")
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--out", default=None, help="write OUT/episodes.csv (and config.json)")
    p.add_argument(
        "--torch-threads", type=int, default=1, help="torch.set_num_threads (small networks)"
    )
    p.add_argument("--smoke", action="store_true", help="a few hundred steps, for CI")
    args = p.parse_args(argv)
    if args.smoke:
        args.steps, args.copies, args.n_steps, args.batch_size, args.n_epochs = 11, 2, 20, 40, 1
        args.timesteps, args.eval_episodes = 2 * 20 * 2 * args.uavs, 2
    return args


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    args = parse_args(argv)
    torch.set_num_threads(args.torch_threads)
    start = time.time()
    venv = make_vec_env(args.uavs, args.copies, args.seed, args.steps, args.preset)
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=args.n_steps,
        batch_size=args.batch_size,
        n_epochs=args.n_epochs,
        gamma=args.gamma,
        learning_rate=args.lr,
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    model.learn(total_timesteps=args.timesteps)
    train_s = time.time() - start
    rows = evaluate(SB3Policy(model), args)
    result = {
        "strategy": NAME,
        "seed": args.seed,
        "uavs": args.uavs,
        "agent_steps": int(model.num_timesteps),
        "train_s": round(train_s, 1),
        "eval_episodes": len(rows),
        "ee_bits_per_j": float(np.mean([r["ee_bits_per_j"] for r in rows])),
        "norm_ee": float(np.mean([r["norm_ee"] for r in rows])),
    }
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main(sys.argv[1:])

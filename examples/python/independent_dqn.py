#!/usr/bin/env python3
"""Independent DQN on fwuav, CleanRL-style: one file, one Q-network per UAV, PyTorch.

Trains over fwuav.VectorEnv (N trials stepped in C++ threads; each UAV sees its stacked state
with the neighbours' previous actions and gets the paper's local reward), then evaluates the
greedy fleet with fwuav.evaluate on held-out trials (a seed never trained on: the trials of
`fwuav evaluate --seed 424242`) beside the energy-saving orbit, each trial normalised to the
min-radius orbit on the same trial, as `fwuav simulate` does.

    .venv/bin/python examples/python/independent_dqn.py --seed 1
    ... --smoke    # a few seconds: what CI runs
    ... --out DIR  # also DIR/training.csv (fwuav.TrainingLog) and DIR/episodes.csv
                   # (fwuav.evaluate), under the strategy name "independent-dqn"

With `--out runs/py/u02/independent-dqn` beside `fwuav simulate --strategy all --uavs 2
--episodes 20 --seed 424242 --out runs/py/u02`, `fwuav report runs/py` draws the learner beside
the heuristics (Figs. 3-6, the sweep table, its claims rows).

Prints one JSON line: {"seed", "dqn_norm_ee", "energy_saving_norm_ee", ...} (means over the
evaluation trials, and per trial). With the defaults (U = 2, T = 250, 8 envs, 60 000 env
steps, one torch and one VectorEnv thread) over three training seeds: README's "Learning from
Python" table, generated from docs/data/python-dqn/ (experiments/python_dqn.sh).
"""

from __future__ import annotations

import argparse
import json
import random
import time

import numpy as np
import torch
import torch.nn as nn

import fwuav

NAME = "independent-dqn"


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=1, help="training seed (env, torch, numpy)")
    p.add_argument("--uavs", type=int, default=2)
    p.add_argument("--steps", type=int, default=250, help="T: measurements per episode")
    p.add_argument("--num-envs", type=int, default=8)
    p.add_argument("--threads", type=int, default=1, help="VectorEnv's C++ worker threads")
    p.add_argument("--total-steps", type=int, default=60_000, help="env steps (all envs)")
    p.add_argument("--learning-starts", type=int, default=2_000)
    p.add_argument("--buffer-size", type=int, default=100_000)
    p.add_argument("--batch-size", type=int, default=128)
    p.add_argument("--gamma", type=float, default=0.9)
    p.add_argument("--lr", type=float, default=5e-4)
    p.add_argument("--target-period", type=int, default=250, help="updates between target syncs")
    p.add_argument("--eps-start", type=float, default=1.0)
    p.add_argument("--eps-end", type=float, default=0.02)
    p.add_argument("--eps-fraction", type=float, default=0.5)
    p.add_argument("--eval-seed", type=int, default=424242, help="held-out trials' seed")
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--out", help="write training.csv and episodes.csv (for fwuav report) here")
    p.add_argument("--smoke", action="store_true", help="tiny run for CI")
    args = p.parse_args()
    if args.smoke:
        args.steps, args.total_steps, args.learning_starts = 20, 1_200, 200
        args.eval_episodes, args.num_envs = 2, 4
    return args


class QNetwork(nn.Module):
    def __init__(self, obs_size: int, actions: int = 5) -> None:
        super().__init__()
        self.net = nn.Sequential(
            nn.Linear(obs_size, 128),
            nn.ReLU(),
            nn.Linear(128, 128),
            nn.ReLU(),
            nn.Linear(128, actions),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x)


class GreedyFleet:
    """The trained fleet as a fwuav policy: ``act(agent, observation) -> int`` (greedy), from
    the learners' start (no ``start`` attribute)."""

    def __init__(self, qs: list[QNetwork]) -> None:
        self.qs = qs

    def act(self, agent: str, observation: np.ndarray) -> int:
        with torch.no_grad():
            return int(self.qs[int(agent[4:])](torch.from_numpy(observation)).argmax())


class Replay:
    """A FIFO of transitions for one agent."""

    def __init__(self, size: int, obs_size: int) -> None:
        self.obs = np.zeros((size, obs_size), np.float32)
        self.next_obs = np.zeros((size, obs_size), np.float32)
        self.actions = np.zeros(size, np.int64)
        self.rewards = np.zeros(size, np.float32)
        self.size, self.pos, self.full = size, 0, False

    def add(self, obs, actions, rewards, next_obs) -> None:
        for o, a, r, n in zip(obs, actions, rewards, next_obs, strict=False):
            self.obs[self.pos], self.actions[self.pos] = o, a
            self.rewards[self.pos], self.next_obs[self.pos] = r, n
            self.pos = (self.pos + 1) % self.size
            self.full = self.full or self.pos == 0

    def sample(self, batch: int, rng: np.random.Generator) -> tuple[torch.Tensor, ...]:
        idx = rng.integers(0, self.size if self.full else self.pos, batch)
        return (
            torch.from_numpy(self.obs[idx]),
            torch.from_numpy(self.actions[idx]),
            torch.from_numpy(self.rewards[idx]),
            torch.from_numpy(self.next_obs[idx]),
        )


class EpisodeTotals:
    """Per env: the running throughput and energy of its episode (from the infos) and the
    exploration rate at its start, handed to the training log when the episode ends."""

    def __init__(self, infos: dict, eps: float, log: fwuav.TrainingLog | None) -> None:
        self.log = log
        self.start(infos, eps)

    def start(self, infos: dict, eps: float) -> None:
        self.episodes = infos["episode"].copy()
        self.bits = infos["throughput_bits"].sum(axis=1)
        self.joules = infos["energy_j"].sum(axis=1)
        self.eps = eps

    def step(self, infos: dict, truncated: np.ndarray, eps: float) -> None:
        self.bits += infos["throughput_bits"].sum(axis=1)
        self.joules += infos["energy_j"].sum(axis=1)
        if truncated.any():  # all envs end together (every episode has T measurements)
            if self.log is not None:
                for n, k in enumerate(self.episodes):
                    self.log.add(int(k), self.bits[n], self.joules[n], epsilon=self.eps)
            self.start(infos["reset_info"], eps)


def evaluate(qs: list[QNetwork], args: argparse.Namespace) -> dict:
    """Normalised EE of the greedy fleet and of the energy-saving orbit on held-out trials."""
    trials = dict(uavs=args.uavs, episodes=args.eval_episodes, seed=args.eval_seed)
    dqn = fwuav.evaluate(GreedyFleet(qs), **trials, steps=args.steps, name=NAME, out=args.out)
    saving = fwuav.evaluate(
        fwuav.policies.energy_saving(), **trials, steps=args.steps, name="energy-saving-py"
    )
    return {
        "dqn_norm_ee": float(np.mean([r["norm_ee"] for r in dqn])),
        "energy_saving_norm_ee": float(np.mean([r["norm_ee"] for r in saving])),
        "dqn_per_trial": [r["norm_ee"] for r in dqn],
        "energy_saving_per_trial": [r["norm_ee"] for r in saving],
    }


def main() -> None:
    args = parse_args()
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    rng = np.random.default_rng(args.seed)
    start = time.time()

    envs = fwuav.VectorEnv(args.num_envs, uavs=args.uavs, steps=args.steps, threads=args.threads)
    obs_size = envs.single_observation_space.shape[0]
    qs = [QNetwork(obs_size) for _ in range(args.uavs)]
    targets = [QNetwork(obs_size) for _ in range(args.uavs)]
    for q, t in zip(qs, targets, strict=False):
        t.load_state_dict(q.state_dict())
    optims = [torch.optim.Adam(q.parameters(), lr=args.lr) for q in qs]
    buffers = [Replay(args.buffer_size, obs_size) for _ in range(args.uavs)]

    # Training trials: seed 1000 + seed, never the evaluation seed.
    train_seed = 1000 + args.seed
    log = None
    if args.out:
        log = fwuav.TrainingLog(args.out, NAME, uavs=args.uavs, seed=train_seed, steps=args.steps)
    obs, infos = envs.reset(seed=train_seed)
    totals = EpisodeTotals(infos, args.eps_start, log)
    updates, iterations = 0, args.total_steps // args.num_envs
    for it in range(iterations):
        done_fraction = it * args.num_envs / (args.eps_fraction * args.total_steps)
        eps = max(args.eps_end, args.eps_start + (args.eps_end - args.eps_start) * done_fraction)
        with torch.no_grad():
            greedy = np.stack(
                [qs[i](torch.from_numpy(obs[:, i])).argmax(1).numpy() for i in range(args.uavs)],
                axis=1,
            )
        explore = rng.random(greedy.shape) < eps
        actions = np.where(explore, rng.integers(0, 5, greedy.shape), greedy)
        next_obs, rewards, _, truncs, infos = envs.step(actions)
        totals.step(infos, truncs, eps)
        final = infos["final_obs"]  # the true next observation, also where an episode ended
        for i in range(args.uavs):
            buffers[i].add(obs[:, i], actions[:, i], rewards[:, i], final[:, i])
        obs = next_obs
        if it * args.num_envs < args.learning_starts:
            continue
        for i in range(args.uavs):  # one double-DQN update per agent per vector step
            o, a, r, n = buffers[i].sample(args.batch_size, rng)
            with torch.no_grad():
                best = qs[i](n).argmax(1, keepdim=True)
                target = r + args.gamma * targets[i](n).gather(1, best).squeeze(1)
            q = qs[i](o).gather(1, a.unsqueeze(1)).squeeze(1)
            loss = nn.functional.smooth_l1_loss(q, target)
            optims[i].zero_grad()
            loss.backward()
            optims[i].step()
        updates += 1
        if updates % args.target_period == 0:
            for q, t in zip(qs, targets, strict=False):
                t.load_state_dict(q.state_dict())

    train_s = time.time() - start
    result = evaluate(qs, args)
    result.update(
        seed=args.seed,
        uavs=args.uavs,
        total_steps=args.total_steps,
        train_episodes=log.episodes if log is not None else None,
        train_seconds=round(train_s, 1),
        seconds=round(time.time() - start, 1),
        torch=torch.__version__,
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()

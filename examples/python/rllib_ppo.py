#!/usr/bin/env python3
"""Shared-parameter PPO (RLlib, new API stack) on fwuav, through RLlib's PettingZoo wrapper.

The env registered with ``ray.tune.registry.register_env`` is RLlib's
``ParallelPettingZooEnv`` over ``fwuav.parallel_env`` (:class:`FwuavRLlibEnv`, which only
renumbers the trials of remote env runners); every UAV maps to one RLModule, "shared"
(parameters shared by every UAV, each acting on its own observation). The
``MultiAgentEnvRunner`` steps ``--copies`` such envs side by side (a gymnasium sync vector of
them: ``num_envs_per_env_runner``); sub-env i is reset once with seed ``--seed`` + i and then
without a seed, so copy i flies episodes 0, 1, ... of seed ``--seed`` + i, as
examples/python/sb3_ppo.py's copies do. fwuav's episodes end by truncation after T - 1 steps
(terminated False), which RLlib's learner connector (AddOneTsToEpisodesAndTruncate, then
GAE) bootstraps from the last observation's value: no wrapper is needed for that here.
Training runs without Tune: ``config.build_algo()``, then ``algo.train()`` until the budget
is spent, one progress line per iteration on stderr. PPO's settings are sb3_ppo.py's
options (rollout, minibatch, epochs, discount, learning rate) and, where RLlib's defaults
differ, SB3's defaults (64-64 tanh MLPs, separate policy and value networks, GAE lambda 0.95,
clip 0.2, no KL penalty, value loss x 0.5, gradient norm clipped at 0.5), so that the two
examples train nearly the same PPO: RLlib keeps its value-loss clip (10, far above these
returns), its initialisation and its standardisation of the advantages over the train batch
(SB3: per minibatch).

Then the greedy fleet (the RLModule's ``forward_inference``, argmax of the action logits:
what RLlib's own ``explore=False`` sampling does) flies the trials of ``fwuav evaluate --seed
--eval-seed`` through ``fwuav.evaluate`` (normalised to min-radius on each trial, as the CLI),
written to OUT/episodes.csv under strategy "rllib-ppo" with ``--out``, with OUT/config.json
(fwuav.evaluate's, plus ``run.rllib``: the settings, budget, seeds and library versions) and
OUT/timing.json (wall seconds of ray's start, of building the algorithm, of training and of
the evaluation; env and agent steps per second of training; the CPU model).

    .venv-rllib/bin/python examples/python/rllib_ppo.py --uavs 4 --timesteps 400000 \\
        --out runs/rllib-ppo
    ... --smoke    # U = 2, T = 11, 160 agent-steps: what scripts/rllib_smoke.sh runs

Budget: ``--timesteps`` counts agent-steps, as sb3_ppo.py's does (one episode of one trial is
U (T - 1) of them). RLlib counts env steps (``count_steps_by = "env_steps"``, its default:
one step of one parallel_env, all U agents acting) for the rollout (``--n-steps`` per copy,
``rollout_fragment_length``) and the train batch (``--copies`` x ``--n-steps`` env steps per
env runner), and agent steps per agent (U per env step here). Training stops after the first
iteration at which the agent-steps sampled reach ``--timesteps`` (as SB3 stops after the
first rollout that reaches it). ``--batch-size`` (the PPO minibatch) counts agent-steps: rows
of the shared module's batch.

Env runners: ``--env-runners 0`` (the default) samples in the driver's process, beside the
learner: the env is cheap (about 0.1 ms a step at U = 6, a fraction of RLlib's own work per
step in its connectors and module inference), and remote runners (ray actors; at most 2:
``ray.init(num_cpus=2)``) add seconds of start-up and the transfer of episodes between
processes. With N > 0 the train batch is N times larger (``--copies`` x ``--n-steps`` per
runner), and ray's runner w (1..N) seeds its sub-env i with ``--seed`` + w + i, which
:class:`FwuavRLlibEnv` renumbers as copy (w - 1) ``--copies`` + i, so no two sub-envs fly
the same trials.

Seeds: ``--seed`` seeds torch, numpy and Python's random (here and, through
``config.debugging(seed=...)``, in RLlib's env runners and learner) and the training trials;
the evaluation trials (``--eval-seed``) are drawn from another seed. Run as a script without
PYTHONHASHSEED, the file re-executes itself with PYTHONHASHSEED=0: RLlib orders agents by
sets of their IDs, so without a fixed hash seed two runs of the same ``--seed`` differ;
with it they repeat (recorded in config.json). Bad input (an unknown option, a value out of
range, a configuration fwuav refuses): one line on stderr, exit status 2, before ray starts.
Prints one JSON line (means over the evaluation trials).
"""

# ruff: noqa: E402 (the re-exec below comes before the imports of ray and torch)
from __future__ import annotations

import os
import sys

if __name__ == "__main__" and os.environ.get("PYTHONHASHSEED") is None:
    # RLlib orders a multi-agent episode's agents by a set of their IDs (MultiAgentEpisode
    # .agent_ids, e.g. in cut()): the rows of its batches, hence which agent draws which
    # random number, follow the process's string hashes. A fixed hash seed (inherited by ray's
    # workers) makes --seed decide the run.
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, sys.orig_argv)

import argparse
import importlib.metadata
import json
import logging
import math
import time
import warnings
from collections.abc import Mapping, Sequence
from typing import Any, NoReturn

import numpy as np
import ray
import torch
from ray.rllib.algorithms.algorithm import Algorithm
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
from ray.rllib.core.rl_module.rl_module import RLModule, RLModuleSpec
from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv
from ray.rllib.utils.metrics import (
    ENV_RUNNER_RESULTS,
    EPISODE_RETURN_MEAN,
    NUM_AGENT_STEPS_SAMPLED_LIFETIME,
    NUM_ENV_STEPS_SAMPLED_LIFETIME,
)
from ray.tune.registry import register_env

import fwuav

NAME = "rllib-ppo"
POLICY = "shared"  # the one RLModule every UAV maps to
ENV = "fwuav_parallel"  # the name the env creator is registered under
PROG = "rllib_ppo"
RAY_CPUS = 2
# SB3's PPO defaults where RLlib's differ (RLlib's: 256-256, lambda 1.0, clip 0.3, KL
# penalty 0.2, value loss x 1.0, no gradient clipping).
HIDDEN = [64, 64]
SB3_LIKE = dict(
    lambda_=0.95,
    clip_param=0.2,
    use_kl_loss=False,
    vf_loss_coeff=0.5,
    entropy_coeff=0.0,
    grad_clip=0.5,
    grad_clip_by="global_norm",
)
VERSIONED = ("ray", "torch", "gymnasium", "pettingzoo", "numpy", "fwuav")


class FwuavRLlibEnv(ParallelPettingZooEnv):  # type: ignore[misc,unused-ignore]
    """RLlib's ``ParallelPettingZooEnv`` over a ``fwuav.parallel_env`` that renumbers the
    trials of remote env runners: runner w (1, 2, ...) resets its sub-env i with seed base +
    w + i (ray's seed of the worker plus the vector index), flown as seed base + (w - 1)
    ``copies`` + i instead. Worker 0 (the local runner, the default) passes its seeds
    through unchanged."""

    def __init__(self, env: Any, copies: int = 1, worker_index: int = 0) -> None:
        super().__init__(env)  # type: ignore[no-untyped-call,unused-ignore]
        self.copies, self.worker_index = copies, worker_index

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[Any, Any], dict[Any, Any]]:
        if seed is not None and self.worker_index > 0:
            seed += (self.worker_index - 1) * self.copies - self.worker_index
        obs, infos = super().reset(seed=seed, options=options)
        return obs, infos


def make_env(env_config: Mapping[str, Any]) -> FwuavRLlibEnv:
    """The env creator registered as ENV: `env_config` (RLlib's EnvContext: a dict with the
    runner's ``worker_index``) holds parallel_env's uavs, steps, preset, overrides, and the
    number of copies per runner."""
    env = fwuav.parallel_env(
        uavs=env_config["uavs"],
        steps=env_config.get("steps"),
        preset=env_config.get("preset"),
        overrides=env_config.get("overrides"),
    )
    worker = int(getattr(env_config, "worker_index", 0) or 0)
    return FwuavRLlibEnv(env, int(env_config.get("copies", 1)), worker)


def register() -> None:
    """Registers the env creator as ENV (``ray.tune.registry.register_env``). When this file is
    imported as a module (by a test, or a driver that loads it from its path) rather than run,
    remote env runners could not import it: its functions are then pickled by value."""
    if __name__ != "__main__" and __name__ in sys.modules:
        from ray import cloudpickle

        by_value = cloudpickle.register_pickle_by_value
        by_value(sys.modules[__name__])  # type: ignore[no-untyped-call,unused-ignore]
    register_env(ENV, make_env)


def shared_policy(agent_id: Any, episode: Any = None, **kwargs: Any) -> str:
    """RLlib's policy_mapping_fn: every agent to the one module."""
    return POLICY


def env_config(args: argparse.Namespace) -> dict[str, Any]:
    return dict(uavs=args.uavs, steps=args.steps, preset=args.preset, copies=args.copies)


def train_batch_env_steps(args: argparse.Namespace) -> int:
    """The train batch, in env steps: ``--copies`` x ``--n-steps`` per env runner."""
    return int(args.copies * args.n_steps * max(args.env_runners, 1))


def ppo_settings(args: argparse.Namespace) -> dict[str, Any]:
    """PPOConfig.training's arguments."""
    return dict(
        train_batch_size_per_learner=train_batch_env_steps(args),
        minibatch_size=args.batch_size,
        num_epochs=args.n_epochs,
        gamma=args.gamma,
        lr=args.lr,
        **SB3_LIKE,
    )


def build_config(args: argparse.Namespace) -> PPOConfig:
    """The PPOConfig: the registered env, ``--copies`` sub-envs of ``--n-steps`` per runner, one
    shared RLModule, a local learner, seeded."""
    model = DefaultModelConfig(fcnet_hiddens=HIDDEN, fcnet_activation="tanh", vf_share_layers=False)
    return (
        PPOConfig()  # type: ignore[no-untyped-call,unused-ignore]
        .environment(ENV, env_config=env_config(args))
        .framework("torch")
        .env_runners(
            num_env_runners=args.env_runners,
            num_envs_per_env_runner=args.copies,
            rollout_fragment_length=args.n_steps,
        )
        .learners(num_learners=0)
        .multi_agent(policies={POLICY}, policy_mapping_fn=shared_policy)
        .rl_module(
            rl_module_spec=MultiRLModuleSpec(
                rl_module_specs={POLICY: RLModuleSpec(model_config=model)}
            )
        )
        .training(**ppo_settings(args))
        .debugging(seed=args.seed, log_level="ERROR", log_sys_usage=False)
        .fault_tolerance(restart_failed_env_runners=False)  # a failed runner fails the run
    )


class GreedyPolicy:
    """The trained shared RLModule as a fwuav policy: ``act(agent, observation) -> int``, the
    argmax of ``forward_inference``'s action logits (RLlib's deterministic action)."""

    def __init__(self, module: RLModule) -> None:
        self.module = module

    def actions(self, observations: np.ndarray) -> np.ndarray:
        """Greedy actions (int64, one per row) of a batch of observations."""
        obs = torch.as_tensor(np.asarray(observations, dtype=np.float32))
        with torch.no_grad():
            out = self.module.forward_inference({Columns.OBS: obs})
        logits = out[Columns.ACTION_DIST_INPUTS]
        return np.asarray(torch.argmax(logits, dim=-1).cpu().numpy(), dtype=np.int64)

    def act(self, agent: str, observation: np.ndarray) -> int:
        return int(self.actions(np.asarray(observation)[None])[0])


def evaluate(policy: GreedyPolicy, args: argparse.Namespace) -> list[dict[str, Any]]:
    """The policy on the CLI's evaluation trials (episode k = trial k of --eval-seed)."""
    rows: list[dict[str, Any]] = fwuav.evaluate(
        policy,
        uavs=args.uavs,
        episodes=args.eval_episodes,
        seed=args.eval_seed,
        name=NAME,
        out=args.out,
        preset=args.preset,
        steps=args.steps,
    )
    return rows


def sampled_steps(result: Mapping[str, Any]) -> tuple[int, int]:
    """(env steps, agent steps) sampled so far, from an ``algo.train()`` result."""
    runners = result.get(ENV_RUNNER_RESULTS, {})
    env_steps = int(result.get(NUM_ENV_STEPS_SAMPLED_LIFETIME, 0))
    per_agent = runners.get(NUM_AGENT_STEPS_SAMPLED_LIFETIME, {})
    return env_steps, int(sum(per_agent.values()))


def train(algo: Algorithm, budget: int, log: Any = None) -> dict[str, Any]:
    """``algo.train()`` until `budget` agent-steps have been sampled; returns the counts."""
    env_steps = agent_steps = iterations = 0
    start = time.time()
    while agent_steps < budget:
        result = algo.train()  # type: ignore[no-untyped-call,unused-ignore]
        iterations += 1
        env_steps, agent_steps = sampled_steps(result)
        if log is not None:
            ret = result.get(ENV_RUNNER_RESULTS, {}).get(EPISODE_RETURN_MEAN, math.nan)
            log(
                "iteration %d: %d/%d agent-steps (%d env steps), episode return mean %.4f, "
                "%.1f s" % (iterations, agent_steps, budget, env_steps, ret, time.time() - start)
            )
    return dict(iterations=iterations, env_steps=env_steps, agent_steps=agent_steps)


def start_ray() -> bool:
    """Starts ray quietly (2 CPUs, no dashboard, warnings only from errors); False if it was
    already running (the caller then leaves it running)."""
    if ray.is_initialized():
        return False
    ray.init(
        num_cpus=RAY_CPUS,
        include_dashboard=False,
        logging_level=logging.ERROR,
        log_to_driver=False,
    )
    return True


def quiet() -> None:
    """RLlib's start-up notes (the new API stack, deprecations) off."""
    for name in ("ray", "ray.rllib", "ray.tune"):
        logging.getLogger(name).setLevel(logging.ERROR)
    warnings.filterwarnings("ignore", category=DeprecationWarning)


def versions() -> dict[str, str]:
    out = {}
    for name in VERSIONED:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = ""
    out["python"] = sys.version.split()[0]
    return out


def write_records(
    args: argparse.Namespace, counts: Mapping[str, Any], timing: Mapping[str, Any]
) -> None:
    """OUT/timing.json, and ``run.rllib`` added to fwuav.evaluate's OUT/config.json."""
    from fwuav.csvio import write_text_atomically

    cfg_path = os.path.join(args.out, "config.json")
    with open(cfg_path, encoding="utf-8") as f:
        doc = json.load(f)
    doc.setdefault("run", {})["rllib"] = {
        "library": "ray[rllib]",
        "algorithm": "PPO (new API stack), one RLModule %r for every UAV" % POLICY,
        "env": "ray.rllib ParallelPettingZooEnv(fwuav.parallel_env) as examples/python/"
        "rllib_ppo.py FwuavRLlibEnv",
        "train_seed": args.seed,
        "train_trials": "episodes 0, 1, ... of seed %d + copy (%d copies per env runner)"
        % (args.seed, args.copies),
        "budget": {
            "agent_steps": args.timesteps,
            "unit": "agent-steps (U per env step)",
            "trained_env_steps": counts["env_steps"],
            "trained_agent_steps": counts["agent_steps"],
            "iterations": counts["iterations"],
        },
        "settings": dict(
            ppo_settings(args),
            num_env_runners=args.env_runners,
            num_envs_per_env_runner=args.copies,
            rollout_fragment_length=args.n_steps,
            count_steps_by="env_steps",
            fcnet_hiddens=HIDDEN,
            fcnet_activation="tanh",
            vf_share_layers=False,
            torch_threads=args.torch_threads,
            python_hash_seed=os.environ.get("PYTHONHASHSEED", ""),
        ),
        "eval": {"seed": args.eval_seed, "episodes": args.eval_episodes, "greedy": True},
        "versions": versions(),
        "argv": list(args.argv),
        "smoke": args.smoke,
    }
    write_text_atomically(cfg_path, json.dumps(doc, indent=2, sort_keys=True) + "\n")
    timing_path = os.path.join(args.out, "timing.json")
    write_text_atomically(timing_path, json.dumps(dict(timing), indent=2, sort_keys=True) + "\n")


class ArgumentParser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage), exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, "%s: error: %s\n" % (PROG, message))


RANGES = {  # option: (min, max or None)
    "seed": (0, 2**32 - 1 - RAY_CPUS),  # numpy's seeds, less ray's worker offsets
    "eval_seed": (0, 2**64 - 1),  # fwuav's seeds
    "uavs": (1, None),
    "steps": (2, None),
    "copies": (1, None),
    "timesteps": (1, None),
    "n_steps": (1, None),
    "batch_size": (1, None),
    "n_epochs": (1, None),
    "eval_episodes": (1, None),
    "env_runners": (0, RAY_CPUS),
    "torch_threads": (1, None),
}


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = ArgumentParser(prog=PROG, description=(__doc__ or "").splitlines()[0])
    p.add_argument("--seed", type=int, default=1, help="training seed (trials, torch, numpy)")
    p.add_argument("--uavs", type=int, default=None, help="U (4; 2 with --smoke)")
    p.add_argument("--steps", type=int, default=None, help="T (the preset's: 250 in quick)")
    p.add_argument("--preset", default="quick")
    p.add_argument("--copies", type=int, default=4, help="parallel_envs per env runner")
    p.add_argument("--timesteps", type=int, default=400_000, help="agent-steps to train")
    p.add_argument("--n-steps", type=int, default=250, help="PPO rollout per copy (env steps)")
    p.add_argument("--batch-size", type=int, default=250, help="minibatch (agent-steps)")
    p.add_argument("--n-epochs", type=int, default=10)
    p.add_argument(
        "--gamma",
        type=float,
        default=0.9,
        help="PPO's discount: sb3_ppo.py's choice (the C++ DDQN's ddqn.discount is 0.1)",
    )
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--eval-seed", type=int, default=424242, help="held-out trials' seed")
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--out", default=None, help="write OUT/episodes.csv, config.json, timing.json")
    p.add_argument(
        "--env-runners", type=int, default=0, help="remote env runners (0: sample in-process)"
    )
    p.add_argument(
        "--torch-threads", type=int, default=1, help="torch.set_num_threads (small networks)"
    )
    p.add_argument("--smoke", action="store_true", help="a few hundred steps, for CI")
    args = p.parse_args(argv)
    args.argv = [sys.argv[0], *(sys.argv[1:] if argv is None else argv)]
    if args.uavs is None:
        args.uavs = 2 if args.smoke else 4
    if args.smoke:
        args.steps, args.copies, args.n_steps, args.batch_size, args.n_epochs = 11, 2, 20, 40, 1
        args.timesteps, args.eval_episodes = 2 * (2 * 20 * args.uavs), 2  # two iterations
    for key, (lo, hi) in RANGES.items():
        value = getattr(args, key)
        if value is not None and (value < lo or (hi is not None and value > hi)):
            bound = ">= %d" % lo if hi is None else "in %d..%d" % (lo, hi)
            p.error("--%s = %d: must be %s" % (key.replace("_", "-"), value, bound))
    if not 0 < args.gamma <= 1:
        p.error("--gamma = %r: must be in (0, 1]" % args.gamma)
    if not (math.isfinite(args.lr) and args.lr > 0):
        p.error("--lr = %r: must be > 0" % args.lr)
    try:  # fwuav's own checks of the configuration (the preset, T, U), before ray starts
        fwuav.parallel_env(uavs=args.uavs, steps=args.steps, preset=args.preset)
    except ValueError as exc:
        p.error(str(exc))
    return args


def main(argv: Sequence[str] | None = None) -> dict[str, Any]:
    args = parse_args(argv)
    torch.set_num_threads(args.torch_threads)
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    quiet()

    def log(msg: str) -> None:
        sys.stderr.write("%s %s: %s\n" % (time.strftime("%H:%M:%S"), PROG, msg))
        sys.stderr.flush()

    start = time.time()
    started = start_ray()
    quiet()
    register()
    ray_s = time.time() - start
    start = time.time()
    algo = build_config(args).build_algo()
    build_s = time.time() - start
    log("ray %s, PPO built (%.1f s ray, %.1f s build); training %d agent-steps at U = %d"
        % (ray.__version__, ray_s, build_s, args.timesteps, args.uavs))  # fmt: skip
    try:
        start = time.time()
        counts = train(algo, args.timesteps, log)
        train_s = time.time() - start
        module = algo.get_module(POLICY)
        assert module is not None, POLICY
        policy = GreedyPolicy(module)
        start = time.time()
        rows = evaluate(policy, args)
        eval_s = time.time() - start
    finally:
        algo.stop()  # type: ignore[no-untyped-call,unused-ignore]
        if started:
            ray.shutdown()
    from fwuav.evaluation import cpu_model

    timing = dict(
        ray_init_s=ray_s,
        build_s=build_s,
        train_s=train_s,
        eval_s=eval_s,
        iterations=counts["iterations"],
        env_steps=counts["env_steps"],
        agent_steps=counts["agent_steps"],
        env_steps_per_s=counts["env_steps"] / train_s,
        agent_steps_per_s=counts["agent_steps"] / train_s,
        cpu=cpu_model(),
        torch_threads=args.torch_threads,
        env_runners=args.env_runners,
        ray=ray.__version__,
    )
    if args.out:
        write_records(args, counts, timing)
    result = {
        "strategy": NAME,
        "seed": args.seed,
        "uavs": args.uavs,
        "agent_steps": counts["agent_steps"],
        "env_steps": counts["env_steps"],
        "train_s": round(train_s, 1),
        "agent_steps_per_s": round(counts["agent_steps"] / train_s, 1),
        "eval_episodes": len(rows),
        "ee_bits_per_j": float(np.mean([r["ee_bits_per_j"] for r in rows])),
        "norm_ee": float(np.mean([r["norm_ee"] for r in rows])),
    }
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main(sys.argv[1:])

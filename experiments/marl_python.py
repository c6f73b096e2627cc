"""experiments/marl.py's python step: every (algorithm, U, seed) job trained (marl_benchmarl.py
or marl_sb3.py), flown greedy through fwuav.evaluate on the shared and the evaluation trials,
and recorded (timing.json, config.json's ``run.marl``); a failed job logged, the others go
on."""

from __future__ import annotations

import gc
import os
import sys
import time
import traceback
from typing import Any

from marl_benchmarl import train_benchmarl
from marl_common import DRIVER, PRESET, SB3, log, train_seed, uu
from marl_layout import finish, fresh_folder, partial, versions, write_json
from marl_plan import Plan, applies
from marl_resume import RESUME_FILE, remove_checkpoint
from marl_sb3 import train_sb3

from fwuav.evaluation import cpu_model


def python_job(plan: Plan, algo: str, u: int, k: int) -> None:
    """Trains and evaluates one (algorithm, U, seed) job, unless it is done."""
    import torch

    import fwuav

    name = algo + plan.suffix
    folder = os.path.join(plan.out, uu(u), name, "seed%d" % k)
    if os.path.isfile(os.path.join(folder, "episodes.csv")):
        return
    log("%s at U = %d, seed %d: training (%d frames)" % (name, u, k, plan.frames()))
    if not os.path.isfile(os.path.join(folder, RESUME_FILE)):
        fresh_folder(folder)  # an interrupted job without a checkpoint starts afresh
    torch.set_num_threads(plan.torch_threads)
    if algo == SB3:
        policy, settings, record = train_sb3(plan, u, k, folder, name)
    else:
        policy, settings, record = train_benchmarl(plan, algo, u, k, folder, name)
    overrides = plan.env_overrides(algo)
    kwargs: dict[str, Any] = dict(
        uavs=u, name=name, preset=PRESET, overrides=overrides, steps=plan.horizon
    )
    shared_s = 0.0
    if plan.oracle_trials:
        shared = os.path.join(plan.out, "oracle", uu(u), "%s-seed%d" % (name, k))
        log("%s at U = %d, seed %d: the %d shared trials" % (name, u, k, plan.oracle_trials))
        staging = partial(shared)
        fresh_folder(staging)
        os.makedirs(shared, exist_ok=True)
        start = time.time()
        fwuav.evaluate(
            policy, episodes=plan.oracle_trials, seed=plan.oracle_seed, out=staging, **kwargs
        )
        shared_s = time.time() - start
        finish(staging, shared, {"algorithm": algo, "job": folder})
    log("%s at U = %d, seed %d: evaluation (%d trials)" % (name, u, k, plan.eval_episodes))
    staging = os.path.join(folder, ".evaluation.partial")
    fresh_folder(staging)
    start = time.time()
    rows = fwuav.evaluate(
        policy, episodes=plan.eval_episodes, seed=plan.eval_seed, out=staging, **kwargs
    )
    eval_s = time.time() - start
    timing = dict(
        record,
        eval_s=eval_s,
        shared_eval_s=shared_s,
        env_steps_per_s=record["env_steps"] / record["train_s"],
        cpu=cpu_model(),
        threads=plan.threads,
        torch_threads=plan.torch_threads,
    )
    write_json(os.path.join(staging, "timing.json"), timing)
    frames = plan.frames()
    marl = {
        "algorithm": algo,
        "job": name,
        "uavs": u,
        "seed_index": k,
        "train_seed": train_seed(k),
        "train_trials": "episodes 0, 1, ... of seed %d (%d side by side)"
        % (train_seed(k), plan.trials),
        "reward": plan.rewards[algo],
        "env_overrides": overrides,
        "budget": {
            "scale": plan.budget_scale,
            "episodes": plan.episodes,
            "trial_steps": frames,
            "agent_steps": frames * u,
            "unit": "sb3-ppo: agent-steps (U per trial-step)"
            if algo == SB3
            else "BenchMARL frames: trial-steps (one step of one trial, all U agents)",
            "trained_env_steps": record["env_steps"],
        },
        "settings": settings,
        "sets": [s.text for s in plan.settings if applies(s, algo)],
        "eval": {"seed": plan.eval_seed, "episodes": plan.eval_episodes, "greedy": True},
        "shared": {"seed": plan.oracle_seed, "episodes": plan.oracle_trials},
        "versions": versions(),
        "argv": [sys.executable, DRIVER, *plan.argv],
        "smoke": plan.smoke,
    }
    finish(staging, folder, marl)
    remove_checkpoint(folder)  # done: its weights are policy.pt
    mean = sum(r["norm_ee"] for r in rows) / len(rows)
    log("%s at U = %d, seed %d: done, norm EE %.3f, %.0f s training, %.0f env steps/s"
        % (name, u, k, mean, record["train_s"], timing["env_steps_per_s"]))  # fmt: skip


def step_python(plan: Plan) -> list[str]:
    """Every Python job; returns the failed ones."""
    failed = []
    for u in sorted(plan.uavs):
        for k in plan.seeds:
            for algo in plan.algorithms:
                try:
                    python_job(plan, algo, u, k)
                except Exception as exc:  # a failed job: logged, the others go on
                    name = "%s at U = %d, seed %d" % (algo + plan.suffix, u, k)
                    log("%s FAILED: %s: %s" % (name, type(exc).__name__, exc))
                    traceback.print_exc(file=sys.stderr)
                    failed.append(name)
                gc.collect()
    return failed

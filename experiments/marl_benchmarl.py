"""experiments/marl.py's BenchMARL training (mappo, ippo, qmix, vdn, iql): one job's
Experiment built from marl_configs.py's configurations on fwuav's TorchRL task, its training
episodes' totals handed to a fwuav.TrainingLog as the batches come in, checkpointed and resumed
by marl_resume.py, its greedy policy for fwuav.evaluate."""

from __future__ import annotations

import dataclasses
import math
import os
import time
from typing import Any

from marl_common import BENCHMARL_CONFIGS, PRESET, Progress, log, train_seed
from marl_configs import apply_settings, benchmarl_budget, benchmarl_defaults, quiet_libraries
from marl_plan import Plan, applies
from marl_resume import (
    append_rows,
    kept_training_rows,
    load_checkpoint,
    restore_experiment,
    save_checkpoint,
    stop_after_batches,
    stop_now,
)


class EpisodeTotals:
    """Per trial n of a batch of N trials collected side by side (episode n + j N of the
    training seed in its j-th episode), the sums of throughput and energy over an episode's
    measurements (its reset's, t = 1, and every step's), handed to a TrainingLog as each
    episode ends, in episode order. A resumed job starts with each trial's `per_trial` episodes
    ended and the `seconds` its log has spent so far."""

    def __init__(self, train_log: Any, n: int, per_trial: int = 0, seconds: float = 0.0) -> None:
        import numpy as np

        self.log, self.n = train_log, n
        self.bits = np.zeros(n)
        self.joules = np.zeros(n)
        self.count = np.full(n, per_trial, dtype=np.int64)
        self.epsilon = [math.nan] * n
        self.fresh = [True] * n
        self.seconds = seconds  # spent in the log (its heuristics' episodes)
        self.ended = per_trial * n

    def add_steps(self, first: Any, steps: Any, done: Any, epsilon: float = math.nan) -> None:
        """`first`, `steps`: [N, S, 2] (bits, joules) of each step's start measurement and of
        its new one; `done`: [N, S] (the step ended the episode)."""
        start = time.perf_counter()
        ended: list[tuple[int, float, float, float]] = []
        for s in range(done.shape[1]):
            for n in range(self.n):
                if self.fresh[n]:
                    self.bits[n] += first[n, s, 0]
                    self.joules[n] += first[n, s, 1]
                    self.epsilon[n] = epsilon
                    self.fresh[n] = False
                self.bits[n] += steps[n, s, 0]
                self.joules[n] += steps[n, s, 1]
                if done[n, s]:
                    episode = n + int(self.count[n]) * self.n
                    ended.append((episode, self.bits[n], self.joules[n], self.epsilon[n]))
                    self.bits[n] = self.joules[n] = 0.0
                    self.count[n] += 1
                    self.fresh[n] = True
        for episode, bits, joules, eps in sorted(ended):
            if self.log is not None:
                self.log.add(episode, bits, joules, epsilon=eps)
        self.ended += len(ended)
        self.seconds += time.perf_counter() - start


def train_benchmarl(plan: Plan, algo: str, u: int, k: int, folder: str, name: str) -> Any:
    """Trains one BenchMARL job (resumed from its checkpoint if it has one); returns (fwuav
    policy, settings, train record)."""
    import numpy as np
    import torch
    from benchmarl.experiment import Callback, Experiment

    import fwuav
    from fwuav.integrations.benchmarl import FwuavTask, greedy_policy

    quiet_libraries()
    sections = benchmarl_defaults(algo)
    bench = os.path.join(folder, "benchmarl")
    os.makedirs(bench, exist_ok=True)
    benchmarl_budget(plan, sections["experiment"], bench)
    apply_settings(plan, algo, sections)
    cfg = sections["experiment"]
    on_policy = sections["algorithm"].on_policy()
    n = cfg.n_envs_per_worker(on_policy)
    if plan.checkpoint_every:  # iterations; BenchMARL calls the driver's saver (below)
        cfg.checkpoint_interval = plan.checkpoint_every * cfg.collected_frames_per_batch(on_policy)
        cfg.checkpoint_at_end = True
        cfg.exclude_buffer_from_checkpoint = True  # its state_dict copies the whole storage
    overrides = plan.env_overrides(algo)
    task_config = {
        "uavs": u,
        "steps": plan.horizon,
        "preset": PRESET,
        "overrides": overrides,
        "threads": min(plan.threads, n),
    }
    # What a checkpoint must have been written by, to be resumed: this job, these settings.
    job = {
        "algorithm": algo,
        "uavs": u,
        "seed_index": k,
        "frames": plan.frames(),
        "task": task_config,
        "sets": [x.text for x in plan.settings if applies(x, algo)],
        "trials": n,
        "torch_threads": plan.torch_threads,
    }
    resume = load_checkpoint(folder, job)
    driver: dict[str, Any] = resume["driver"] if resume else {}
    done_frames = int(driver.get("frames", 0))
    # Episodes each trial has ended (a checkpoint's iterations collect whole episodes), and all
    # trials together: a resumed job's env n starts on episode done_episodes + n.
    per_env = done_frames // (n * (plan.horizon - 1))
    done_episodes = per_env * n
    env_config = dict(task_config, episode=done_episodes) if resume else task_config
    task = FwuavTask.FWUAV.get_task(config=env_config)  # type: ignore[attr-defined]  # an Enum member
    seed = train_seed(k)
    rows = kept_training_rows(folder, done_episodes) if resume else ""
    train_log = fwuav.TrainingLog(
        folder, name, uavs=u, seed=seed, preset=PRESET, overrides=overrides, steps=plan.horizon
    )
    append_rows(train_log.path, rows)
    train_log.episodes = done_episodes
    totals = EpisodeTotals(train_log, n, per_env, float(driver.get("log_s", 0.0)))
    stop_after, batches = stop_after_batches(), [0]
    progress = Progress("%s U = %d seed %d" % (name, u, k), cfg.get_max_n_frames(on_policy),
                        "frames", done_frames)  # fmt: skip

    class LogEpisodes(Callback):  # type: ignore[misc]
        def on_batch_collected(self, batch: Any) -> None:
            info = ("agents", "info")
            keys = ("throughput_bits", "energy_j")
            first = np.stack(
                [batch.get(info + (x,)).sum(dim=(-2, -1)).double().numpy() for x in keys], -1
            )
            steps = np.stack(
                [batch.get(("next",) + info + (x,)).sum(dim=(-2, -1)).double().numpy()
                 for x in keys], -1
            )  # fmt: skip
            done = batch.get(("next", "done")).reshape(batch.batch_size).numpy()
            eps = math.nan
            policy = self.experiment.group_policies["agents"]
            layer = policy[-1] if hasattr(policy, "__getitem__") else policy
            if hasattr(layer, "eps"):
                eps = float(layer.eps)
            totals.add_steps(first, steps, done, eps)
            batches[0] += 1
            if batches[0] == stop_after:
                stop_now("%s U = %d seed %d" % (name, u, k))

        def on_train_end(self, training_td: Any, group: str) -> None:
            progress.update(self.experiment.total_frames)  # the batch collected and learnt

    torch.manual_seed(seed)
    experiment = Experiment(
        task=task,
        algorithm_config=sections["algorithm"],
        model_config=sections["model"],
        critic_model_config=sections["critic_model"],
        seed=seed,
        config=cfg,
        callbacks=[],
    )
    # Attached after construction: BenchMARL pickles its callbacks into config.pkl, and this
    # one holds the training log (a C++ session), which does not pickle.
    callback = LogEpisodes()
    callback.experiment = experiment
    experiment.callbacks.append(callback)
    # The collector's fwuav env (inside BenchMARL's TransformedEnv; the collector lets go of it
    # when the run ends): its seconds in reset and step, for the env's share of the wall time.
    collector_env = experiment.collector.env
    fwuav_env = getattr(collector_env, "base_env", collector_env)
    prior_wall, prior_env = float(driver.get("train_wall_s", 0.0)), float(driver.get("env_s", 0.0))
    attempts = int(driver.get("attempts", 0)) + 1
    start = time.time()

    def save() -> None:  # replaces BenchMARL's checkpoint (which leaves out the optimisers, ...)
        save_checkpoint(
            folder,
            experiment,
            {
                "frames": experiment.total_frames,
                "train_wall_s": prior_wall + time.time() - start,
                "env_s": prior_env + getattr(fwuav_env, "env_seconds", 0.0),
                "log_s": totals.seconds,
                "attempts": attempts,
                "job": job,
            },
        )

    experiment._save_experiment = save  # called at every checkpoint_interval and at the end
    if resume:
        log("%s at U = %d, seed %d: resumed at %d of %d frames (attempt %d)"
            % (name, u, k, done_frames, plan.frames(), attempts))  # fmt: skip
        restore_experiment(experiment, resume)  # the random generators: the last thing
        start = time.time()
        # Experiment.run() seeds every generator first (BenchMARL 1.5.2), which would undo the
        # checkpoint's; a resumed job runs run()'s loop without that.
        try:
            experiment._collection_loop()
        except BaseException:
            experiment.close()
            raise
    else:
        experiment.run()
    wall = prior_wall + time.time() - start
    env_s = getattr(fwuav_env, "env_seconds", None)  # None: not a fwuav FwuavEnv
    if env_s is not None:
        env_s += prior_env
    torch.save(experiment.policy.state_dict(), os.path.join(folder, "policy.pt"))
    record = {
        "train_wall_s": wall,
        "log_s": totals.seconds,
        "train_s": wall - totals.seconds,
        "env_s": env_s,
        "env_share": None if env_s is None else env_s / wall,
        "env_steps": int(experiment.total_frames),
        "agent_steps": int(experiment.total_frames) * u,
        "iterations": int(experiment.n_iters_performed),
        "training_episodes": totals.ended,
        "benchmarl_folder": str(experiment.folder_name),
        "attempts": attempts,
        "resumed_at_frames": done_frames,
    }
    settings = {
        "library": "benchmarl",
        "algorithm_class": BENCHMARL_CONFIGS[algo],
        "on_policy": on_policy,
        "task": task_config,
        **{sec: dataclasses.asdict(obj) for sec, obj in sections.items()},
    }
    policy = greedy_policy(experiment)
    experiment.close()  # its envs and loggers; the policy stays
    return policy, settings, record

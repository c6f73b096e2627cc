#!/usr/bin/env python3
"""Agent-steps per second of fwuav.integrations.torchrl.FwuavEnv against fwuav.VectorEnv alone,
in the same run, and the env's share of a TorchRL collector's wall time with a random policy.

    PYTHONPATH=build/release/python .venv-marl/bin/python bench/torchrl_bench.py --seconds 2

For each N (trials) at U UAVs: ``VectorEnv.step`` with pre-drawn random actions; the TorchRL
env's ``step_and_maybe_reset`` (what ``rollout`` and the collectors call each step: the step,
its TensorDicts and, at episode ends, the reset); and a TorchRL ``Collector`` (random policy,
``frames_per_batch`` = 100 N), timed whole and inside the env (``_step`` + ``_reset``) and inside
the C++ (``VectorEnv.step``). Agent-steps per CPU-second of the process (all its threads;
as bench/python_bench.py, steadier than wall-clock on a shared machine), the best of --rounds
interleaved measurements; the shares are of the collector's wall-clock time. Prints a Markdown
table.
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch

import fwuav
from fwuav.evaluation import cpu_model  # /proc/cpuinfo's model name, as the C++
from fwuav.integrations.torchrl import FwuavEnv


def timed(step: Callable[[int], Any], seconds: float, min_iters: int = 20) -> tuple[int, float]:
    """(iterations, CPU seconds of the process) of calling step(i) for about `seconds` of
    wall-clock time."""
    step(0)  # warm-up
    start, cpu = time.perf_counter(), time.process_time()
    i = 0
    while True:
        step(i)
        i += 1
        if i >= min_iters and time.perf_counter() - start >= seconds:
            return i, time.process_time() - cpu


def bench_vector(n: int, u: int, steps: int, seconds: float) -> float:
    venv = fwuav.VectorEnv(n, uavs=u, preset="quick", steps=steps)
    venv.reset(seed=1)
    actions = np.random.default_rng(0).integers(0, 5, size=(64, n, u))
    iters, wall = timed(lambda i: venv.step(actions[i % 64]), seconds)
    return iters * n * u / wall


def bench_torchrl(n: int, u: int, steps: int, seconds: float) -> float:
    env = FwuavEnv(n, uavs=u, preset="quick", steps=steps, seed=1)
    td = env.reset()
    actions = torch.randint(0, 5, (64, n, u))
    state = {"td": td}

    def step(i: int) -> None:
        td = state["td"]
        td.set(("agents", "action"), actions[i % 64])
        _, state["td"] = env.step_and_maybe_reset(td)

    iters, wall = timed(step, seconds)
    return iters * n * u / wall


def bench_collector(n: int, u: int, steps: int, seconds: float) -> dict[str, float]:
    try:
        from torchrl.collectors import Collector
    except ImportError:  # torchrl < 0.11
        from torchrl.collectors import SyncDataCollector as Collector

    env = FwuavEnv(n, uavs=u, preset="quick", steps=steps, seed=1)
    inside = {"env": 0.0, "cpp": 0.0}
    env_step, env_reset, vec_step = env._step, env._reset, env.vector_env.step

    def wrap(fn: Callable[..., Any], key: str) -> Callable[..., Any]:
        def inner(*args: Any, **kwargs: Any) -> Any:
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                inside[key] += time.perf_counter() - t

        return inner

    env._step = wrap(env_step, "env")  # type: ignore[method-assign]
    env._reset = wrap(env_reset, "env")  # type: ignore[method-assign]
    env.vector_env.step = wrap(vec_step, "cpp")  # type: ignore[method-assign]
    frames_per_batch = 100 * n
    collector = Collector(env, None, frames_per_batch=frames_per_batch, total_frames=-1)
    it = iter(collector)
    next(it)  # warm-up
    inside["env"] = inside["cpp"] = 0.0
    start, cpu = time.perf_counter(), time.process_time()
    batches = 0
    while True:
        next(it)
        batches += 1
        wall = time.perf_counter() - start
        if wall >= seconds and batches >= 2:
            break
    cpu = time.process_time() - cpu
    collector.shutdown()
    return {
        "agent_steps_per_s": batches * frames_per_batch * u / cpu,
        "env_share": inside["env"] / wall,
        "cpp_share": inside["cpp"] / wall,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--uavs", type=int, default=10)
    p.add_argument("--envs", type=int, nargs="+", default=[1, 16, 256])
    p.add_argument("--steps", type=int, default=250, help="T")
    p.add_argument("--seconds", type=float, default=1.0, help="per measurement")
    p.add_argument("--rounds", type=int, default=3, help="measurements per cell (best kept)")
    p.add_argument(
        "--torch-threads",
        type=int,
        default=1,
        help="torch.set_num_threads (1: what the tests and the experiment use on 2 cores)",
    )
    args = p.parse_args()
    torch.set_num_threads(args.torch_threads)
    u = args.uavs
    print(
        f"CPU: {cpu_model()}; {len(os.sched_getaffinity(0))} CPUs; load average "
        f"{os.getloadavg()[0]:.1f}; torch {torch.__version__} ({torch.get_num_threads()} "
        f"threads); U = {u}, T = {args.steps}; agent-steps per CPU-second"
    )
    print()
    print("| N | VectorEnv agent-steps/CPU-s | TorchRL env | / VectorEnv "
          "| TorchRL collector | env share of collector wall | C++ share |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for n in args.envs:
        vec = trl = 0.0
        for _ in range(args.rounds):  # interleaved, so both see the same load
            vec = max(vec, bench_vector(n, u, args.steps, args.seconds))
            trl = max(trl, bench_torchrl(n, u, args.steps, args.seconds))
        cols = [bench_collector(n, u, args.steps, args.seconds) for _ in range(args.rounds)]
        col = max(cols, key=lambda c: c["agent_steps_per_s"])
        print(
            f"| {n} | {vec / 1e3:,.0f} k | {trl / 1e3:,.0f} k | {trl / vec:.2f} "
            f"| {col['agent_steps_per_s'] / 1e3:,.0f} k | {100 * col['env_share']:.0f} % "
            f"| {100 * col['cpp_share']:.0f} % |",
            flush=True,
        )


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Agent-steps per second of fwuav's Python environments against the C++ baseline
BM_ObservedStep (the same work: joint action, environment step, stacked observations and
local rewards, auto-reset), measured in the same run on the same machine.

    .venv/bin/python bench/python_bench.py     # the venv of scripts/venv.sh (fwuav installed)

Prints a Markdown table with the CPU model. Options: --seconds S per measurement (default 3),
--uavs U for VectorEnv (default 10), --threads T VectorEnv worker threads (default: cores).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import fwuav
from fwuav.evaluation import cpu_model  # /proc/cpuinfo's model name, as the C++

REPO = Path(__file__).resolve().parents[1]


def rate(
    step: Callable[[int], None], agent_steps_per_call: int, seconds: float
) -> tuple[float, float]:
    """Agent-steps per wall second and per CPU second (all threads of the process: per core),
    after a warm-up."""
    for k in range(20):
        step(k)
    calls, wall0, cpu0 = 0, time.perf_counter(), time.process_time()
    while True:
        for k in range(50):
            step(calls + k)
        calls += 50
        wall = time.perf_counter() - wall0
        if wall >= seconds:
            cpu = time.process_time() - cpu0
            return calls * agent_steps_per_call / wall, calls * agent_steps_per_call / cpu


def bench_vector(num_envs: int, uavs: int, threads: int, seconds: float) -> tuple[float, float]:
    env = fwuav.VectorEnv(num_envs, uavs=uavs, threads=threads)
    env.reset(seed=1)
    table = np.random.default_rng(0).integers(0, 5, size=(64, num_envs, uavs)).astype(np.int32)
    return rate(lambda k: env.step(table[k % 64]), num_envs * uavs, seconds)


def bench_parallel(uavs: int, seconds: float) -> tuple[float, float]:
    env = fwuav.parallel_env(uavs=uavs)
    env.reset(seed=1)
    agents = env.possible_agents
    table = [
        {a: int(x) for a, x in zip(agents, row, strict=False)}
        for row in np.random.default_rng(0).integers(0, 5, size=(64, uavs))
    ]

    def step(k: int) -> None:
        if not env.agents:
            env.reset()
        env.step(table[k % 64])

    return rate(step, uavs, seconds)


def bench_cpp(seconds: float) -> dict[tuple[int, int], tuple[float, float]]:
    """BM_ObservedStep: agent-steps per wall second and per CPU second, by (U, envs)."""
    binary = REPO / "build" / "release" / "bench" / "fwuav_bench"
    out = subprocess.run(
        [
            str(binary),
            "--benchmark_filter=BM_ObservedStep",
            f"--benchmark_min_time={seconds}",
            "--benchmark_format=json",
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    result = {}
    for b in json.loads(out)["benchmarks"]:
        uavs = int(b["name"].split("uavs:")[1].split("/")[0])
        envs = int(b["name"].split("envs:")[1])
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        steps = uavs * envs
        result[(uavs, envs)] = (steps / (b["real_time"] * scale), steps / (b["cpu_time"] * scale))
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--uavs", type=int, default=10)
    parser.add_argument("--threads", type=int, default=len(os.sched_getaffinity(0)))
    args = parser.parse_args()
    before = bench_cpp(args.seconds)
    rows: list[tuple] = []
    u = args.uavs
    for n in (1, 8, 64):
        for threads in sorted({1, min(n, args.threads)}):
            rows.append(
                (
                    f"VectorEnv N={n}, U={u}, {threads} thread(s)",
                    (u, n),
                    *bench_vector(n, u, threads, args.seconds),
                )
            )
    for uavs in (10, 20):
        rows.append(
            (f"parallel_env U={uavs} (dict API)", (uavs, 1), *bench_parallel(uavs, args.seconds))
        )
    # The machine may be shared: the baseline is measured before and after, and averaged.
    after = bench_cpp(args.seconds)
    cpp = {k: tuple((x + y) / 2 for x, y in zip(before[k], after[k], strict=False)) for k in before}
    print(
        f"CPU: {cpu_model()}, {len(os.sched_getaffinity(0))} cores available; "
        f"fwuav {fwuav.__version__}\n"
    )
    print("| work | agent-steps/s (wall) | agent-steps per CPU-s | per CPU-s / C++ (same U, N) |")
    print("|---|---:|---:|---:|")
    for (uavs, envs), (wall, cpu) in sorted(cpp.items()):
        print(
            f"| C++ BM_ObservedStep U={uavs}, {envs} env(s) (per CPU-s before "
            f"{before[(uavs, envs)][1]:,.0f}, after {after[(uavs, envs)][1]:,.0f}) "
            f"| {wall:,.0f} | {cpu:,.0f} | 1.00 |"
        )
    for name, key, wall, cpu in rows:
        print(f"| {name} | {wall:,.0f} | {cpu:,.0f} | {cpu / cpp[key][1]:.2f} |")
    for uavs in (10, 20):
        py = next(cpu for name, k, _, cpu in rows if name.startswith(f"parallel_env U={uavs}"))
        step_py, step_cpp = uavs / py * 1e6, uavs / cpp[(uavs, 1)][1] * 1e6
        print(
            f"\nparallel_env U={uavs}: {step_py:.1f} us CPU per step vs C++ {step_cpp:.1f} us: "
            f"the Python dict API adds {step_py - step_cpp:.1f} us per step"
        )


if __name__ == "__main__":
    main()

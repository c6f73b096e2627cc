"""experiments/marl.py's C++ steps, run through the fwuav program: the heuristics on the
evaluation trials, the reference (both oracles and the heuristics on the shared trials, copied
from --reference-from when it has them), the cpp step (the --cpp-sweep's ddqn and
ddqn-improved checkpoints flown greedy, the ddqn-previous control trained and flown) and, for
--smoke without a sweep, a tiny ddqn to fly."""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from collections.abc import Mapping
from typing import Any

from marl_common import CONTROL, CPP_CHECKPOINTS, PRESET, TRAIN_SEED_BASE, log, train_seed, uu
from marl_layout import finish, fresh_folder, partial, read_json, write_json
from marl_plan import Plan
from marl_resume import begin_attempt, counted_seconds

from fwuav.evaluation import cpu_model


def run_fwuav(plan: Plan, args: list[str], log_path: str) -> float:
    """Runs the fwuav program (its output to `log_path`); returns the wall seconds."""
    start = time.time()
    os.makedirs(os.path.dirname(log_path), exist_ok=True)
    with open(log_path, "w", encoding="utf-8") as f:
        rc = subprocess.run([plan.fwuav_bin, *args], stdout=f, stderr=subprocess.STDOUT).returncode
    if rc != 0:
        with open(log_path, encoding="utf-8") as f:
            tail = f.read().strip().splitlines()[-1:] or [""]
        raise RuntimeError("fwuav %s: exit status %d: %s" % (args[0], rc, tail[0]))
    return time.time() - start


def steps_args(plan: Plan) -> list[str]:
    return ["--steps", str(plan.steps)] if plan.steps is not None else []


# -- heuristics and reference --------------------------------------------------------------------


def staged_run(plan: Plan, args: list[str], folder: str, log_path: str) -> tuple[str, float]:
    """Runs `fwuav ARGS --out STAGING` into a fresh staging folder of `folder` (which `finish`
    then moves into place); returns (the staging folder, its wall seconds)."""
    staging = partial(folder)
    fresh_folder(staging)
    os.makedirs(folder, exist_ok=True)
    return staging, run_fwuav(plan, [*args, "--out", staging], log_path)


def step_heuristics(plan: Plan) -> None:
    for u in plan.uavs:
        folder = os.path.join(plan.out, uu(u), "heuristics")
        if os.path.isfile(os.path.join(folder, "episodes.csv")):
            continue
        log("heuristics at U = %d (%d trials of seed %d)" % (u, plan.eval_episodes, plan.eval_seed))
        staging, wall = staged_run(
            plan,
            ["simulate", "--strategy", "all", "--preset", PRESET, "--uavs", str(u)]
            + ["--episodes", str(plan.eval_episodes), "--seed", str(plan.eval_seed)]
            + ["--threads", str(plan.threads), *steps_args(plan)],
            folder,
            folder + ".log",
        )
        write_json(os.path.join(staging, "timing.json"), {"eval_s": wall, "cpu": cpu_model()})
        finish(staging, folder)


def step_reference(plan: Plan) -> None:
    if plan.oracle_trials == 0:
        return
    for u in plan.uavs:
        folder = os.path.join(plan.out, "oracle", uu(u), "reference")
        if os.path.isfile(os.path.join(folder, "episodes.csv")):
            continue
        src = os.path.join(plan.reference_from, uu(u), "reference")
        if not plan.smoke and reference_matches(plan, src):
            os.makedirs(folder, exist_ok=True)
            shutil.copy2(os.path.join(src, "config.json"), os.path.join(folder, "config.json"))
            shutil.copy2(os.path.join(src, "episodes.csv"), os.path.join(folder, "episodes.csv"))
            log("reference at U = %d: copied from %s" % (u, src))
            continue
        log(
            "reference at U = %d: both oracles on %d trials of seed %d (slow)"
            % (u, plan.oracle_trials, plan.oracle_seed)
        )
        staging, wall = staged_run(
            plan,
            ["simulate", "--preset", PRESET, "--strategy", "all", "--uavs", str(u)]
            + ["--oracle-trials", str(plan.oracle_trials), "--episodes", str(plan.oracle_trials)]
            + ["--seed", str(plan.oracle_seed), "--threads", str(plan.threads)]
            + steps_args(plan),
            folder,
            folder + ".log",
        )
        write_json(os.path.join(staging, "timing.json"), {"eval_s": wall, "cpu": cpu_model()})
        finish(staging, folder)


def reference_matches(plan: Plan, src: str) -> bool:
    """`src` holds a reference run on the shared trials: its seed, T, trial count, and the
    oracles (a trial it does not share with the learners fails marl_summary.py's pairing)."""
    cfg_path = os.path.join(src, "config.json")
    if not (os.path.isfile(cfg_path) and os.path.isfile(os.path.join(src, "episodes.csv"))):
        return False
    cfg = read_json(cfg_path)
    run = cfg.get("run", {})
    flight = cfg.get("flight", {})
    return bool(
        cfg.get("seed") == plan.oracle_seed
        and isinstance(flight, dict)
        and flight.get("steps") == plan.horizon
        and run.get("episodes") == plan.oracle_trials
        and "oracle-transit" in run.get("strategies", [])
    )


# -- the C++ learners ----------------------------------------------------------------------------


def sweep_job(plan: Plan, u: int, learner: str, k: int, needs: str) -> str | None:
    """The folder of `learner`'s seed-k job at U = u in --cpp-sweep (uNN/[NAME/]seedK/, or
    uNN/[NAME/] for a one-seed sweep) if it holds the file `needs`, else None: a checkpoint to
    fly needs the sweep's run folder (checkpoint.safetensors), a train seed or the training
    record only its small files (config.json, training.csv), as committed in docs/data/worlds."""
    base = os.path.join(plan.cpp_sweep, uu(u))
    if learner != "ddqn":
        base = os.path.join(base, learner)
    for d in (os.path.join(base, "seed%d" % k), base if k == 0 else None):
        if d and os.path.isfile(os.path.join(d, needs)):
            return d
    return None


def copy_sweep_training(plan: Plan, u: int, k: int, learner: str) -> None:
    """The sweep job's training record (its config.json and training.csv) into the flown job's
    train/ folder, where the learners the cpp step trains have theirs: so that the data folder
    holds every learner's training (fwuav report's Fig. 3, marl_curves.py). Once per job; each
    file copied whole (training.csv last: it marks the copy done)."""
    src = sweep_job(plan, u, learner, k, "training.csv")
    dst = os.path.join(plan.out, uu(u), learner, "seed%d" % k, "train")
    if src is None or os.path.isfile(os.path.join(dst, "training.csv")):
        return
    os.makedirs(dst, exist_ok=True)
    for f in ("config.json", "training.csv"):
        tmp = os.path.join(dst, ".%s.partial" % f)
        shutil.copyfile(os.path.join(src, f), tmp)
        os.replace(tmp, os.path.join(dst, f))


def cpp_evaluate(
    plan: Plan, u: int, k: int, name: str, ckpt: str, train: Mapping[str, Any]
) -> None:
    """A C++ checkpoint greedy on the shared trials, then on the evaluation trials."""
    folder = os.path.join(plan.out, uu(u), name, "seed%d" % k)
    shared = os.path.join(plan.out, "oracle", uu(u), "%s-seed%d" % (name, k))
    common = ["simulate", "--strategy", "ddqn", "--checkpoint", ckpt, "--uavs", str(u)]
    common += ["--threads", str(plan.threads), *steps_args(plan)]
    shared_s = 0.0
    if plan.oracle_trials and not os.path.isfile(os.path.join(shared, "episodes.csv")):
        staging, shared_s = staged_run(
            plan,
            common + ["--episodes", str(plan.oracle_trials), "--seed", str(plan.oracle_seed)],
            shared,
            shared + ".log",
        )
        finish(staging, shared)
    staging, eval_s = staged_run(
        plan,
        common + ["--episodes", str(plan.eval_episodes), "--seed", str(plan.eval_seed)],
        folder,
        os.path.join(folder, "evaluate.log"),
    )
    timing = dict(train)
    timing.update(eval_s=eval_s, shared_eval_s=shared_s, eval_cpu=cpu_model())
    write_json(os.path.join(staging, "timing.json"), timing)
    finish(staging, folder, {"learner": name, "checkpoint": ckpt, "seed_index": k})


def sweep_timing(ckpt: str, steps: int) -> dict[str, Any]:
    """The training cost of a sweep job (its timing.json), in the driver's terms."""
    path = os.path.join(ckpt, "timing.json")
    if not os.path.isfile(path):
        return {"train_s": None, "source": ckpt}
    t = read_json(path)
    episodes = t.get("train_episodes_run")
    train_s = t.get("train_s")
    frames = episodes * (steps - 1) if isinstance(episodes, int) else None
    return {
        "train_s": train_s,
        "env_steps": frames,
        "env_steps_per_s": frames / train_s if frames and train_s else None,
        "cpu": t.get("cpu"),
        "threads": t.get("threads"),
        "source": path,
    }


def cpp_train(plan: Plan, u: int, k: int, name: str, extra: list[str]) -> None:
    """Trains a C++ learner (`extra`: its --set options) on ddqn's training trials of the sweep
    (else of train_seed(k)), then flies it as the sweep's checkpoints are flown."""
    folder = os.path.join(plan.out, uu(u), name, "seed%d" % k)
    if os.path.isfile(os.path.join(folder, "episodes.csv")):
        return
    train_dir = os.path.join(folder, "train")
    done = os.path.join(folder, "train-timing.json")
    ddqn = sweep_job(plan, u, "ddqn", k, "config.json")
    seed, source = train_seed(k), "train_seed(k) = %d + k" % TRAIN_SEED_BASE
    if ddqn is not None:
        seed = int(read_json(os.path.join(ddqn, "config.json"))["seed"])
        source = "the train seed of %s" % ddqn
    steps = plan.horizon
    if not os.path.isfile(done):
        log("%s at U = %d, seed %d: fwuav train (%d episodes)" % (name, u, k, plan.episodes))
        resume = ["--resume"] if os.path.isfile(os.path.join(train_dir, "config.json")) else []
        args = ["train", "--preset", PRESET, "--uavs", str(u), "--seed", str(seed)]
        args += ["--episodes", str(plan.episodes), "--threads", str(plan.threads)]
        args += [*extra, "--set", "ddqn.name=%s" % name, *steps_args(plan), *resume]
        attempts = begin_attempt(folder, os.path.join(train_dir, "checkpoint.safetensors"))
        wall = run_fwuav(plan, args + ["--out", train_dir], os.path.join(folder, "train.log"))
        train_s = counted_seconds(attempts, wall)  # of every attempt, up to its last checkpoint
        frames = plan.episodes * (steps - 1)
        write_json(
            done,
            {
                "train_s": train_s,
                "attempts": len(attempts),
                "env_steps": frames,
                "env_steps_per_s": frames / train_s,
                "cpu": cpu_model(),
                "threads": plan.threads,
                "train_seed": seed,
                "train_seed_source": source,
                "command": [plan.fwuav_bin, *args, "--out", train_dir],
                "resumed": bool(resume),
            },
        )
    log("%s at U = %d, seed %d: evaluation" % (name, u, k))
    cpp_evaluate(plan, u, k, name, train_dir, read_json(done))


def step_cpp(plan: Plan) -> None:
    sx = plan.budget_suffix  # (a --tag names Python variants only)
    for u in plan.uavs:
        for k in plan.seeds:
            if sx == "":
                for learner in CPP_CHECKPOINTS:
                    folder = os.path.join(plan.out, uu(u), learner, "seed%d" % k)
                    if not os.path.isfile(os.path.join(folder, "episodes.csv")):
                        ckpt = sweep_job(plan, u, learner, k, "checkpoint.safetensors")
                        if ckpt is None:
                            log("%s at U = %d, seed %d: no checkpoint in %s, skipped"
                                % (learner, u, k, plan.cpp_sweep))  # fmt: skip
                            continue
                        log("%s at U = %d, seed %d: %s" % (learner, u, k, ckpt))
                        cpp_evaluate(plan, u, k, learner, ckpt, sweep_timing(ckpt, plan.horizon))
                    copy_sweep_training(plan, u, k, learner)
            else:  # no sweep has this budget: the paper's ddqn trained here too
                cpp_train(plan, u, k, "ddqn" + sx, [])
            if plan.control:
                cpp_train(plan, u, k, CONTROL + sx, ["--set", "ddqn.communication=previous"])


def smoke_sweep(plan: Plan) -> str:
    """For --smoke without a sweep: OUT/smoke-sweep/u02/, a ddqn trained briefly, so that the
    cpp step flies a checkpoint as it flies a sweep's."""
    folder = os.path.join(plan.out, "smoke-sweep")
    for u in plan.uavs:
        ckpt = os.path.join(folder, uu(u))
        if not os.path.isfile(os.path.join(ckpt, "checkpoint.safetensors")):
            log("smoke: a tiny ddqn at U = %d for the cpp step" % u)
            run_fwuav(
                plan,
                ["train", "--preset", PRESET, "--uavs", str(u), "--episodes", "4", "--seed", "1"]
                + ["--threads", str(plan.threads), *steps_args(plan), "--out", ckpt],
                os.path.join(folder, "%s.log" % uu(u)),
            )
    return folder

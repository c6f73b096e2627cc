#!/usr/bin/env python3
"""Issue 22's experiment: the field's MARL libraries on fwuav beside the paper's DDQN, on the
same trials (MAPPO, IPPO, QMIX, VDN and IQL through BenchMARL/TorchRL, shared-parameter PPO
through Stable-Baselines3), at the quick preset's training budget.

Run it with the MARL venv's interpreter (scripts/marl_smoke.sh builds .venv-marl)::

    .venv-marl/bin/python experiments/marl.py [STEP ...] [--out OUT] [options]
    .venv-marl/bin/python experiments/marl.py --smoke --out /tmp/marl-smoke   # seconds
    .venv/bin/python experiments/marl_summary.py docs/results-marl.md OUT   # the document

``--algorithms`` defaults to mappo, ippo, qmix, vdn, sb3-ppo (iql on request); ``--uavs`` to
2,6,10,20 and ``--seeds`` to 3. ``--smoke`` (scripts/marl_smoke.sh's stage): U = 2, one seed,
T = 10, 16 training episodes (144 frames) in 2 trials side by side, 2 evaluation and 2 shared
trials, every algorithm with tiny optimiser loops, and a ddqn trained for 4 episodes as the
cpp step's "sweep" (OUT/smoke-sweep/); it reads nothing outside OUT.

Steps (default: all four, in this order; each skips what is already done):

- ``heuristics``: ``fwuav simulate --strategy all --preset quick --uavs U --episodes 40 --seed
  EVAL_SEED`` into OUT/uNN/heuristics/: every heuristic on the evaluation trials.
- ``reference``: OUT/oracle/uNN/reference/: both oracles and the heuristics on the 10 shared
  trials of seed ORACLE_SEED (2323), copied from ``--reference-from`` (default
  runs/worlds/paper/oracle, experiments/worlds.sh's run in the paper's world: the same
  trials) when it has them (the same seed, T, trial count), else computed (``fwuav simulate
  --strategy all --oracle-trials``: the slow part of the C++ steps).
- ``cpp``: the C++ learners. ddqn and ddqn-improved: the checkpoints of ``--cpp-sweep``
  (default runs/worlds/paper: uNN/seedK/ and uNN/ddqn-improved/seedK/) flown greedy by
  ``fwuav simulate --strategy ddqn --checkpoint`` on the evaluation trials (OUT/uNN/NAME/seedK/)
  and the shared trials (OUT/oracle/uNN/NAME-seedK/), each job's training record (the sweep
  job's config.json and training.csv) copied into OUT/uNN/NAME/seedK/train/; the control
  ddqn-previous (the paper's learner with ``ddqn.communication = previous``: its neighbours'
  actions of the last timestep, what the Python learners' simultaneous moves see) trained by
  ``fwuav train --preset quick`` on the training trials of ddqn's sweep job (the train seed of
  its config.json, which a sweep's committed small files have too, e.g. docs/data/worlds/paper;
  without the sweep, those of 1000 + k) into
  OUT/uNN/ddqn-previous/seedK/train/ and flown the same way. With ``--budget-scale K`` != 1
  no sweep checkpoint has that budget: ddqn-xK (the quick preset's ddqn) and
  ddqn-previous-xK are trained here instead. ``--no-control`` leaves the control out.
- ``python``: every (algorithm, U, seed) job of ``--algorithms``: trained, then flown greedy
  (argmax / the distribution's mode) through ``fwuav.evaluate`` on the evaluation trials
  (OUT/uNN/ALGO/seedK/episodes.csv, strategy name ALGO) and the shared trials
  (OUT/oracle/uNN/ALGO-seedK/episodes.csv).
- ``sync`` (only when named): the small files of every finished job (config.json,
  episodes.csv, training.csv, timing.json; no weights or logs) copied to ``--dest`` (default
  docs/data/marl) in the same layout, to be committed; rerun it as jobs finish.

A job's folder holds, beside its episodes.csv: config.json (fwuav.evaluate's: every fwuav
parameter and the evaluation seed; under ``run.marl`` every setting of the learner, the reward,
the budget, the seeds, the library versions and the command line), training.csv
(fwuav.TrainingLog: each training episode's totals with the heuristics on the same trial, for
the report's Fig. 3), timing.json (wall seconds of training, of the training log, of both
evaluations; env steps per second; the CPU model from lscpu) and the trained weights
(policy.pt, sb3-ppo.zip). A job whose episodes.csv exists is done and skipped (episodes.csv is
written last). An interrupted job resumes: a BenchMARL job from its checkpoint (resume.pt,
every ``--checkpoint-every`` iterations, 10 by default, and at the end of training; removed
when the job is done) to the numbers of an uninterrupted run (marl_resume.py), a C++ control by
``fwuav train --resume`` (the same); an SB3 job starts afresh. A job trained in several
attempts records their number and the training seconds up to each one's last checkpoint.
``fwuav report OUT`` draws every learner of a fleet size beside the heuristics (they are all on
the same trials).

Budget: the quick preset's, 150 training episodes of T - 1 = 249 steps, times
``--budget-scale K``, in env steps. BenchMARL counts a frame per trial-timestep (one step of
one trial, all U agents acting): max_n_frames = 150 K (T - 1) = 37 350 K frames. SB3 counts
agent-steps (each UAV of each trial is one SB3 env): total_timesteps = U x 37 350 K, the same
trial-steps. fwuav train counts episodes: 150 K. Both units are in config.json
(``run.marl.budget``). Collection: 10 trials side by side, each iteration one episode of each
(BenchMARL: n_envs_per_worker = 10, collected_frames_per_batch = 10 (T - 1); SB3: 10 copies
of the parallel env, n_steps = T - 1), so 15 K iterations. Everything else is the library's
default (BenchMARL's yaml files, SB3's PPO), settable with ``--set``.

Rewards: the learners with a centralised critic or a value mixer (mappo, qmix, vdn) get the
team reward (``ddqn.reward = team``: every agent the fleet's (EE^{t+1} - EE^t) / EE^1), the
independent ones (ippo, iql, sb3-ppo) the paper's local reward (``local-change``); ``--reward
R`` or ``--reward ALGO=R`` overrides (recorded in config.json). The C++ learners use their
checkpoint's (the paper's local reward).

Seeds: training seed k of every Python learner is TRAIN_SEED_BASE + k (1000 + k): torch,
numpy and the training trials, episodes 0, 1, 2, ... of that seed (BenchMARL: env n of the 10
flies episodes n, n + 10, ...; SB3: copy i the same, through EpisodeTrials). The evaluation
trials are those of seed EVAL_SEED (4343) and the shared trials those of ORACLE_SEED (2323),
disjoint from every training trial (a trial is drawn from its seed and index). BenchMARL's own
evaluation is off (it would fly training trials).

Hyperparameters: ``--set [ALGO:]SECTION.KEY=VALUE`` (repeatable; VALUE parsed as JSON, else a
string; a dotted class name for a class-valued key), SECTION one of ``experiment`` (BenchMARL's
ExperimentConfig: lr, gamma, on_policy_collected_frames_per_batch, ...), ``algorithm`` (the
algorithm's config: entropy_coef, mixing_embed_dim, ...), ``model`` / ``critic_model``
(MlpConfig: num_cells, activation_class), ``sb3`` (PPO's arguments: learning_rate, n_steps,
batch_size, n_epochs, gamma, ent_coef, ...; ``copies``, ``net_arch``) and ``env`` (fwuav keys of
the ddqn section, which shape the agents' observation, e.g. ``env.ddqn.action_encoding=one-hot``;
other sections would change the trials). ``ALGO:`` limits a setting to one algorithm; an
``algorithm.`` key without it must exist in every selected BenchMARL algorithm. ``--tag WORD``
names a variant (job and strategy ALGO-WORD), for a tuning pass on other evaluation trials
(``--eval-seed``).

Bad input (an unknown algorithm, step or key, a bad value): one line on stderr, exit status 2,
nothing run. A failed job is logged and the others go on; the exit status is then 1. Progress
lines on stderr.

This file is the entry point (the steps run in order); the driver's modules are beside it:
marl_common.py (the protocol's names and numbers), marl_plan.py (the command line: a Plan),
marl_configs.py (the libraries' configurations and the checks of ``--set``), marl_layout.py
(the output folders, the records, sync), marl_cpp.py (the heuristics, reference and cpp steps),
marl_benchmarl.py and marl_sb3.py (the training), marl_resume.py (checkpoints and resumed
jobs), marl_python.py (the python step: each job trained, evaluated and recorded).
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from marl_common import PROG, STEPS, SYNC, BadInput, log
from marl_configs import check_settings, quiet_libraries
from marl_cpp import smoke_sweep, step_cpp, step_heuristics, step_reference
from marl_layout import step_sync
from marl_plan import Plan, parse_args
from marl_python import step_python


def main(argv: Sequence[str]) -> int:
    try:
        plan = parse_args(argv)
        quiet_libraries()
        if "python" in plan.steps_to_run:
            check_settings(plan)
    except BadInput as exc:
        sys.stderr.write("%s: error: %s\n" % (PROG, str(exc).splitlines()[0]))
        return 2
    os.makedirs(plan.out, exist_ok=True)
    if plan.steps_to_run != [SYNC]:
        log("%s into %s: U = %s, seeds %s, budget %g x quick = %d episodes of T = %d%s"
            % (", ".join(plan.steps_to_run), plan.out, ",".join(map(str, plan.uavs)),
               ",".join(map(str, plan.seeds)), plan.budget_scale, plan.episodes, plan.horizon,
               " (smoke)" if plan.smoke else ""))  # fmt: skip
    if plan.smoke and "cpp" in plan.steps_to_run and not plan.cpp_sweep_given:
        plan.cpp_sweep = smoke_sweep(plan)
    failed: list[str] = []
    steps: dict[str, Callable[[Plan], Any]] = {
        "heuristics": step_heuristics,
        "reference": step_reference,
        "cpp": step_cpp,
        "python": step_python,
        SYNC: step_sync,
    }
    start = time.time()
    for step in STEPS + (SYNC,):
        if step not in plan.steps_to_run:
            continue
        try:
            got = steps[step](plan)
            failed += got or []
        except Exception as exc:
            log("step %s FAILED: %s: %s" % (step, type(exc).__name__, exc))
            failed.append(step)
    log("done in %.0f s%s" % (time.time() - start,
                              "; FAILED: " + "; ".join(failed) if failed else ""))  # fmt: skip
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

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
  and the shared trials (OUT/oracle/uNN/NAME-seedK/); the control ddqn-previous (the paper's
  learner with ``ddqn.communication = previous``: its neighbours' actions of the last
  timestep, what the Python learners' simultaneous moves see) trained by ``fwuav train
  --preset quick`` on the training trials of ddqn's sweep job (its train seed; without the
  sweep, those of 1000 + k) into
  OUT/uNN/ddqn-previous/seedK/train/ and flown the same way. With ``--budget-scale K`` != 1
  no sweep checkpoint has that budget: ddqn-xK (the quick preset's ddqn) and
  ddqn-previous-xK are trained here instead.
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
written last); an interrupted job starts afresh. ``fwuav report OUT`` draws every learner of a
fleet size beside the heuristics (they are all on the same trials).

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
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import importlib
import importlib.metadata
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from typing import Any

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PROG = "marl"

ALGORITHMS = ("mappo", "ippo", "qmix", "vdn", "iql", "sb3-ppo")
DEFAULT_ALGORITHMS = ("mappo", "ippo", "qmix", "vdn", "sb3-ppo")
BENCHMARL_CONFIGS = {  # algorithm -> its config class in benchmarl.algorithms
    "mappo": "MappoConfig",
    "ippo": "IppoConfig",
    "qmix": "QmixConfig",
    "vdn": "VdnConfig",
    "iql": "IqlConfig",
}
SB3 = "sb3-ppo"
TEAM = "team"
LOCAL = "local-change"
REWARDS = (LOCAL, "difference", TEAM)
DEFAULT_REWARD = {
    "mappo": TEAM,
    "qmix": TEAM,
    "vdn": TEAM,
    "ippo": LOCAL,
    "iql": LOCAL,
    SB3: LOCAL,
}
CPP_CHECKPOINTS = ("ddqn", "ddqn-improved")  # flown from --cpp-sweep's checkpoints
CONTROL = "ddqn-previous"  # trained here: ddqn.communication = previous
STEPS = ("heuristics", "reference", "cpp", "python")
SYNC = "sync"  # not a default step: copies the finished jobs' small files to --dest
SMALL_FILES = ("config.json", "episodes.csv", "training.csv", "timing.json", "train-timing.json")

UAVS = (2, 6, 10, 20)
SEEDS = 3
EVAL_SEED = 4343
EVAL_EPISODES = 40
ORACLE_SEED = 2323
ORACLE_TRIALS = 10
TRAIN_SEED_BASE = 1000
QUICK_TRAIN_EPISODES = 150  # configs/quick.toml's [sweep] train_episodes
PARALLEL_TRIALS = 10  # trials collected side by side (BenchMARL envs, SB3 copies)
PRESET = "quick"

# --smoke: U = 2, one seed, T = 10, 2 evaluation and 2 shared trials, 16 training episodes
# (144 frames) in 2 trials side by side.
SMOKE_UAVS, SMOKE_STEPS, SMOKE_EVAL, SMOKE_ORACLE, SMOKE_EPISODES, SMOKE_TRIALS = 2, 10, 2, 2, 16, 2
SET_SECTIONS = ("experiment", "algorithm", "model", "critic_model", "sb3", "env")
# ExperimentConfig keys the driver owns (where BenchMARL writes; what it logs).
DRIVER_KEYS = ("save_folder", "restore_file", "loggers", "create_json", "render")
SB3_EXTRA = ("copies", "net_arch")  # not PPO arguments: the copies of the env, the MLP
VERSIONED = (
    "fwuav",
    "torch",
    "torchrl",
    "tensordict",
    "benchmarl",
    "stable_baselines3",
    "supersuit",
    "pettingzoo",
    "gymnasium",
    "numpy",
)


class BadInput(Exception):
    """Bad command-line input: one line on stderr, exit status 2."""


def log(msg: str) -> None:
    sys.stderr.write("%s %s: %s\n" % (time.strftime("%H:%M:%S"), PROG, msg))
    sys.stderr.flush()


# -- settings ----------------------------------------------------------------------------------


@dataclasses.dataclass
class Setting:
    """One ``--set [ALGO:]SECTION.KEY=VALUE``."""

    text: str
    algorithm: str | None
    section: str
    key: str
    value: Any


def parse_value(text: str) -> Any:
    """VALUE of a --set: JSON (numbers, true/false/null, lists, quoted strings), else the text
    itself as a string."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def parse_setting(text: str) -> Setting:
    m = re.fullmatch(r"(?:([a-z0-9-]+):)?([a-z0-9_]+)\.([A-Za-z0-9_.]+)=(.*)", text, re.S)
    if not m:
        raise BadInput(
            "--set %r: expected [ALGO:]SECTION.KEY=VALUE, SECTION one of %s"
            % (text, ", ".join(SET_SECTIONS))
        )
    algo, section, key, value = m.groups()
    if algo is not None and algo not in ALGORITHMS:
        raise BadInput("--set %r: unknown algorithm %r (%s)" % (text, algo, ", ".join(ALGORITHMS)))
    if section not in SET_SECTIONS:
        raise BadInput(
            "--set %r: unknown section %r (%s)" % (text, section, ", ".join(SET_SECTIONS))
        )
    if section == "env":
        if not key.startswith("ddqn.") or key == "ddqn.reward":
            raise BadInput(
                "--set %r: env keys must be ddqn.* keys other than ddqn.reward (use --reward); "
                "other sections would change the trials" % text
            )
        return Setting(text, algo, section, key, value.strip())
    if "." in key:
        raise BadInput("--set %r: %s keys have no dots" % (text, section))
    return Setting(text, algo, section, key, parse_value(value))


def resolve_class(text: str, what: str) -> type:
    """A class from its dotted name (torch.nn.ReLU)."""
    module, _, name = text.rpartition(".")
    try:
        got = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError, ValueError):
        raise BadInput("%s: %r is not an importable class" % (what, text)) from None
    if not isinstance(got, type):
        raise BadInput("%s: %r is not a class" % (what, text))
    return got


def coerce(value: Any, default: Any, what: str) -> Any:
    """`value` in the type of `default` (a setting's library default), or BadInput."""
    if default is None and isinstance(value, str) and what.split("=")[0].endswith("_class"):
        return resolve_class(value, what)  # norm_class = null by default
    if default is None or dataclasses.is_dataclass(default):
        return value
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise BadInput("%s: expected true or false, got %r" % (what, value))
        return value
    if isinstance(default, type):
        if not isinstance(value, str):
            raise BadInput("%s: expected a dotted class name, got %r" % (what, value))
        return resolve_class(value, what)
    if isinstance(default, int):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            raise BadInput("%s: expected an integer, got %r" % (what, value))
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise BadInput("%s: expected a number, got %r" % (what, value))
        return float(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise BadInput("%s: expected a string, got %r" % (what, value))
        return value
    if isinstance(default, (list, tuple)):
        if not isinstance(value, list):
            raise BadInput("%s: expected a JSON list, got %r" % (what, value))
        return value
    if isinstance(default, dict):
        if not isinstance(value, dict):
            raise BadInput("%s: expected a JSON object, got %r" % (what, value))
        return value
    return value


def jsonable(value: Any) -> Any:
    """A setting as JSON: classes by their dotted names, containers recursively."""
    if isinstance(value, type):
        return "%s.%s" % (value.__module__, value.__qualname__)
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)


# -- the run's plan ----------------------------------------------------------------------------


@dataclasses.dataclass
class Plan:
    out: str
    steps_to_run: list[str]
    algorithms: list[str]
    uavs: list[int]
    seeds: list[int]
    budget_scale: float
    settings: list[Setting]
    rewards: dict[str, str]
    eval_seed: int
    eval_episodes: int
    oracle_seed: int
    oracle_trials: int
    reference_from: str
    cpp_sweep: str
    cpp_sweep_given: bool  # --cpp-sweep given (else --smoke trains its own tiny ddqn)
    threads: int
    torch_threads: int
    fwuav_bin: str
    tag: str | None
    dest: str
    smoke: bool
    steps: int | None  # --steps T, passed to fwuav (None: the preset's)
    horizon: int  # T, the measurements of an episode
    argv: list[str]

    @property
    def budget_suffix(self) -> str:
        """The budget's part of a job's name: "" at the quick budget, else "-xK"."""
        return "" if self.budget_scale == 1 else "-x" + ("%g" % self.budget_scale).replace(".", "p")

    @property
    def suffix(self) -> str:
        """What follows a Python learner's name: the budget's part and the tag's."""
        return self.budget_suffix + ("-" + self.tag if self.tag else "")

    @property
    def episodes(self) -> int:
        """Training episodes (the quick preset's 150, or the smoke's, times the scale)."""
        base = SMOKE_EPISODES if self.smoke else QUICK_TRAIN_EPISODES
        return int(round(base * self.budget_scale))

    @property
    def trials(self) -> int:
        """Training trials side by side."""
        return SMOKE_TRIALS if self.smoke else PARALLEL_TRIALS

    def frames(self) -> int:
        """The budget in trial-steps (BenchMARL's frames)."""
        return self.episodes * (self.horizon - 1)

    def for_algorithm(self, algo: str, section: str) -> list[Setting]:
        return [s for s in self.settings if s.section == section and s.algorithm in (None, algo)]

    def env_overrides(self, algo: str) -> dict[str, Any]:
        out: dict[str, Any] = {"ddqn.reward": self.rewards[algo]}
        for s in self.for_algorithm(algo, "env"):
            out[s.key] = s.value
        return out


def applies(setting: Setting, algo: str) -> bool:
    """Whether a --set changes `algo`'s run."""
    if setting.algorithm not in (None, algo):
        return False
    if setting.section == "env":
        return True
    return (setting.section == "sb3") == (algo == SB3)


def uu(u: int) -> str:
    return "u%02d" % u


def train_seed(k: int) -> int:
    """Training seed k of the Python learners (torch, numpy and the training trials)."""
    return TRAIN_SEED_BASE + k


def parse_list(text: str, what: str) -> list[str]:
    items = [x.strip() for x in text.split(",") if x.strip()]
    if not items:
        raise BadInput("%s %r: empty" % (what, text))
    return items


def parse_int(text: str, what: str, lo: int, hi: int) -> int:
    try:
        v = int(text)
    except ValueError:
        raise BadInput("%s %r: expected an integer" % (what, text)) from None
    if not lo <= v <= hi:
        raise BadInput("%s %s: must be in [%d, %d]" % (what, text, lo, hi))
    return v


def default_binary() -> str:
    built = os.path.join(REPO, "build", "release", "src", "cli", "fwuav")
    if os.access(built, os.X_OK):
        return built
    beside = os.path.join(os.path.dirname(sys.executable), "fwuav")
    if os.access(beside, os.X_OK):
        return beside
    return shutil.which("fwuav") or built


class ArgParser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # one line, exit 2
        raise BadInput(message)


def parse_args(argv: Sequence[str]) -> Plan:
    p = ArgParser(
        prog="marl.py",
        description="Issue 22: MARL libraries on fwuav beside the paper's DDQN (see the module "
        "docstring).",
    )
    p.add_argument(
        "step", nargs="*", help="heuristics, reference, cpp, python (default: all four), sync"
    )
    p.add_argument("--dest", default="docs/data/marl", help="sync's destination")
    p.add_argument("--out", default="runs/marl", help="output folder (runs/marl)")
    p.add_argument(
        "--algorithms", default=",".join(DEFAULT_ALGORITHMS), help="of " + ", ".join(ALGORITHMS)
    )
    p.add_argument("--uavs", default=",".join(map(str, UAVS)), help="fleet sizes (2,6,10,20)")
    p.add_argument("--seeds", default=str(SEEDS), help="training seeds per job (3: 0, 1, 2)")
    p.add_argument("--seed-index", action="append", default=[], help="only these seed indices")
    p.add_argument("--budget-scale", default="1", help="K x the quick budget (1)")
    p.add_argument("--set", action="append", default=[], dest="sets", metavar="SETTING")
    p.add_argument("--reward", action="append", default=[], metavar="[ALGO=]REWARD")
    p.add_argument("--tag", default=None, help="a variant's name: jobs ALGO-TAG")
    p.add_argument("--eval-seed", default=str(EVAL_SEED))
    p.add_argument("--eval-episodes", default=str(EVAL_EPISODES))
    p.add_argument("--oracle-seed", default=str(ORACLE_SEED))
    p.add_argument("--oracle-trials", default=str(ORACLE_TRIALS))
    p.add_argument("--reference-from", default="runs/worlds/paper/oracle")
    p.add_argument("--cpp-sweep", default=None, help="runs/worlds/paper (--smoke: its own)")
    p.add_argument("--threads", default="2", help="fwuav worker threads (2)")
    p.add_argument("--torch-threads", default="1", help="torch.set_num_threads (1)")
    p.add_argument("--fwuav", default=None, help="the fwuav program (build/release/src/cli)")
    p.add_argument("--steps", default=None, help="T (the preset's 250); for tests")
    p.add_argument("--smoke", action="store_true", help="tiny budgets, U = 2, every algorithm")
    a = p.parse_args(list(argv))

    steps_to_run = list(a.step) or list(STEPS)
    for s in steps_to_run:
        if s not in STEPS + (SYNC,):
            raise BadInput("unknown step %r (%s, %s)" % (s, ", ".join(STEPS), SYNC))
    algorithms = parse_list(a.algorithms, "--algorithms")
    for algo in algorithms:
        if algo not in ALGORITHMS:
            raise BadInput("unknown algorithm %r (%s)" % (algo, ", ".join(ALGORITHMS)))
    uavs = [parse_int(x, "--uavs", 1, 100) for x in parse_list(a.uavs, "--uavs")]
    n_seeds = parse_int(a.seeds, "--seeds", 1, 100)
    seeds = list(range(n_seeds))
    if a.seed_index:
        seeds = [parse_int(x, "--seed-index", 0, n_seeds - 1) for x in a.seed_index]
    try:
        scale = float(a.budget_scale)
    except ValueError:
        raise BadInput("--budget-scale %r: expected a number" % a.budget_scale) from None
    if not (math.isfinite(scale) and scale > 0):
        raise BadInput("--budget-scale %r: must be > 0" % a.budget_scale)
    if a.tag is not None and not re.fullmatch(r"[a-z0-9]+", a.tag):
        raise BadInput("--tag %r: expected one word of a-z, 0-9" % a.tag)
    rewards = {algo: DEFAULT_REWARD[algo] for algo in ALGORITHMS}
    for r in a.reward:
        algo, _, name = r.rpartition("=")
        if name not in REWARDS:
            raise BadInput("--reward %r: expected one of %s" % (r, ", ".join(REWARDS)))
        if algo and algo not in ALGORITHMS:
            raise BadInput("--reward %r: unknown algorithm %r" % (r, algo))
        for x in [algo] if algo else ALGORITHMS:
            rewards[x] = name
    steps = parse_int(a.steps, "--steps", 2, 100000) if a.steps is not None else None
    plan = Plan(
        out=a.out,
        steps_to_run=steps_to_run,
        algorithms=algorithms,
        uavs=uavs,
        seeds=seeds,
        budget_scale=scale,
        settings=[parse_setting(s) for s in a.sets],
        rewards=rewards,
        eval_seed=parse_int(a.eval_seed, "--eval-seed", 0, 2**63 - 1),
        eval_episodes=parse_int(a.eval_episodes, "--eval-episodes", 1, 100000),
        oracle_seed=parse_int(a.oracle_seed, "--oracle-seed", 0, 2**63 - 1),
        oracle_trials=parse_int(a.oracle_trials, "--oracle-trials", 0, 10000),
        reference_from=a.reference_from,
        cpp_sweep=a.cpp_sweep or "runs/worlds/paper",
        cpp_sweep_given=a.cpp_sweep is not None,
        threads=parse_int(a.threads, "--threads", 1, 256),
        torch_threads=parse_int(a.torch_threads, "--torch-threads", 1, 256),
        fwuav_bin=a.fwuav or os.environ.get("FWUAV_BIN") or default_binary(),
        tag=a.tag,
        dest=a.dest,
        smoke=bool(a.smoke),
        steps=steps,
        horizon=0,
        argv=list(argv),
    )
    if plan.smoke:
        plan.uavs, plan.seeds, plan.steps = [SMOKE_UAVS], [0], SMOKE_STEPS
        plan.eval_episodes, plan.oracle_trials = SMOKE_EVAL, SMOKE_ORACLE
        if a.algorithms == ",".join(DEFAULT_ALGORITHMS):
            plan.algorithms = list(ALGORITHMS)
    if plan.steps is not None:
        plan.horizon = plan.steps
    else:
        import fwuav

        plan.horizon = int(fwuav._core.load_config(None, PRESET, []).get("flight.steps"))
    for seed, what in ((plan.eval_seed, "--eval-seed"), (plan.oracle_seed, "--oracle-seed")):
        if any(seed == train_seed(k) for k in plan.seeds):
            raise BadInput("%s %d: a training seed (%d + k)" % (what, seed, TRAIN_SEED_BASE))
    if not plan.algorithms:
        raise BadInput("--algorithms: none")
    if SYNC in steps_to_run and not os.path.isdir(plan.out):
        raise BadInput("sync: %s: no such folder" % plan.out)
    if ("cpp" in steps_to_run or "heuristics" in steps_to_run or "reference" in steps_to_run) and (
        not os.access(plan.fwuav_bin, os.X_OK)
    ):
        raise BadInput("%s: no fwuav program (build it, or give --fwuav)" % plan.fwuav_bin)
    return plan


# -- validation of the settings against the libraries -------------------------------------------


def benchmarl_defaults(algo: str) -> dict[str, Any]:
    """{section: config object} of a BenchMARL algorithm, from the package's yaml files."""
    from benchmarl import algorithms
    from benchmarl.experiment import ExperimentConfig
    from benchmarl.models.mlp import MlpConfig

    cls = getattr(algorithms, BENCHMARL_CONFIGS[algo])
    return {
        "experiment": ExperimentConfig.get_from_yaml(),
        "algorithm": cls.get_from_yaml(),
        "model": MlpConfig.get_from_yaml(),
        "critic_model": MlpConfig.get_from_yaml(),
    }


def sb3_defaults(plan: Plan) -> dict[str, Any]:
    """SB3 PPO's arguments at their defaults, with the driver's budget-shaping ones."""
    import inspect

    from stable_baselines3 import PPO

    sig = inspect.signature(PPO.__init__)
    skip = {"self", "policy", "env", "seed", "device", "verbose", "_init_setup_model"}
    out: dict[str, Any] = {
        k: v.default
        for k, v in sig.parameters.items()
        if k not in skip and v.default is not inspect.Parameter.empty
    }
    out["n_steps"] = plan.horizon - 1  # one episode of each copy per rollout
    out["copies"] = plan.trials
    out["net_arch"] = None  # SB3's default MLP (64, 64) for actor and critic
    if plan.smoke:
        out.update(batch_size=4 * (plan.horizon - 1), n_epochs=2)
    return out


def benchmarl_budget(plan: Plan, cfg: Any, folder: str | None) -> None:
    """The driver's ExperimentConfig settings: the budget, the collection, no evaluation, no
    loggers, CPU, the save folder."""
    n, steps = plan.trials, plan.horizon - 1
    cfg.sampling_device = cfg.train_device = cfg.buffer_device = "cpu"
    cfg.max_n_frames = plan.frames()
    cfg.max_n_iters = None
    cfg.on_policy_n_envs_per_worker = cfg.off_policy_n_envs_per_worker = n
    per_batch = n * steps * (2 if plan.smoke else 1)
    cfg.on_policy_collected_frames_per_batch = cfg.off_policy_collected_frames_per_batch = per_batch
    cfg.evaluation = False  # it would fly training trials; fwuav.evaluate flies held-out ones
    cfg.evaluation_episodes = 1  # the size of BenchMARL's test env (built for its specs)
    cfg.render = False
    cfg.loggers = []
    cfg.create_json = False
    cfg.checkpoint_interval = 0
    cfg.checkpoint_at_end = False
    cfg.save_folder = folder
    if plan.smoke:
        cfg.on_policy_n_minibatch_iters = 2
        cfg.on_policy_minibatch_size = per_batch
        cfg.off_policy_n_optimizer_steps = 4
        cfg.off_policy_train_batch_size = 32


def apply_settings(plan: Plan, algo: str, sections: dict[str, Any]) -> None:
    """The --set settings of `algo` applied to its config objects / dict (BadInput if a key is
    unknown or a value of the wrong type)."""
    for s in plan.settings:
        if s.algorithm not in (None, algo) or s.section == "env":
            continue
        if s.section not in sections:
            continue
        target = sections[s.section]
        what = "--set %s" % s.text
        if isinstance(target, dict):
            if s.key not in target:
                raise BadInput("%s: %s has no key %r" % (what, algo, s.key))
            target[s.key] = coerce(s.value, target[s.key], what)
            continue
        names = {f.name for f in dataclasses.fields(target)}
        if s.key not in names:
            raise BadInput("%s: %s's %s config has no key %r" % (what, algo, s.section, s.key))
        if s.section == "experiment" and s.key in DRIVER_KEYS:
            raise BadInput("%s: %s is set by the driver" % (what, s.key))
        setattr(target, s.key, coerce(s.value, getattr(target, s.key), what))


def check_settings(plan: Plan) -> None:
    """Every --set applies to at least one selected algorithm and is valid for each it applies
    to (BadInput otherwise); the collection divides into the envs."""
    selected = plan.algorithms
    bench = [a for a in selected if a in BENCHMARL_CONFIGS]
    for s in plan.settings:
        algos = [s.algorithm] if s.algorithm else selected
        if s.algorithm and s.algorithm not in selected:
            raise BadInput("--set %s: %s is not in --algorithms" % (s.text, s.algorithm))
        if s.section == "sb3" and SB3 not in algos:
            raise BadInput("--set %s: sb3 keys apply to sb3-ppo, which is not selected" % s.text)
        if s.section in ("experiment", "algorithm", "model", "critic_model"):
            if not [a for a in algos if a in BENCHMARL_CONFIGS]:
                raise BadInput(
                    "--set %s: %s keys apply to the BenchMARL algorithms (%s), none selected"
                    % (s.text, s.section, ", ".join(BENCHMARL_CONFIGS))
                )
    for s in plan.settings:  # algorithm keys: in every selected algorithm they apply to
        if s.section == "algorithm" and s.algorithm is None:
            lacking = [
                a
                for a in bench
                if s.key not in {f.name for f in dataclasses.fields(_algorithm_cls(a))}
            ]
            if lacking:
                raise BadInput(
                    "--set %s: %s has no algorithm key %r (prefix the setting with ALGO:)"
                    % (s.text, lacking[0], s.key)
                )
    for algo in bench:
        sections = benchmarl_defaults(algo)
        benchmarl_budget(plan, sections["experiment"], None)
        apply_settings(plan, algo, sections)
        cfg = sections["experiment"]
        for policy in ("on", "off"):
            per = getattr(cfg, "%s_policy_collected_frames_per_batch" % policy)
            envs = getattr(cfg, "%s_policy_n_envs_per_worker" % policy)
            if envs < 1 or per < 1 or per % envs:
                raise BadInput(
                    "%s: %s_policy_collected_frames_per_batch = %d is not a multiple of "
                    "%s_policy_n_envs_per_worker = %d" % (algo, policy, per, policy, envs)
                )
    if SB3 in selected:
        apply_settings(plan, SB3, {"sb3": sb3_defaults(plan)})
    for algo in selected:
        env = plan.env_overrides(algo)
        try:
            import fwuav

            fwuav._core.load_config(None, PRESET, ["%s=%s" % kv for kv in env.items()])
        except ValueError as exc:
            raise BadInput("%s: %s" % (algo, str(exc).splitlines()[0])) from None


def _algorithm_cls(algo: str) -> Any:
    from benchmarl import algorithms

    return getattr(algorithms, BENCHMARL_CONFIGS[algo])


# -- helpers -----------------------------------------------------------------------------------


def cpu_model() -> str:
    try:
        text = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        for line in text.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    from fwuav.evaluation import cpu_model as proc_cpu

    return proc_cpu()


def versions() -> dict[str, str]:
    out = {}
    for name in VERSIONED:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = ""
    out["python"] = sys.version.split()[0]
    try:
        commit = subprocess.run(
            ["git", "-C", REPO, "rev-parse", "HEAD"], capture_output=True, text=True, check=False
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=False,
        ).stdout.strip()
        out["commit"] = commit + ("-dirty" if dirty else "")
    except OSError:
        out["commit"] = ""
    return out


def write_json(path: str, doc: Mapping[str, Any]) -> None:
    from fwuav.csvio import write_text_atomically

    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    write_text_atomically(path, json.dumps(jsonable(doc), indent=2, sort_keys=True) + "\n")


def read_json(path: str) -> Any:
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def finish(staging: str, folder: str, marl: Mapping[str, Any] | None = None) -> None:
    """Moves a run's config.json (with ``run.marl`` = `marl` added) and then its episodes.csv
    from `staging` into `folder` (episodes.csv last: it marks the job done)."""
    cfg_path = os.path.join(staging, "config.json")
    if marl is not None:
        doc = read_json(cfg_path)
        doc.setdefault("run", {})["marl"] = jsonable(marl)
        write_json(cfg_path, doc)
    os.replace(cfg_path, os.path.join(folder, "config.json"))
    for name in os.listdir(staging):
        if name != "episodes.csv":
            os.replace(os.path.join(staging, name), os.path.join(folder, name))
    os.replace(os.path.join(staging, "episodes.csv"), os.path.join(folder, "episodes.csv"))
    os.rmdir(staging)


def partial(folder: str) -> str:
    """The hidden staging folder beside `folder` (fwuav report's folder scan skips it)."""
    return os.path.join(os.path.dirname(folder), "." + os.path.basename(folder) + ".partial")


def fresh_folder(folder: str) -> None:
    """An unfinished job's folder emptied (an interrupted job starts afresh)."""
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)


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


def step_heuristics(plan: Plan) -> None:
    for u in plan.uavs:
        folder = os.path.join(plan.out, uu(u), "heuristics")
        if os.path.isfile(os.path.join(folder, "episodes.csv")):
            continue
        log("heuristics at U = %d (%d trials of seed %d)" % (u, plan.eval_episodes, plan.eval_seed))
        staging = partial(folder)
        fresh_folder(staging)
        os.makedirs(folder, exist_ok=True)
        wall = run_fwuav(
            plan,
            ["simulate", "--strategy", "all", "--preset", PRESET, "--uavs", str(u)]
            + ["--episodes", str(plan.eval_episodes), "--seed", str(plan.eval_seed)]
            + ["--threads", str(plan.threads), *steps_args(plan), "--out", staging],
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
        staging = partial(folder)
        fresh_folder(staging)
        os.makedirs(folder, exist_ok=True)
        wall = run_fwuav(
            plan,
            ["simulate", "--preset", PRESET, "--strategy", "all", "--uavs", str(u)]
            + ["--oracle-trials", str(plan.oracle_trials), "--episodes", str(plan.oracle_trials)]
            + ["--seed", str(plan.oracle_seed), "--threads", str(plan.threads)]
            + [*steps_args(plan), "--out", staging],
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


def sweep_checkpoint(plan: Plan, u: int, learner: str, k: int) -> str | None:
    """The train folder of `learner`'s seed-k job at U = u in --cpp-sweep (uNN/[NAME/]seedK/, or
    uNN/[NAME/] for a one-seed sweep), or None."""
    base = os.path.join(plan.cpp_sweep, uu(u))
    if learner != "ddqn":
        base = os.path.join(base, learner)
    for d in (os.path.join(base, "seed%d" % k), base if k == 0 else None):
        if d and os.path.isfile(os.path.join(d, "checkpoint.safetensors")):
            return d
    return None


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
        staging = partial(shared)
        fresh_folder(staging)
        os.makedirs(shared, exist_ok=True)
        shared_s = run_fwuav(
            plan,
            common
            + ["--episodes", str(plan.oracle_trials), "--seed", str(plan.oracle_seed)]
            + ["--out", staging],
            shared + ".log",
        )
        finish(staging, shared)
    staging = partial(folder)
    fresh_folder(staging)
    os.makedirs(folder, exist_ok=True)
    eval_s = run_fwuav(
        plan,
        common
        + ["--episodes", str(plan.eval_episodes), "--seed", str(plan.eval_seed)]
        + ["--out", staging],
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
    ddqn = sweep_checkpoint(plan, u, "ddqn", k)
    seed, source = train_seed(k), "train_seed(k) = %d + k" % TRAIN_SEED_BASE
    if ddqn is not None and os.path.isfile(os.path.join(ddqn, "config.json")):
        seed = int(read_json(os.path.join(ddqn, "config.json"))["seed"])
        source = "the train seed of %s" % ddqn
    steps = plan.horizon
    if not os.path.isfile(done):
        log("%s at U = %d, seed %d: fwuav train (%d episodes)" % (name, u, k, plan.episodes))
        resume = ["--resume"] if os.path.isfile(os.path.join(train_dir, "config.json")) else []
        args = ["train", "--preset", PRESET, "--uavs", str(u), "--seed", str(seed)]
        args += ["--episodes", str(plan.episodes), "--threads", str(plan.threads)]
        args += [*extra, "--set", "ddqn.name=%s" % name, *steps_args(plan), *resume]
        wall = run_fwuav(plan, args + ["--out", train_dir], os.path.join(folder, "train.log"))
        frames = plan.episodes * (steps - 1)
        write_json(
            done,
            {
                "train_s": wall,
                "env_steps": frames,
                "env_steps_per_s": frames / wall,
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
                    if os.path.isfile(os.path.join(folder, "episodes.csv")):
                        continue
                    ckpt = sweep_checkpoint(plan, u, learner, k)
                    if ckpt is None:
                        log("%s at U = %d, seed %d: no checkpoint in %s, skipped"
                            % (learner, u, k, plan.cpp_sweep))  # fmt: skip
                        continue
                    log("%s at U = %d, seed %d: %s" % (learner, u, k, ckpt))
                    cpp_evaluate(plan, u, k, learner, ckpt, sweep_timing(ckpt, plan.horizon))
            else:  # no sweep has this budget: the paper's ddqn trained here too
                cpp_train(plan, u, k, "ddqn" + sx, [])
            cpp_train(plan, u, k, CONTROL + sx, ["--set", "ddqn.communication=previous"])


# -- the Python learners -------------------------------------------------------------------------


class EpisodeTotals:
    """Per trial n of a batch of N trials collected side by side (episode n + j N of the
    training seed in its j-th episode), the sums of throughput and energy over an episode's
    measurements (its reset's, t = 1, and every step's), handed to a TrainingLog as each
    episode ends, in episode order."""

    def __init__(self, train_log: Any, n: int) -> None:
        import numpy as np

        self.log, self.n = train_log, n
        self.bits = np.zeros(n)
        self.joules = np.zeros(n)
        self.count = np.zeros(n, dtype=np.int64)
        self.epsilon = [math.nan] * n
        self.fresh = [True] * n
        self.seconds = 0.0  # spent in the log (its heuristics' episodes)
        self.ended = 0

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


class Progress:
    """A progress line on stderr now and then (every 10 % of the budget or 60 s)."""

    def __init__(self, what: str, total: int, unit: str) -> None:
        self.what, self.total, self.unit = what, total, unit
        self.start = self.last = time.time()
        self.shown = 0.0

    def update(self, done: int) -> None:
        now = time.time()
        share = done / self.total if self.total else 1.0
        if share - self.shown >= 0.1 or now - self.last >= 60 or done >= self.total:
            self.shown, self.last = share, now
            elapsed = now - self.start
            eta = elapsed / share - elapsed if share > 0 else math.nan
            log("%s: %d/%d %s (%.0f %%), %.0f s, ~%.0f s to go"
                % (self.what, done, self.total, self.unit, 100 * share, elapsed, eta))  # fmt: skip


def train_benchmarl(plan: Plan, algo: str, u: int, k: int, folder: str, name: str) -> Any:
    """Trains one BenchMARL job; returns (fwuav policy, settings, train record)."""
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
    overrides = plan.env_overrides(algo)
    task_config = {
        "uavs": u,
        "steps": plan.horizon,
        "preset": PRESET,
        "overrides": overrides,
        "threads": min(plan.threads, n),
    }
    task = FwuavTask.FWUAV.get_task(config=task_config)  # type: ignore[attr-defined]  # an Enum member
    seed = train_seed(k)
    train_log = fwuav.TrainingLog(
        folder, name, uavs=u, seed=seed, preset=PRESET, overrides=overrides, steps=plan.horizon
    )
    totals = EpisodeTotals(train_log, n)
    progress = Progress("%s U = %d seed %d" % (name, u, k), cfg.get_max_n_frames(on_policy),
                        "frames")  # fmt: skip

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
    start = time.time()
    experiment.run()
    wall = time.time() - start
    torch.save(experiment.policy.state_dict(), os.path.join(folder, "policy.pt"))
    record = {
        "train_wall_s": wall,
        "log_s": totals.seconds,
        "train_s": wall - totals.seconds,
        "env_steps": int(experiment.total_frames),
        "agent_steps": int(experiment.total_frames) * u,
        "iterations": int(experiment.n_iters_performed),
        "training_episodes": totals.ended,
        "benchmarl_folder": str(experiment.folder_name),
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


def python_job(plan: Plan, algo: str, u: int, k: int) -> None:
    """Trains and evaluates one (algorithm, U, seed) job, unless it is done."""
    import torch

    import fwuav

    name = algo + plan.suffix
    folder = os.path.join(plan.out, uu(u), name, "seed%d" % k)
    if os.path.isfile(os.path.join(folder, "episodes.csv")):
        return
    log("%s at U = %d, seed %d: training (%d frames)" % (name, u, k, plan.frames()))
    fresh_folder(folder)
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
        "argv": [sys.executable, os.path.abspath(__file__), *plan.argv],
        "smoke": plan.smoke,
    }
    finish(staging, folder, marl)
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


def step_sync(plan: Plan) -> None:
    """Copies the small files (SMALL_FILES: no weights, logs or BenchMARL folders) of every
    finished job of OUT (a folder with episodes.csv, and a C++ control's train/ below it) to
    --dest, in the same layout: what is committed, and what marl_summary.py and fwuav report
    read. Rerun it as jobs finish."""
    jobs = 0
    for root, dirs, files in os.walk(plan.out):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d != "smoke-sweep")
        rel = os.path.relpath(root, plan.out)
        finished = "episodes.csv" in files or (
            os.path.basename(root) == "train"
            and os.path.isfile(os.path.join(os.path.dirname(root), "episodes.csv"))
        )
        if not finished or rel == ".":
            continue
        os.makedirs(os.path.join(plan.dest, rel), exist_ok=True)
        for f in SMALL_FILES:
            if f in files:
                shutil.copy2(os.path.join(root, f), os.path.join(plan.dest, rel, f))
        jobs += "episodes.csv" in files
    log("sync: %d finished runs copied from %s to %s" % (jobs, plan.out, plan.dest))


def quiet_libraries() -> None:
    """No tqdm bars, deprecation warnings or INFO lines from the libraries on stderr (called
    again after their imports: torchrl installs warning filters of its own)."""
    import logging
    import warnings

    os.environ.setdefault("TQDM_DISABLE", "1")
    os.environ.setdefault("RL_LOGGING_LEVEL", "WARNING")
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    logging.getLogger("torchrl").setLevel(logging.WARNING)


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


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""experiments/marl.py's command line: the options parsed and checked into a Plan (the steps,
algorithms, fleet sizes, seeds, budget, rewards, trials and paths of the run) and the
``--set`` settings parsed (their values are checked against the libraries by marl_configs.py).
Bad input raises BadInput."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import re
import shutil
import sys
from collections.abc import Sequence
from typing import Any

from marl_common import (
    ALGORITHMS,
    CHECKPOINT_EVERY,
    DEFAULT_ALGORITHMS,
    DEFAULT_REWARD,
    EVAL_EPISODES,
    EVAL_SEED,
    ORACLE_SEED,
    ORACLE_TRIALS,
    PARALLEL_TRIALS,
    PRESET,
    QUICK_TRAIN_EPISODES,
    REPO,
    REWARDS,
    SB3,
    SEEDS,
    SET_SECTIONS,
    SMOKE_EPISODES,
    SMOKE_EVAL,
    SMOKE_ORACLE,
    SMOKE_STEPS,
    SMOKE_TRIALS,
    SMOKE_UAVS,
    STEPS,
    SYNC,
    TRAIN_SEED_BASE,
    UAVS,
    BadInput,
    train_seed,
)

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
    checkpoint_every: int  # BenchMARL iterations between a job's checkpoints (0: none)
    fwuav_bin: str
    tag: str | None
    control: bool  # the cpp step trains the protocol's control (ddqn-previous); --no-control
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
    p.add_argument(
        "--checkpoint-every",
        default=str(CHECKPOINT_EVERY),
        help="BenchMARL iterations between a job's checkpoints (%d; 0: none)" % CHECKPOINT_EVERY,
    )
    p.add_argument("--fwuav", default=None, help="the fwuav program (build/release/src/cli)")
    p.add_argument("--steps", default=None, help="T (the preset's 250); for tests")
    p.add_argument(
        "--no-control",
        action="store_true",
        help="cpp: leave out the protocol's control (ddqn-previous[-xK])",
    )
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
        checkpoint_every=parse_int(a.checkpoint_every, "--checkpoint-every", 0, 1000000),
        fwuav_bin=a.fwuav or os.environ.get("FWUAV_BIN") or default_binary(),
        tag=a.tag,
        control=not a.no_control,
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

"""experiments/marl.py's vocabulary: the protocol's names and numbers (the algorithms, rewards,
steps, seeds, trial counts, the budget's base and the --smoke sizes), the bad-input exception,
the progress lines on stderr, the folder name of a fleet size and the training seed of an
index. Every other marl_*.py module (other than marl_summary.py) builds on these."""

from __future__ import annotations

import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PROG = "marl"
DRIVER = os.path.join(HERE, "marl.py")  # the entry point (config.json's argv)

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
CHECKPOINT_EVERY = 10  # BenchMARL iterations between a job's checkpoints (marl_resume.py)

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


def uu(u: int) -> str:
    return "u%02d" % u


def train_seed(k: int) -> int:
    """Training seed k of the Python learners (torch, numpy and the training trials)."""
    return TRAIN_SEED_BASE + k


class Progress:
    """A progress line on stderr now and then (every 10 % of the budget or 60 s); `first`: the
    units done before this process started (a resumed job), left out of the time to go."""

    def __init__(self, what: str, total: int, unit: str, first: int = 0) -> None:
        self.what, self.total, self.unit, self.first = what, total, unit, first
        self.start = self.last = time.time()
        self.shown = first / total if total else 0.0

    def update(self, done: int) -> None:
        now = time.time()
        share = done / self.total if self.total else 1.0
        if share - self.shown >= 0.1 or now - self.last >= 60 or done >= self.total:
            self.shown, self.last = share, now
            elapsed = now - self.start
            here = (done - self.first) / (self.total - self.first) if self.total > self.first else 1
            eta = elapsed / here - elapsed if here > 0 else math.nan
            log("%s: %d/%d %s (%.0f %%), %.0f s, ~%.0f s to go"
                % (self.what, done, self.total, self.unit, 100 * share, elapsed, eta))  # fmt: skip

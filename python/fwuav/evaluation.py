"""``fwuav.evaluate``: a Python policy flown on the trials of ``fwuav evaluate``, with its
episodes written as the CLI writes them, so that ``fwuav report`` draws it beside the C++
strategies.

(The module is ``fwuav.evaluation``, not ``fwuav.evaluate``: a submodule of that name would
replace the function ``fwuav.evaluate`` once imported.)
"""

from __future__ import annotations

import json
import math
import numbers
import os
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from . import _common, _core, policies
from .csvio import EPISODES_COLUMNS, write_text_atomically

PROTOCOLS = ("parallel", "aec")
MAX_EPISODES = _core.MAX_EPISODES  # as `fwuav evaluate --episodes` (sim/limits.h)
_NAME = re.compile(r"[A-Za-z0-9_]+(?:[-.][A-Za-z0-9_]+)*")

#: One row of episodes.csv: {column: value} (ints, the strategy name, floats).
EpisodeRow = dict[str, Any]


class PolicyError(RuntimeError):
    """A policy failed while it was flown: it raised, or gave something that is not an action
    (0..4). The message names the policy, the agent and the episode."""


def csv_double(x: float) -> str:
    """A number as the CLI writes it: C's "%.17g" (17 significant digits; "-nan" as glibc)."""
    x = float(x)
    if math.isnan(x):
        return "-nan" if math.copysign(1.0, x) < 0 else "nan"
    return "%.17g" % x


def episodes_csv(rows: Sequence[Mapping[str, Any]]) -> str:
    """episodes.csv's text of `rows`, byte for byte as ``fwuav simulate`` writes it."""
    out = [",".join(EPISODES_COLUMNS)]
    for r in rows:
        out.append(
            "%d,%s,%d,%d,%s"
            % (
                r["episode"],
                r["strategy"],
                r["uavs"],
                r["users"],
                ",".join(csv_double(r[c]) for c in EPISODES_COLUMNS[4:]),
            )
        )
    return "\n".join(out) + "\n"


def check_name(name: Any) -> str:
    """A strategy name for a Python policy: words of letters, digits and '_' joined by '-' or
    '.', at most 40 characters, and not a heuristic's or an oracle's name."""
    if not isinstance(name, str) or not _NAME.fullmatch(name) or len(name) > 40:
        raise ValueError(
            f"name = {name!r}: expected words of letters, digits and _ joined by - or . "
            "(at most 40 characters), e.g. 'ppo'"
        )
    if name in _core.strategies():
        raise ValueError(
            f"name = {name!r}: that is the name of a C++ heuristic or oracle; give the policy "
            "its own name"
        )
    return name


def _integer(what: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{what} = {value!r}: expected an integer")
    if not lo <= int(value) <= hi:
        raise ValueError(f"{what} = {value}: must be in [{lo}, {hi}]")
    return int(value)


def run_config(
    policy: Any,
    steps: int | None,
    config: _common.ConfigLike,
    preset: str | None,
    overrides: Mapping[str, Any] | None,
    world: str | None = None,
) -> _core.Config:
    """The configuration a policy is flown with, as ``fwuav evaluate`` builds it: without
    ``config`` and ``preset``, the policy's own ``config`` (a checkpoint's) if it has one, under
    ``overrides`` and ``steps``; with them, that configuration but the policy's ``ddqn``
    section (its network must match its weights)."""
    own = getattr(policy, "config", None)
    own = own if isinstance(own, _core.Config) else None
    if own is not None and config is None and preset is None:
        return _common.build_config(steps, own, None, overrides, world)
    cfg = _common.build_config(steps, config, preset, overrides, world)
    if own is not None:
        doc = json.loads(cfg.to_json())
        doc["ddqn"] = json.loads(own.to_json())["ddqn"]
        cfg = _core.config_from_json(json.dumps(doc))
    return cfg


def fly_strategy(session: _core.Session, seed: int, episode: int, strategy: str) -> EpisodeRow:
    """Totals of C++ strategy `strategy` (a heuristic or an oracle) on trial `episode` of
    `seed`, flown as ``fwuav simulate`` flies it (un-normalised: norm_* are nan)."""
    session.reset(seed, episode, strategy)
    while not session.done:
        session.step(session.policy_actions(strategy))
    return totals(session, episode, strategy)


def totals(session: _core.Session, episode: int, strategy: str) -> EpisodeRow:
    """The row of the episode `session` has just finished (norm_* nan until normalised)."""
    if not session.done:
        raise RuntimeError("the episode has not ended")
    world = session.world()
    tp, en = float(world["total_throughput_bits"]), float(world["total_energy_j"])
    return {
        "episode": episode,
        "strategy": strategy,
        "uavs": session.uavs,
        "users": len(world["user_x_m"]),
        "throughput_bits": tp,
        "energy_j": en,
        "ee_bits_per_j": tp / en,
        "norm_ee": math.nan,
        "norm_throughput": math.nan,
        "norm_energy": math.nan,
    }


def normalise(row: EpisodeRow, baseline: Mapping[str, Any]) -> EpisodeRow:
    """`row` with norm_* against `baseline` (min-radius on the same trial), as Normalise of
    src/experiments/episode.cc."""
    row["norm_ee"] = row["ee_bits_per_j"] / baseline["ee_bits_per_j"]
    row["norm_throughput"] = row["throughput_bits"] / baseline["throughput_bits"]
    row["norm_energy"] = row["energy_j"] / baseline["energy_j"]
    return row


class _Flyer:
    """One policy on one env: the episodes of a seed, each checked action by action."""

    def __init__(self, policy: Any, name: str, env: Any, protocol: str, seed: int) -> None:
        self.act: Callable[[str, np.ndarray], Any] = policies.act_function(policy)
        self.start = policies.policy_start(policy)
        self.name, self.env, self.protocol, self.seed = name, env, protocol, seed
        bind = getattr(policy, "bind", None)
        if callable(bind):
            bind(env)

    def action(self, agent: str, observation: np.ndarray, episode: int) -> int:
        where = f"policy {self.name!r}, {agent}, episode {episode} (seed {self.seed})"
        try:
            action = self.act(agent, observation)
        except Exception as exc:
            raise PolicyError(f"{where}: the policy raised {type(exc).__name__}: {exc}") from exc
        if action is None:
            raise PolicyError(
                f"{where}: the policy returned None, not an action in {_common.ACTION_RANGE}"
            )
        try:
            return _common.check_action(agent, action)
        except ValueError as exc:
            raise PolicyError(f"{where}: {exc}") from None

    def episode(self, episode: int) -> EpisodeRow:
        options: dict[str, Any] = {"episode": episode}
        if self.start is not None:
            options["strategy"] = self.start
        env = self.env
        if self.protocol == "parallel":
            obs, _ = env.reset(seed=self.seed, options=options)
            while env.agents:
                actions = {a: self.action(a, obs[a], episode) for a in env.agents}
                obs, _, _, _, _ = env.step(actions)
        else:
            env.reset(seed=self.seed, options=options)
            for agent in env.agent_iter():
                observation, _, terminated, truncated, _ = env.last()
                if terminated or truncated:
                    env.step(None)
                else:
                    env.step(self.action(agent, observation, episode))
        return totals(env.unwrapped._session, episode, self.name)


def evaluate(
    policy: Any,
    *,
    uavs: int,
    episodes: int,
    seed: int,
    name: str,
    out: str | os.PathLike[str] | None = None,
    config: _common.ConfigLike = None,
    preset: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    steps: int | None = None,
    protocol: str = "parallel",
    world: str | None = None,
) -> list[EpisodeRow]:
    """Flies `policy` (its actions as it gives them: evaluate adds no exploration) on the trials
    of ``fwuav evaluate --seed SEED --episodes N`` (episode k: trial k of the seed, for
    k < `episodes`) and returns one episodes.csv row per trial under strategy `name`,
    normalised to the min-radius orbit on the same trial, as the CLI computes them (the same
    totals to the last bit for the same actions).

    `policy`: an object with ``act(agent, observation) -> int`` or such a callable, optionally
    with ``start`` (the strategy whose start it flies from: "energy-saving", "hover", ...; None
    for the learners' start), ``bind(env)`` (called with the env it flies) and ``config`` (its
    training configuration; see :mod:`fwuav.policies`). `name`: its strategy name in the rows
    (not a heuristic's or an oracle's). `protocol`: "parallel" (:func:`fwuav.parallel_env`,
    simultaneous moves) or "aec" (:func:`fwuav.aec_env`, the paper's turn order, in which a
    checkpoint of ``fwuav train`` flies as ``fwuav evaluate`` flies it). `config`, `preset`,
    `overrides`, `steps`, `world`: the configuration, as for the envs; without `config` and
    `preset` a policy's own ``config`` is used (a checkpoint's, as ``fwuav evaluate`` does),
    with `world` (``fwuav evaluate --world``) laid over it.

    With `out`, also writes OUT/episodes.csv (byte for byte the CLI's format) and
    OUT/config.json (every parameter, the seed, "run": how it was flown), each atomically and
    only after every episode has been flown. ``fwuav report`` draws such a folder beside a
    sweep's when it sits below the sweep's fleet folder (``SWEEP/u04/ppo/`` for U = 4) and was
    flown on the sweep's evaluation trials (`seed` = that folder's ``run.eval_seed``, the same
    configuration and number of episodes).

    Raises ValueError for bad arguments and :class:`PolicyError` (naming the agent and the
    episode) when the policy raises or gives something that is not an action in 0..4; then
    nothing is written.
    """
    name = check_name(name)
    u = _integer("uavs", uavs, 1, _core.MAX_UAVS)
    n = _integer("episodes", episodes, 1, MAX_EPISODES)
    s = _integer("seed", seed, 0, _common.MAX_SEED)
    if protocol not in PROTOCOLS:
        raise ValueError(f"protocol = {protocol!r}: expected 'parallel' or 'aec'")
    if isinstance(policy, policies.CheckpointPolicy) and policy.uavs != u:
        raise ValueError(f"uavs = {u}: the checkpoint's fleet has {policy.uavs} UAVs")
    cfg = run_config(policy, steps, config, preset, overrides, world)
    from .aec import FwuavAECEnv
    from .parallel import FwuavParallelEnv

    make_env = FwuavParallelEnv if protocol == "parallel" else FwuavAECEnv
    flyer = _Flyer(policy, name, make_env(uavs=u, config=cfg), protocol, s)
    baseline = _core.Session(cfg, u, None, "previous")
    rows = []
    for k in range(n):
        base = fly_strategy(baseline, s, k, "min-radius")
        rows.append(normalise(flyer.episode(k), base))
    if out is not None:
        run = {
            "api": "fwuav.evaluate",
            "eval_seed": s,  # the trials' seed, as a sweep job's (fwuav.report.trials pairs by it)
            "strategies": [name],
            "uavs": u,
            "episodes": n,
            "protocol": protocol,
            "start": flyer.start or "",
            "policy": type(policy).__qualname__,
            "checkpoint": getattr(policy, "path", "")
            if isinstance(policy, policies.CheckpointPolicy)
            else "",
            "world": world or "",
        }
        write_run(out, "episodes.csv", episodes_csv(rows), cfg, "evaluate", s, run)
    return rows


def cpu_model(cpuinfo: str | None = None) -> str:
    """The CPU model as the fwuav program records it (util/machine.h's CpuModel, through the
    extension): the first processor's "model name" with its "cpu family" and "model" numbers,
    e.g. "AMD EPYC (family 26, model 2)" (virtual machines often name only the brand), the name
    alone where the numbers are missing, "unknown" without a name or a readable file. `cpuinfo`:
    another file than this machine's /proc/cpuinfo."""
    if cpuinfo is None:
        return _core.cpu_model()
    try:
        with open(cpuinfo, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError:
        return "unknown"
    return _core.cpu_model(text)


def run_config_json(cfg: _core.Config, command: str, seed: int, run: Mapping[str, Any]) -> str:
    """A run's config.json as the CLI writes it (RunConfigJson): every parameter, "seed",
    "version", "command" and "run" (with "machine")."""
    doc = json.loads(cfg.to_json())
    doc["seed"] = seed
    doc["version"] = _core.__version__
    doc["command"] = command
    doc["run"] = dict(run, machine={"cpu": cpu_model(), "python": True})
    return json.dumps(doc, indent=2, sort_keys=True) + "\n"


def write_run(
    out: str | os.PathLike[str],
    csv_name: str,
    csv_text: str,
    cfg: _core.Config,
    command: str,
    seed: int,
    run: Mapping[str, Any],
) -> None:
    """OUT/csv_name and OUT/config.json, each written atomically (OUT created if missing)."""
    folder = os.fspath(out)
    os.makedirs(folder, exist_ok=True)
    write_text_atomically(os.path.join(folder, csv_name), csv_text)
    write_text_atomically(
        os.path.join(folder, "config.json"), run_config_json(cfg, command, seed, run)
    )


__all__ = ["evaluate", "PolicyError", "EPISODES_COLUMNS", "episodes_csv", "csv_double"]

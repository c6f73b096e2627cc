"""Shared pieces of fwuav's environments: configuration, spaces, seeds, actions, infos.

Internal module: use :func:`fwuav.aec_env`, :func:`fwuav.parallel_env` and
:class:`fwuav.VectorEnv`.
"""

from __future__ import annotations

import math
import numbers
import operator
import os
from collections.abc import Mapping, Sequence
from typing import Any, Union

import numpy as np
from gymnasium import logger, spaces

from . import _core, render

ConfigLike = Union[str, "os.PathLike[str]", "_core.Config", None]
#: One agent's info dict (measurement fields and t).
Info = dict[str, Any]

# The layouts come from the extension (src/python/layout.h), never from a copy here.
#: The number of actions (model.md §2): an action is an integer in 0..NUM_ACTIONS - 1.
NUM_ACTIONS: int = _core.NUM_ACTIONS
#: "0..4", as the error messages write the action range.
ACTION_RANGE: str = _core.action_range()
#: The actions of model.md §2, in order.
ACTION_NAMES: tuple[str, ...] = tuple(_core.action_names())
#: Per-UAV measurement fields in ``infos`` (the ``steps.csv`` column names).
MEASUREMENT_NAMES: tuple[str, ...] = tuple(_core.measurement_names())
MAX_SEED = 2**64 - 1
#: The keys ``reset(options=...)`` takes. PettingZoo's api_test resets with
#: ``options={"options": 1}``; that key alone is tolerated, and ignored.
RESET_OPTIONS = ("episode", "strategy")
_TOLERATED_OPTIONS = ("options",)


def override_strings(overrides: Mapping[str, Any] | None) -> list[str]:
    """``{"channel.bandwidth_hz": 10e6}`` as the CLI's ``key=value`` strings."""
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise ValueError(f"overrides must be a dict of key: value, not {type(overrides).__name__}")
    out = []
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise ValueError(f"overrides: key {key!r} is not a string")
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, numbers.Integral):
            text = str(int(value))
        elif isinstance(value, numbers.Real):
            text = repr(float(value))
        elif isinstance(value, str):
            text = value
        elif isinstance(value, (list, tuple)) and all(
            isinstance(v, numbers.Integral) and not isinstance(v, bool) for v in value
        ):
            text = "[" + ", ".join(str(int(v)) for v in value) + "]"
        else:
            raise ValueError(
                f"config: {key} = {value!r}: unsupported value type {type(value).__name__}"
            )
        out.append(f"{key}={text}")
    return out


def build_config(
    steps: int | None,
    config: ConfigLike,
    preset: str | None,
    overrides: Mapping[str, Any] | None,
    world: str | None = None,
) -> _core.Config:
    """The run configuration as the CLI builds it: defaults <- file or preset <- world (the
    CLI's --world: configs/worlds/NAME.toml or a FILE.toml) <- overrides <- steps. Raises
    ValueError with the CLI's one-line message."""
    extra = override_strings(overrides)
    if steps is not None:
        if isinstance(steps, bool) or not isinstance(steps, numbers.Integral):
            raise ValueError(f"steps = {steps!r}: expected an integer")
        extra.append(f"flight.steps={int(steps)}")
    if world is not None and not isinstance(world, str):
        raise ValueError(f"world = {world!r}: expected a name such as 'hotspots'")
    if isinstance(config, _core.Config):
        if preset is not None:
            raise ValueError("config and preset: give one of them, not both")
        return config.with_overrides(extra, world)
    if config is not None:
        config = os.fspath(config)
        if not os.path.isfile(config):
            raise ValueError(f"config = {config!r}: no such file")
    if preset is not None and not isinstance(preset, str):
        raise ValueError(f"preset = {preset!r}: expected a name such as 'quick'")
    return _core.load_config(config, preset, extra, world)


def fleet_size(uavs: int | None, scenario: _core.Trial | None) -> int:
    """U: the scenario's if one is given (``uavs`` must then agree), else ``uavs`` (10)."""
    if uavs is not None and (isinstance(uavs, bool) or not isinstance(uavs, numbers.Integral)):
        raise ValueError(f"uavs = {uavs!r}: expected an integer")
    if scenario is not None:
        if uavs is not None and int(uavs) != scenario.uavs:
            raise ValueError(f"uavs = {uavs}: the scenario has {scenario.uavs} UAVs")
        return scenario.uavs
    u = 10 if uavs is None else int(uavs)
    if not 1 <= u <= _core.MAX_UAVS:
        raise ValueError(f"uavs = {u}: must be in [1, {_core.MAX_UAVS}]")
    return u


def load_scenario(path: str | os.PathLike[str] | None, cfg: _core.Config) -> _core.Trial | None:
    if path is None:
        return None
    return _core.load_scenario(os.fspath(path), cfg)


def observation_layout(config: _core.Config, size: int) -> tuple[spaces.Box, list[str]]:
    """The observation space and the names of its entries under the configuration's
    ``ddqn.action_encoding`` and ``ddqn.state_stack``, as the extension declares them
    (src/python/layout.h); `size` is the session's observation size, checked against them."""
    names, low, high = _core.observation_layout(config)
    if len(names) != size:
        raise RuntimeError(f"observation layout of {len(names)} entries, observations of {size}")
    return spaces.Box(low, high, dtype=np.float32), list(names)


def state_space(size: int) -> spaces.Box:
    """The global state (Session::State): 7 features per UAV and t / T."""
    return spaces.Box(-np.inf, np.inf, shape=(size,), dtype=np.float32)


def _is_bool(action: Any) -> bool:
    """True for Python/NumPy bools and bool arrays or tensors (which __index__ would take)."""
    if isinstance(action, (bool, np.bool_)):
        return True
    dtype = getattr(action, "dtype", None)
    if dtype is None:
        return False
    if isinstance(dtype, np.dtype):
        return dtype.kind == "b"
    return str(dtype) == "torch.bool"


def check_action(agent: str, action: Any) -> int:
    """An action as an int in 0..4, or ValueError naming the agent and the value.

    Takes any integer scalar: a Python int, a NumPy integer, a 0-d integer array or tensor
    (``numpy.array(2)``, ``torch.tensor(2)``), anything else with ``__index__``. Refuses bools,
    floats (also NaN and 2.0), arrays or tensors of another shape (also ``[2]``), and integers
    outside 0..4."""
    shape = getattr(action, "shape", None)
    if shape is not None and not isinstance(action, np.generic):
        try:
            dims = tuple(shape)
        except TypeError:
            dims = (-1,)
        if dims != ():
            raise ValueError(f"action of {agent}: expected a scalar, got shape {dims}")
    if _is_bool(action):
        raise ValueError(
            f"action of {agent} = {action!r}: expected an integer in {ACTION_RANGE}, not a bool"
        )
    try:
        value = operator.index(action)
    except TypeError:
        if isinstance(action, numbers.Real) and math.isnan(float(action)):
            raise ValueError(f"action of {agent} = nan: expected an integer in {ACTION_RANGE}")
        raise ValueError(
            f"action of {agent} = {action!r}: expected an integer in {ACTION_RANGE}, "
            f"not {type(action).__name__}"
        )
    if not 0 <= value < NUM_ACTIONS:
        raise ValueError(f"action of {agent} = {value}: must be in {ACTION_RANGE}")
    return value


def check_action_array(actions: Any, shape: tuple[int, ...]) -> np.ndarray:
    """Batched actions (anything ``numpy.asarray`` takes, e.g. a tensor) of integers in 0..4 as
    a C-contiguous int32 array of `shape`, or ValueError naming the first bad entry."""
    a = np.asarray(actions)
    if a.shape != shape:
        raise ValueError(f"actions: expected shape {shape}, got {a.shape}")
    if a.dtype.kind not in "iu":
        raise ValueError(f"actions: expected an integer array, got dtype {a.dtype}")
    bad = np.argwhere((a < 0) | (a >= NUM_ACTIONS))
    if bad.size:
        n, i = (int(x) for x in bad[0])
        raise ValueError(
            f"actions[{n}, {i}] (env {n}, uav_{i}) = {int(a[n, i])}: must be in {ACTION_RANGE}"
        )
    return np.ascontiguousarray(a, dtype=np.int32)


def check_action_dict(agents: Sequence[str], actions: Any) -> np.ndarray:
    """A dict {agent: action} holding exactly `agents` as an int32 array in agent order."""
    if not isinstance(actions, Mapping):
        raise ValueError(f"actions must be a dict {{agent: action}}, not {type(actions).__name__}")
    known = set(agents)
    for key in actions:
        if key not in known:
            raise ValueError(f"actions: unknown agent {key!r} (agents: {', '.join(agents)})")
    out = np.empty(len(agents), dtype=np.int32)
    for i, agent in enumerate(agents):
        if agent not in actions:
            raise ValueError(f"actions: missing agent {agent!r}")
        out[i] = check_action(agent, actions[agent])
    return out


def check_seed(seed: Any) -> int | None:
    """``reset``'s seed: None or an integer in [0, 2**64 - 1]."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise ValueError(f"seed = {seed!r}: expected an integer")
    if not 0 <= int(seed) <= MAX_SEED:
        raise ValueError(f"seed = {seed}: must be in [0, 2**64 - 1]")
    return int(seed)


def check_options(options: Any) -> tuple[int | None, str]:
    """``reset``'s options as (episode or None, strategy or ""). Refuses a key not in
    RESET_OPTIONS (naming it and the allowed keys), a bad episode or an unknown strategy."""
    if options is None:
        return None, ""
    if not isinstance(options, Mapping):
        raise ValueError(f"options must be a dict, not {type(options).__name__}")
    for key in options:
        if key not in RESET_OPTIONS and key not in _TOLERATED_OPTIONS:
            raise ValueError(
                f"options: unknown key {key!r} (allowed keys: {', '.join(RESET_OPTIONS)})"
            )
    episode = options.get("episode")
    if episode is not None:
        if isinstance(episode, bool) or not isinstance(episode, numbers.Integral):
            raise ValueError(f"options['episode'] = {episode!r}: expected an integer")
        if not 0 <= int(episode) < 2**31:
            raise ValueError(f"options['episode'] = {episode}: must be in [0, 2**31)")
        episode = int(episode)
    strategy = options.get("strategy", "")
    if strategy is None:
        strategy = ""
    if not isinstance(strategy, str):
        raise ValueError(f"options['strategy'] = {strategy!r}: expected a strategy name")
    if strategy and strategy not in _core.strategies():
        raise ValueError(
            f"options['strategy'] = {strategy!r}: expected one of {', '.join(_core.strategies())}"
        )
    return episode, strategy


class EpisodeCounter:
    """The seeds of ``reset``: ``reset(seed=s, options={"episode": k})`` is episode k of the CLI's
    seed s; ``reset()`` goes on to the next episode of the same seed (seed 0 at first)."""

    def __init__(self) -> None:
        self.seed = 0
        self.episode = -1

    def next(self, seed: Any, options: Any) -> tuple[int, int, str]:
        """(seed, episode, strategy) of the episode ``reset(seed, options)`` starts."""
        checked = check_seed(seed)
        episode, strategy = check_options(options)
        if checked is not None:
            new_seed, new_episode = checked, episode if episode is not None else 0
        else:
            new_seed = self.seed
            new_episode = episode if episode is not None else self.episode + 1
        self.seed, self.episode = new_seed, new_episode
        return new_seed, new_episode, strategy


def space_seeds(seed: int, count: int) -> list[int]:
    """`count` seeds for the agents' spaces derived from ``reset``'s seed (agent i gets the
    i-th): independent streams, the same for the same seed."""
    children = np.random.SeedSequence(seed).spawn(count)
    return [int(c.generate_state(1, np.uint64)[0]) for c in children]


def infos_of(agents: Sequence[str], measurement: np.ndarray, t: int) -> dict[str, Info]:
    """Per-agent info dicts of Python scalars from a (7, U) measurement."""
    rows = measurement.T.tolist()  # Python floats, one list per UAV
    names = MEASUREMENT_NAMES
    out = {}
    for i, agent in enumerate(agents):
        info: Info = dict(zip(names, rows[i], strict=False))
        info["users_served"] = int(rows[i][-1])
        info["t"] = int(t)
        out[agent] = info
    return out


def check_render_mode(render_mode: str | None) -> str | None:
    if render_mode not in (None, "rgb_array", "ansi"):
        raise ValueError(f"render_mode = {render_mode!r}: expected None, 'rgb_array' or 'ansi'")
    return render_mode


def copied(overrides: Any) -> Any:
    """A copy of an overrides dict (anything else as given, for build_config to refuse)."""
    return dict(overrides) if isinstance(overrides, Mapping) else overrides


def steps_from(steps: int | None, max_cycles: int | None) -> int | None:
    """T from ``steps`` or PettingZoo's ``max_cycles`` (T = max_cycles + 1 measurements)."""
    if max_cycles is None:
        return steps
    if steps is not None:
        raise ValueError("steps and max_cycles: give one of them (T = max_cycles + 1)")
    if isinstance(max_cycles, bool) or not isinstance(max_cycles, int) or max_cycles < 1:
        raise ValueError(f"max_cycles = {max_cycles!r}: expected an integer >= 1")
    return max_cycles + 1


class SessionViews:
    """What both PettingZoo envs share over their ``_session``: set-up, spaces and the names of
    their entries, seeding, the global state for centralised critics, rendering and closing."""

    _session: _core.Session
    render_mode: str | None
    possible_agents: list[str]
    observation_spaces: dict[str, spaces.Box]
    action_spaces: dict[str, spaces.Discrete[np.int64]]

    def _init_session(
        self,
        communication: str,
        uavs: int | None,
        steps: int | None,
        config: ConfigLike,
        preset: str | None,
        overrides: Mapping[str, Any] | None,
        scenario: Any,
        render_mode: str | None,
        max_cycles: int | None,
        world: str | None = None,
    ) -> None:
        """The set-up both envs share: the factory arguments (kept for pickling), the validated
        configuration, the trial source, the C++ session, the agent names and the spaces.
        `communication` is the neighbour-slot mode ("config": the configuration's, or
        "previous")."""
        self._kwargs = dict(
            uavs=uavs,
            steps=steps,
            config=config,
            preset=preset,
            overrides=copied(overrides),
            scenario=scenario,
            render_mode=render_mode,
            max_cycles=max_cycles,
            world=world,
        )
        self.render_mode = check_render_mode(render_mode)
        self.config = build_config(steps_from(steps, max_cycles), config, preset, overrides, world)
        trial = load_scenario(scenario, self.config)
        self.num_uavs = fleet_size(uavs, trial)
        if communication == "config":
            communication = self.config.get("ddqn.communication")
        self._session = _core.Session(self.config, self.num_uavs, trial, communication)
        self.possible_agents = [f"uav_{i}" for i in range(self.num_uavs)]
        obs_space, self.observation_names = observation_layout(
            self.config, self._session.observation_size
        )
        self.state_names: list[str] = _core.state_names(self.num_uavs)
        self.state_space = state_space(self._session.state_size)
        # One action space object per agent, so that each is seeded on its own.
        self.observation_spaces = {a: obs_space for a in self.possible_agents}
        self.action_spaces = {a: spaces.Discrete(NUM_ACTIONS) for a in self.possible_agents}
        self._counter = EpisodeCounter()

    def _check_agent(self, agent: str) -> str:
        if agent not in self.action_spaces:
            raise ValueError(f"unknown agent {agent!r} (agents: {', '.join(self.possible_agents)})")
        return agent

    def observation_space(self, agent: str) -> spaces.Box:
        """The float32 Box of `agent`'s observations (the same for every agent)."""
        return self.observation_spaces[self._check_agent(agent)]

    def action_space(self, agent: str) -> spaces.Discrete[np.int64]:
        """`agent`'s ``Discrete(5)``; ``reset(seed=s)`` seeds it."""
        return self.action_spaces[self._check_agent(agent)]

    @property
    def steps(self) -> int:
        """T: measurements per episode."""
        return self._session.steps

    @property
    def seed_and_episode(self) -> tuple[int, int]:
        """The CLI seed and episode index of the current episode."""
        return self._session.seed, self._session.episode

    def _start(self, seed: Any, options: Any) -> None:
        """Checks ``reset``'s arguments, starts the episode and, given a seed, seeds every
        agent's action space from it (agent i with ``space_seeds(seed, U)[i]``)."""
        s, k, strategy = self._counter.next(seed, options)
        self._session.reset(s, k, strategy)
        if seed is not None:
            for agent, value in zip(
                self.possible_agents, space_seeds(s, len(self.possible_agents)), strict=True
            ):
                self.action_spaces[agent].seed(value)

    def state(self) -> np.ndarray:
        """The global state for centralised critics, float32 ``[7 U + 1]``: per UAV
        x / L, y / L, c_x / L, c_y / L (L the area side), r / r_max, h / h_max and
        users served / users, then t / T; ``state_names`` names the entries
        (``"uav_0.x"`` ... ``"t"``)."""
        return self._session.state()

    def render(self) -> Any:
        """``rgb_array``: a top view (uint8 ``[H, W, 3]``); ``ansi``: a table of the UAVs; no
        ``render_mode``: a warning and None."""
        if self.render_mode is None:
            logger.warn(
                "You are calling render method without specifying any render mode "
                "(pass render_mode='rgb_array' or 'ansi' to the factory)."
            )
            return None
        return render.render(self._session, self.render_mode)

    def close(self) -> None:
        render.close()

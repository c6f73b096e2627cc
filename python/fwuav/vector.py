"""Many fwuav trials stepped together in C++ worker threads, with batched NumPy arrays."""

from __future__ import annotations

import numbers
import os
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from . import _common, _core

#: ``infos`` of a VectorEnv: batched arrays (and, on the step an episode ends, "reset_info").
VectorInfos = dict[str, Any]


class VectorEnv:
    """``num_envs`` independent simultaneous-move fwuav environments (as
    :func:`fwuav.parallel_env`: previous-timestep neighbour actions, local rewards, the same
    observations), stepped in C++ worker threads with the GIL released.

    Episodes and seeds: ``reset(seed=s)`` starts env n on episode n of
    ``fwuav simulate --seed s``; ``reset(seed=s, options={"episode": k})`` on episode k + n.
    When an episode ends (all episodes have T measurements, so all envs end together) env n goes
    on to episode e + N, e + 2N, ... (auto-reset in the same step). ``reset()`` without a seed
    goes on with the same seed (0 at first): env n starts on the episode its auto-reset would
    have started next (on k + n given an episode k). ``options={"strategy": name}`` starts every
    episode of the run, also the auto-reset ones, as that heuristic starts (as parallel_env's
    option); ``policy_actions(name)`` gives the heuristic's actions ``[N, U]`` in every env now,
    so ``step(env.policy_actions(name))`` flies it. Other option keys raise ValueError (the key
    ``"options"`` of PettingZoo's API test is ignored). ``reset(seed=s)`` also seeds
    ``action_space`` and ``single_action_space`` from s.

    Arrays (N envs, U UAVs, D observation entries):

    - ``obs``: float32 ``[N, U, D]``, row ``[n, i]`` what agent ``uav_i`` of env n sees
      (after an auto-reset: the new episode's first). The entries are named by
      ``observation_names`` and laid out as parallel_env's (``t0.own.radius`` ...; see
      :class:`fwuav.parallel.FwuavParallelEnv`);
    - ``rewards``: float64 ``[N, U]``;
    - ``terminations`` (always False) and ``truncations``: bool ``[N]``;
    - ``infos`` (of ``reset`` and ``step``): the measurement of the timestep the call produced,
      one entry per steps.csv field as in parallel_env's per-agent infos: ``throughput_bits``,
      ``energy_j``, ``x_m``, ``y_m``, ``radius_m``, ``height_m`` float64 ``[N, U]`` and
      ``users_served`` int64 ``[N, U]``; ``t`` and ``episode`` int64 ``[N]`` (the timestep and
      the CLI episode index the measurement belongs to). ``reset``'s infos hold t = 1, so
      summing reset's infos and every step's gives the episodes' totals. ``step`` adds
      ``final_obs`` ``[N, U, D]`` (the last observation of the step's episode, equal to
      ``obs`` where no episode ended) and, on the step the episodes end (t = T), ``reset_info``:
      the infos ``reset`` would have returned for the episodes the auto-reset started (their
      t = 1 measurement and episode indices).

    ``state()`` is every env's global state, float32 ``[N, 7 U + 1]``, named by
    ``state_names`` (as parallel_env's ``state()``). Every returned array is fresh (never a view
    of a buffer a later step overwrites).
    """

    def __init__(
        self,
        num_envs: int,
        uavs: int | None = None,
        steps: int | None = None,
        config: _common.ConfigLike = None,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        scenario: str | os.PathLike[str] | None = None,
        threads: int | None = None,
        world: str | None = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, numbers.Integral):
            raise ValueError(f"num_envs = {num_envs!r}: expected an integer")
        if threads is None:
            threads = min(int(num_envs), max(1, len(os.sched_getaffinity(0))))
        if isinstance(threads, bool) or not isinstance(threads, numbers.Integral):
            raise ValueError(f"threads = {threads!r}: expected an integer")
        self._kwargs: dict[str, Any] = dict(
            num_envs=num_envs,
            uavs=uavs,
            steps=steps,
            config=config,
            preset=preset,
            overrides=_common.copied(overrides),
            scenario=scenario,
            threads=threads,
            world=world,
        )
        self.config: _core.Config = _common.build_config(steps, config, preset, overrides, world)
        trial = _common.load_scenario(scenario, self.config)
        self.num_uavs: int = _common.fleet_size(uavs, trial)
        self._vec: _core.VectorSession = _core.VectorSession(
            self.config, self.num_uavs, trial, int(num_envs), int(threads)
        )
        self.num_envs: int = int(num_envs)
        d = self._vec.observation_size
        self.single_observation_space, self.observation_names = _common.observation_layout(
            self.config, d
        )
        self.single_action_space: spaces.Discrete[np.int64] = spaces.Discrete(_common.NUM_ACTIONS)
        self.observation_space: spaces.Box = spaces.Box(
            np.broadcast_to(self.single_observation_space.low, (self.num_envs, self.num_uavs, d)),
            np.broadcast_to(self.single_observation_space.high, (self.num_envs, self.num_uavs, d)),
            dtype=np.float32,
        )
        self.action_space: spaces.MultiDiscrete = spaces.MultiDiscrete(
            np.full((self.num_envs, self.num_uavs), _common.NUM_ACTIONS)
        )
        self.state_names: list[str] = _core.state_names(self.num_uavs)
        self.single_state_space: spaces.Box = _common.state_space(self._vec.state_size)
        self._episodes: npt.NDArray[np.int64] = np.zeros(self.num_envs, dtype=np.int64)

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild, (self._kwargs,))

    @property
    def threads(self) -> int:
        return self._vec.threads

    @property
    def steps(self) -> int:
        """T: measurements per episode."""
        return self._vec.steps

    @property
    def episodes(self) -> npt.NDArray[np.int64]:
        """The CLI episode index each env flies now, int64 ``[N]`` (a copy)."""
        episodes: npt.NDArray[np.int64] = self._episodes.copy()
        return episodes

    @property
    def seed(self) -> int:
        """The CLI seed of the current episodes (0 before the first reset)."""
        return self._vec.seed

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, VectorInfos]:
        """Starts every env (see the class docstring for seeds and options); returns
        (obs ``[N, U, D]``, infos of t = 1)."""
        checked = _common.check_seed(seed)
        episode, strategy = _common.check_options(options)
        n = self.num_envs
        if episode is not None:
            if episode + n - 1 >= 2**31:
                raise ValueError(
                    f"options['episode'] = {episode}: env {n - 1} would fly episode "
                    f"{episode + n - 1}, beyond 2**31 - 1"
                )
            first = [episode + k for k in range(n)]
        elif checked is not None or not self._vec.started:
            first = list(range(n))
        else:
            first = [int(e) for e in self._vec.next_episodes()]
        s = checked if checked is not None else self._vec.seed
        obs = self._vec.reset(s, first, strategy)
        if checked is not None:
            action_seed, single_seed = _common.space_seeds(checked, 2)
            self.action_space.seed(action_seed)
            self.single_action_space.seed(single_seed)
        self._episodes = self._vec.episodes()
        measurement, t = self._vec.measurement()
        return obs, self._infos(measurement, t, self._episodes)

    def _infos(self, measurement: np.ndarray, t: np.ndarray, episodes: np.ndarray) -> VectorInfos:
        """Infos from a [fields, N, U] measurement, t [N] and episodes [N]."""
        infos: VectorInfos = dict(zip(_common.MEASUREMENT_NAMES, measurement, strict=True))
        infos["users_served"] = measurement[-1].astype(np.int64)
        infos["t"] = t.astype(np.int64)
        infos["episode"] = episodes.copy()
        return infos

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, VectorInfos]:
        """Applies integer actions ``[N, U]`` in 0..4 (any integer array or tensor
        ``numpy.asarray`` takes); returns (obs, rewards, terminations, truncations, infos)."""
        if not self._vec.started:
            raise RuntimeError("call reset() before step()")
        a = _common.check_action_array(actions, (self.num_envs, self.num_uavs))
        obs, rewards, truncated, final_obs, measurement, t = self._vec.step(a)
        terminated = np.zeros(self.num_envs, dtype=bool)
        infos = self._infos(measurement, t, self._episodes)
        infos["final_obs"] = final_obs
        if truncated.any():
            self._episodes = self._vec.episodes()
            first, t1 = self._vec.measurement()
            infos["reset_info"] = self._infos(first, t1, self._episodes)
        return obs, rewards, terminated, truncated, infos

    def policy_actions(self, name: str) -> np.ndarray:
        """The actions heuristic `name` (one of ``fwuav._core.strategies()``: min-radius, hover,
        random-walk, energy-saving, oracle, oracle-transit) takes now in every env, int32
        ``[N, U]``, as ``fwuav.policies.HeuristicPolicy(name)`` gives them in a parallel_env.
        Reset with ``options={"strategy": name}`` to fly it as the CLI does."""
        if not isinstance(name, str) or name not in _core.strategies():
            raise ValueError(f"policy {name!r}: expected one of {', '.join(_core.strategies())}")
        if not self._vec.started:
            raise RuntimeError("call reset() before policy_actions()")
        return self._vec.policy_actions(name)

    def state(self) -> np.ndarray:
        """Every env's global state, float32 ``[N, 7 U + 1]`` (``state_names``)."""
        if not self._vec.started:
            raise RuntimeError("call reset() before state()")
        return self._vec.state()

    def close(self) -> None:
        """Nothing to release (the worker threads end with the object)."""


def _rebuild(kwargs: dict[str, Any]) -> VectorEnv:
    return VectorEnv(**kwargs)

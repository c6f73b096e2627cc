"""fwuav as a PettingZoo ``ParallelEnv``: every UAV moves at once."""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from . import _common

AgentID = str
Observations = dict[AgentID, np.ndarray]
Infos = dict[AgentID, _common.Info]


class FwuavParallelEnv(_common.SessionViews, ParallelEnv):
    """U fixed-wing UAV access points choosing their actions simultaneously.

    Each step every UAV in ``env.agents`` (``uav_0`` ... ``uav_{U-1}``) gives one action of
    ``Discrete(5)`` (0 keep, 1 radius up, 2 radius down, 3 height up, 4 height down;
    model.md §2): any integer scalar (a Python int, a NumPy integer, a 0-d integer array or
    tensor); anything else raises ValueError naming the agent and the value.

    Observations are float32 arrays of the stacked state the C++ DDQN sees (model.md §7);
    ``env.observation_names`` names every entry. The stack holds ``ddqn.state_stack`` (4)
    states, newest first: ``t0.*`` is the current timestep's state, ``t1.*`` the previous
    one's, and so on; at t = 1 (and until the stack has filled) the missing earlier states
    repeat the first state. Each state (16 entries; 44 with
    ``ddqn.action_encoding = "one-hot"``) is, in order:

    - ``own.radius`` r / r_max and ``own.height`` h / h_max, in [0, 1];
    - ``own.ee_change`` (EE^t - EE^{t-1}) / EE^{t-1} of the UAV's own EE (0 at t = 1);
    - ``own.previous_action``: the UAV's previous action a / 4 (-1: none, at t = 1); with
      one-hot, ``own.previous_action.keep`` ... ``.height_down`` (all 0: none);
    - ``neighbour0.distance`` ... ``neighbour5.distance``: the distance of each neighbour
      (model.md §7, up to six, closest first) from the UAV's center-point / (2 r_max); 0 in
      slots without a neighbour;
    - ``neighbour0.action`` ... ``neighbour5.action``: the same neighbours' actions a / 4
      (-1: none or no neighbour; one-hot: ``neighbourS.action.keep`` ..., all 0). Here they
      are the actions of the previous timestep (``ddqn.communication = "previous"``; -1 at
      t = 1).

    Rewards are the paper's local reward (EEloc_i^{t+1} - EEloc_i^t) / EEloc_i^1, or with
    ``ddqn.reward = "difference"`` the counterfactual difference reward, or with ``"team"`` the
    fleet's (EE^{t+1} - EE^t) / EE^1, the same for every agent (README, "Beyond the paper").
    An episode has T measurements and T - 1 steps and ends by truncation for every agent.
    ``infos[agent]`` holds the agent's measurement of the new timestep under the steps.csv
    names (throughput_bits, energy_j, x_m, y_m, radius_m, height_m, users_served) and t;
    ``reset`` returns the t = 1 measurement, so summing the infos of reset and every step gives
    the episode's totals.

    Seeds: ``reset(seed=s, options={"episode": k})`` flies the trial of episode k of
    ``fwuav simulate --seed s``; ``reset()`` goes on to the next episode of the same seed
    (seed 0 at first). ``reset(seed=s)`` also seeds every agent's action space from s, so
    ``env.action_space(a).sample()`` repeats with the seed. ``options={"strategy": name}``
    starts as that heuristic starts (e.g. "hover": quadcopters, which ignore actions;
    "energy-saving": the energy-saving radius); ``fwuav.policies.HeuristicPolicy(name)(env)``
    gives its actions. Any other option key raises ValueError (the key ``"options"``, which
    PettingZoo's API test passes, is ignored).

    ``state()`` / ``state_space`` / ``state_names``: the global state for centralised critics.
    """

    metadata = {
        "name": "fwuav_parallel_v0",
        "render_modes": ["rgb_array", "ansi"],
        "is_parallelizable": True,
    }

    def __init__(
        self,
        uavs: int | None = None,
        steps: int | None = None,
        config: _common.ConfigLike = None,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        scenario: str | os.PathLike[str] | None = None,
        render_mode: str | None = None,
        max_cycles: int | None = None,
        world: str | None = None,
    ) -> None:
        self._init_session(
            "previous",
            uavs,
            steps,
            config,
            preset,
            overrides,
            scenario,
            render_mode,
            max_cycles,
            world,
        )
        self.agents: list[AgentID] = []

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild, (self._kwargs,))

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Observations, Infos]:
        """Starts an episode and returns ({agent: obs}, {agent: info of t = 1})."""
        self._start(seed, options)
        self.agents = list(self.possible_agents)
        obs = self._session.observe_all()
        infos = _common.infos_of(self.agents, self._session.measurement(), self._session.t)
        return self._obs_dict(obs), infos

    def _obs_dict(self, obs: np.ndarray) -> Observations:
        # Rows of a fresh array from the extension, which no later step writes to.
        return dict(zip(self.possible_agents, obs, strict=False))

    def step(
        self, actions: Mapping[AgentID, Any]
    ) -> tuple[Observations, dict[AgentID, float], dict[AgentID, bool], dict[AgentID, bool], Infos]:
        """Applies one action per agent; returns (obs, rewards, terminations, truncations,
        infos) of the next timestep."""
        if not self.agents:
            raise RuntimeError("step() after the episode ended (or before reset()): call reset()")
        joint = _common.check_action_dict(self.agents, actions)
        self._session.step(joint)
        obs = self._session.observe_all()
        rewards = self._session.rewards()
        done = bool(self._session.done)
        observations = self._obs_dict(obs)
        reward_dict = dict(zip(self.agents, rewards.tolist(), strict=False))
        terminations = {a: False for a in self.agents}
        truncations = {a: done for a in self.agents}
        infos = _common.infos_of(self.agents, self._session.measurement(), self._session.t)
        if done:
            self.agents = []
        return observations, reward_dict, terminations, truncations, infos


def _rebuild(kwargs: dict[str, Any]) -> FwuavParallelEnv:
    return FwuavParallelEnv(**kwargs)

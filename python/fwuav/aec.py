"""fwuav as a PettingZoo ``AECEnv``: the paper's protocol, one UAV after another."""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
from pettingzoo import AECEnv

from . import _common

AgentID = str


class FwuavAECEnv(_common.SessionViews, AECEnv):
    """U fixed-wing UAV access points deciding in turn, as in the paper (model.md §7).

    Each timestep the UAVs decide in a fresh random order, drawn exactly as the C++ DDQN draws
    it (``ddqn.decision_order = "fixed"``: index order); ``env.agent_selection`` is the next
    decider. Its observation (``env.last()``) is the float32 stacked state the C++ DDQN sees,
    laid out as :class:`fwuav.parallel.FwuavParallelEnv`'s (``env.observation_names``:
    ``t0.own.radius`` ... , newest state first, the first state repeated at t = 1), except
    that the ``neighbourS.action`` slots hold the actions its neighbours chose before it this
    timestep (-1: not chosen yet, or ``ddqn.communication = "none"``). An action is any integer
    scalar in 0..4 (as the parallel env's). All actions apply together when the last UAV of
    the order has acted; then every agent's ``rewards`` entry is its local reward
    (EEloc_i^{t+1} - EEloc_i^t) / EEloc_i^1 (with ``ddqn.reward = "difference"`` the
    counterfactual difference reward instead, with ``"team"`` the fleet's (EE^{t+1} - EE^t) /
    EE^1 for every agent) and ``infos`` holds the new measurement
    (throughput_bits, energy_j, x_m, y_m, radius_m, height_m, users_served, t). After T - 1
    such cycles (T measurements) every agent is truncated; each then takes ``step(None)``.

    Seeds, options (``episode``, ``strategy``; any other key raises ValueError) and the seeding
    of the action spaces as :class:`fwuav.parallel.FwuavParallelEnv`. ``state()`` /
    ``state_names`` is the global state for centralised critics.
    """

    metadata = {
        "name": "fwuav_aec_v0",
        "render_modes": ["rgb_array", "ansi"],
        "is_parallelizable": False,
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
        super().__init__()
        self._init_session(
            "config",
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
        self.rewards: dict[AgentID, float] = {}
        self._cumulative_rewards: dict[AgentID, float] = {}
        self.terminations: dict[AgentID, bool] = {}
        self.truncations: dict[AgentID, bool] = {}
        self.infos: dict[AgentID, _common.Info] = {}
        self.agent_selection = self.possible_agents[0]

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild, (self._kwargs,))

    def _index(self, agent: AgentID) -> int:
        return int(self._check_agent(agent)[4:])

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> None:
        """Starts an episode (t = 1 measured; ``infos`` hold it) with the first decider
        selected."""
        self._start(seed, options)
        self.agents = list(self.possible_agents)
        self.rewards = {a: 0.0 for a in self.agents}
        self._cumulative_rewards = {a: 0.0 for a in self.agents}
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self._update_infos()
        self.agent_selection = self.possible_agents[self._session.current_agent]

    def _update_infos(self) -> None:
        self.infos = _common.infos_of(self.agents, self._session.measurement(), self._session.t)

    def observe(self, agent: AgentID) -> np.ndarray:
        """The stacked observation `agent` sees now (a fresh array)."""
        return self._session.peek(self._index(agent))

    def step(self, action: Any) -> None:
        """The action of ``agent_selection`` (``None`` once it is truncated)."""
        if not self.agents:
            raise RuntimeError("step() after the episode ended (or before reset()): call reset()")
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        value = _common.check_action(agent, action)
        self._cumulative_rewards[agent] = 0.0
        completed = self._session.decide(value)
        if completed:
            rewards = self._session.rewards()
            for a in self.agents:
                self.rewards[a] = float(rewards[self._index(a)])
            self._update_infos()
            if self._session.done:
                for a in self.agents:
                    self.truncations[a] = True
                self.agent_selection = self.agents[0]
            else:
                self.agent_selection = self.possible_agents[self._session.current_agent]
        else:
            self._clear_rewards()
            self.agent_selection = self.possible_agents[self._session.current_agent]
        self._accumulate_rewards()


def _rebuild(kwargs: dict[str, Any]) -> FwuavAECEnv:
    return FwuavAECEnv(**kwargs)

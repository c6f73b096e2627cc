"""fwuav as a batched TorchRL environment: N trials stepped in C++ threads per ``step``.

:class:`FwuavEnv` is a TorchRL ``EnvBase`` with ``batch_size = [N]`` over one
:class:`fwuav.VectorEnv` (N trials in fwuav's C++ worker threads, GIL released), the way VMAS
is native to TorchRL, not N Python envs in processes::

    from fwuav.integrations.torchrl import FwuavEnv
    env = FwuavEnv(num_envs=16, uavs=10, preset="quick", seed=1)
    td = env.rollout(500, break_when_any_done=False)   # [16, 500]

Keys (TorchRL's multi-agent conventions, one group ``"agents"`` = ``uav_0 ... uav_{U-1}``):

- ``("agents", "observation")``: float32 ``[N, U, D]``, what each UAV sees (parallel_env's
  observation: the stacked state with the neighbours' previous actions; D = 64, 176 with
  one-hot action encoding);
- ``("agents", "action")``: int64 ``[N, U]`` in 0..4, ``Categorical(5)`` (the default, what
  BenchMARL asks of VMAS and PettingZoo, and what TorchRL's MAPPO/QMIX losses take for
  discrete actions), or with ``categorical_actions=False`` one-hot ``[N, U, 5]``;
- ``("agents", "reward")``: float32 ``[N, U, 1]``, each UAV's own reward (the paper's local
  reward, or the difference reward with ``overrides={"ddqn.reward": "difference"}``);
- ``("agents", "info", "throughput_bits")`` / ``("agents", "info", "energy_j")``: float64
  ``[N, U, 1]``, the measurement of the new timestep (sum them for EE; ``info=False`` drops
  them);
- ``"state"``: float32 ``[N, 7 U + 1]``, the global state (:meth:`fwuav.VectorEnv.state`,
  named by ``state_names``) for centralised critics and QMIX's mixer (``state=False`` drops
  it);
- ``"done"``, ``"terminated"``, ``"truncated"``: bool ``[N, 1]`` at the root, as VMAS's (one
  done for the fleet: BenchMARL and TorchRL's multi-agent tutorials expand it to the agents).
  An episode has T measurements, so T - 1 steps; it ends by truncation (``truncated`` and
  ``done`` True, ``terminated`` always False), in every env on the same step.

The step that ends an episode returns that episode's last observation (VectorEnv's
``final_obs``) and its last global state (VectorEnv has no final state: it is computed from the
step's measurement as Session::State computes it, bit for bit on drawn trials, to float32
precision on a scenario); the next ``reset`` (which TorchRL's collectors and ``rollout`` call
with ``"_reset"`` on done envs) hands out the first observation of the next episode, which
VectorEnv's auto-reset already computed. fwuav's envs end their episodes together, so a reset
of only some envs is refused (a ``"_reset"`` of all False changes nothing).

Seeds: after ``set_seed(s)`` (or ``seed=s``) the next reset starts env n on episode n (or
``episode + n``) of ``fwuav simulate --seed s``; env n then flies episodes n, n + N, n + 2N,
..., the trials ``fwuav.parallel_env(...).reset(seed=s, options={"episode": k})`` flies.
A reset without a new seed goes on to the next episodes. ``env.episodes`` gives the CLI episode
index each env flies now.

On 2 cores, ``torch.set_num_threads(1)``: with small networks torch's second thread mostly
waits for a core that the C++ worker threads (or other processes) hold, which made each small
op take milliseconds on a loaded machine.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Mapping
from typing import Any

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, OneHot, Unbounded
from torchrl.envs import EnvBase

from fwuav import _common
from fwuav.vector import VectorEnv

GROUP = "agents"
#: The per-agent measurement fields under ``("agents", "info")``.
INFO_KEYS = ("throughput_bits", "energy_j")
_STATE_FEATURES = 7  # x, y, center_x, center_y, radius, height, users_served (per UAV)


class FwuavEnv(EnvBase):
    """N fwuav trials as one batched TorchRL env (see the module docstring for the keys).

    Args mirror :class:`fwuav.VectorEnv`'s: ``num_envs`` (N), ``uavs`` (U, 10 by default),
    ``steps`` (T), ``config`` (TOML path or configuration), ``preset`` ("quick", "paper"),
    ``overrides`` (dict of config keys), ``scenario`` (a scenario file), ``threads`` (C++
    worker threads, at most N and the CPUs); then ``seed`` (set_seed at construction),
    ``episode`` (first CLI episode of env 0 after each seeding; 0 by default),
    ``categorical_actions`` (True: int actions; False: one-hot), ``state`` and ``info`` (emit
    those keys), ``device`` (of the tensors; the simulation runs on the CPU).
    """

    batch_locked = True

    def __init__(
        self,
        num_envs: int = 1,
        uavs: int | None = None,
        steps: int | None = None,
        config: _common.ConfigLike = None,
        preset: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        scenario: str | os.PathLike[str] | None = None,
        threads: int | None = None,
        *,
        seed: int | None = None,
        episode: int | None = None,
        categorical_actions: bool = True,
        state: bool = True,
        info: bool = True,
        device: torch.device | str | None = None,
    ) -> None:
        venv = VectorEnv(
            num_envs,
            uavs=uavs,
            steps=steps,
            config=config,
            preset=preset,
            overrides=overrides,
            scenario=scenario,
            threads=threads,
        )
        super().__init__(
            batch_size=torch.Size([venv.num_envs]),
            device=torch.device("cpu") if device is None else torch.device(device),
        )
        self.vector_env: VectorEnv = venv
        self.num_envs: int = venv.num_envs
        self.num_uavs: int = venv.num_uavs
        self.agent_names: list[str] = [f"uav_{i}" for i in range(self.num_uavs)]
        self.group_map: dict[str, list[str]] = {GROUP: list(self.agent_names)}
        self.categorical_actions = bool(categorical_actions)
        self.emit_state = bool(state)
        self.emit_info = bool(info)
        if episode is not None:
            _common.check_options({"episode": episode})
        self._episode = episode
        self._seed: int | None = None  # the seed the next reset starts (None: go on)
        self._fresh = True  # the next reset starts a seed: on `episode`, if given
        self._pending: TensorDict | None = None  # the auto-reset's first step, not handed out
        self._current: TensorDict | None = None  # the last step's or reset's output
        self._ended_episodes: np.ndarray = np.zeros(venv.num_envs, dtype=np.int64)
        self._scale = _StateScale(venv, scenario is not None)
        self._centers: np.ndarray | None = None  # [N, U, 2] of the current episodes (state)
        # Wall seconds spent in this env's _reset and _step (the C++ VectorEnv and the tensor
        # conversions, not TorchRL's own wrapping): a training run's env share is this over its
        # wall time (experiments/marl.py records it per job).
        self.env_seconds = 0.0
        self._make_specs()
        if seed is not None:
            self.set_seed(seed)

    # -- specs -------------------------------------------------------------------------------

    def _make_specs(self) -> None:
        n, u = self.num_envs, self.num_uavs
        box = self.vector_env.observation_space  # [N, U, D]
        d = int(box.shape[-1])
        low = torch.as_tensor(np.array(box.low, dtype=np.float32))
        high = torch.as_tensor(np.array(box.high, dtype=np.float32))
        obs_spec: Bounded | Unbounded
        if torch.isfinite(low).all() and torch.isfinite(high).all():
            obs_spec = Bounded(low, high, shape=(n, u, d), dtype=torch.float32, device=self.device)
        else:  # ee_change and the distances have no upper bound
            obs_spec = Unbounded(shape=(n, u, d), dtype=torch.float32, device=self.device)
        group: dict[str, Any] = {"observation": obs_spec}
        if self.emit_info:
            group["info"] = Composite(
                {
                    k: Unbounded(shape=(n, u, 1), dtype=torch.float64, device=self.device)
                    for k in INFO_KEYS
                },
                shape=(n, u),
                device=self.device,
            )
        observation: dict[str, Any] = {GROUP: Composite(group, shape=(n, u), device=self.device)}
        if self.emit_state:
            observation["state"] = Unbounded(
                shape=(n, self.vector_env.single_state_space.shape[0]),
                dtype=torch.float32,
                device=self.device,
            )
        self.observation_spec = Composite(observation, shape=(n,), device=self.device)
        action: Categorical | OneHot
        if self.categorical_actions:
            action = Categorical(_common.NUM_ACTIONS, shape=(n, u), dtype=torch.int64)
        else:
            action = OneHot(
                _common.NUM_ACTIONS, shape=(n, u, _common.NUM_ACTIONS), dtype=torch.int64
            )
        self.action_spec = Composite(
            {GROUP: Composite({"action": action.to(self.device)}, shape=(n, u))},
            shape=(n,),
            device=self.device,
        )
        self.reward_spec = Composite(
            {
                GROUP: Composite(
                    {"reward": Unbounded(shape=(n, u, 1), dtype=torch.float32)}, shape=(n, u)
                )
            },
            shape=(n,),
            device=self.device,
        )
        self.done_spec = Composite(
            {
                k: Categorical(2, shape=(n, 1), dtype=torch.bool)
                for k in ("done", "terminated", "truncated")
            },
            shape=(n,),
            device=self.device,
        )

    # -- properties --------------------------------------------------------------------------

    @property
    def steps(self) -> int:
        """T: measurements per episode (an episode has T - 1 steps)."""
        return self.vector_env.steps

    @property
    def max_steps(self) -> int:
        """Steps per episode, T - 1."""
        return self.vector_env.steps - 1

    @property
    def episodes(self) -> np.ndarray:
        """The CLI episode index each env flies now, int64 ``[N]`` (after a step that ended
        the episodes: the ended ones, until the next reset hands out the new ones)."""
        ended: np.ndarray = self._ended_episodes
        return ended.copy() if self._pending is not None else self.vector_env.episodes

    @property
    def state_names(self) -> list[str]:
        """The names of the ``"state"`` entries (``uav_<i>.<feature>``, then ``t``)."""
        return list(self.vector_env.state_names)

    @property
    def observation_names(self) -> list[str]:
        """The names of the observation entries (as parallel_env's)."""
        d = int(self.vector_env.observation_space.shape[-1])
        return _common.observation_layout(self.vector_env.config, d)[1]

    # -- EnvBase -----------------------------------------------------------------------------

    def _set_seed(self, seed: int | None) -> None:
        self._seed = _common.check_seed(seed)
        self._fresh = True
        self._pending = None

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        start = time.perf_counter()
        try:
            return self._reset_batch(tensordict)
        finally:
            self.env_seconds += time.perf_counter() - start

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        start = time.perf_counter()
        try:
            return self._step_batch(tensordict)
        finally:
            self.env_seconds += time.perf_counter() - start

    def _reset_batch(self, tensordict: TensorDictBase | None) -> TensorDictBase:
        mask = None if tensordict is None else tensordict.get("_reset", None)
        if mask is not None:
            flags = mask.reshape(self.num_envs).cpu().numpy()
            if not flags.any() and self._current is not None:
                return self._current.clone()  # nothing to reset: the envs as they are
            if flags.any() and not flags.all():
                raise RuntimeError(
                    "fwuav's envs end their episodes together: reset all of them or none "
                    f"(got _reset = {flags.tolist()})"
                )
        if self._pending is not None:
            out, self._pending = self._pending, None
            self._current = out
            return out
        options = None
        if self._fresh and self._episode is not None:
            options = {"episode": self._episode}
        obs, infos = self.vector_env.reset(seed=self._seed, options=options)
        self._seed, self._fresh = None, False
        state = self._states()
        if state is not None:
            self._scale.fit(infos, state)
        self._current = self._output(obs, infos, None, np.zeros(self.num_envs, dtype=bool), state)
        return self._current

    def _step_batch(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = tensordict.get((GROUP, "action"))
        if not self.categorical_actions:
            action = action.to(torch.int64).argmax(-1)
        actions = action.detach().to("cpu", torch.int64).numpy()
        episodes = self.vector_env.episodes
        obs, rewards, _, truncated, infos = self.vector_env.step(actions)
        if not truncated.any():
            self._current = self._output(obs, infos, rewards, truncated, self._states())
            return self._current
        # The episodes ended (all together): hand out their last observation and state now,
        # the auto-reset's first ones at the next reset.
        self._ended_episodes = episodes
        final_state = self._final_state(infos) if self.emit_state else None
        new_states = self._states()  # of the new episodes (t = 1)
        self._pending = self._output(
            obs, infos["reset_info"], None, np.zeros(self.num_envs, dtype=bool), new_states
        )
        self._current = self._output(infos["final_obs"], infos, rewards, truncated, final_state)
        return self._current

    # -- helpers -----------------------------------------------------------------------------

    def _states(self) -> np.ndarray | None:
        """The global state now (and the episodes' center-points, which the last state of an
        episode needs), or None without the state key."""
        if not self.emit_state:
            return None
        s = self.vector_env.state()
        u = self.num_uavs
        per_uav = s[:, : _STATE_FEATURES * u].reshape(self.num_envs, u, _STATE_FEATURES)
        self._centers = per_uav[:, :, 2:4].copy()
        return s

    def _final_state(self, infos: Mapping[str, Any]) -> np.ndarray:
        """The global state of the episodes' last timestep (t = T), which VectorEnv's
        auto-reset replaced: Session::State computed from the step's measurement."""
        assert self._centers is not None
        return self._scale.state(infos, self._centers)

    def _output(
        self,
        obs: np.ndarray,
        infos: Mapping[str, Any],
        rewards: np.ndarray | None,
        truncated: np.ndarray,
        state: np.ndarray | None,
    ) -> TensorDict:
        nu = torch.Size((self.num_envs, self.num_uavs))
        group: dict[str, Any] = {"observation": torch.from_numpy(obs)}
        if rewards is not None:
            group["reward"] = torch.from_numpy(rewards).to(torch.float32).unsqueeze(-1)
        if self.emit_info:
            group["info"] = _tensordict(
                {k: torch.from_numpy(np.asarray(infos[k])).unsqueeze(-1) for k in INFO_KEYS}, nu
            )
        done = torch.from_numpy(truncated.copy()).unsqueeze(-1)
        data: dict[str, Any] = {
            GROUP: _tensordict(group, nu),
            "done": done,
            "terminated": torch.zeros_like(done),
            "truncated": done.clone(),
        }
        if state is not None:
            data["state"] = torch.from_numpy(state)
        out = _tensordict(data, self.batch_size)
        if self.device != torch.device("cpu"):
            out = out.to(self.device)
        return out


def _tensordict(data: dict[str, Any], batch_size: torch.Size) -> TensorDict:
    """A TensorDict of fresh CPU tensors of the right shapes, built without TensorDict's
    per-entry checks (a third of the time of a step at N = 1) where tensordict offers that."""
    new_unsafe = getattr(TensorDict, "_new_unsafe", None)
    if new_unsafe is not None:
        out: TensorDict = new_unsafe(data, batch_size=batch_size)
        return out
    return TensorDict(data, batch_size=batch_size)


class _StateScale:
    """What turns a measurement into Session::State (src/python/session.cc): the area side L
    and r_max, h_max. L is the drawn trials' sqrt(U / lambda_uav) km, exact; a scenario's area
    is read back from the state at the first reset instead (to float32's precision)."""

    def __init__(self, venv: VectorEnv, from_scenario: bool) -> None:
        cfg = venv.config
        self.radius_max = float(cfg.get("flight.radius_max_m"))
        self.height_max = float(cfg.get("flight.height_max_m"))
        self.area: float | None = None
        if not from_scenario:
            density = float(cfg.get("trial.uav_density_per_km2"))
            self.area = math.sqrt(venv.num_uavs / density) * 1000.0
        self.uavs = venv.num_uavs

    def fit(self, infos: Mapping[str, Any], state: np.ndarray) -> None:
        """Reads a scenario's area (every episode's) from a state and its measurement."""
        if self.area is not None:
            return
        n, u = state.shape[0], self.uavs
        per = state[:, : _STATE_FEATURES * u].reshape(n, u, _STATE_FEATURES).astype(np.float64)
        x = np.asarray(infos["x_m"], dtype=np.float64)
        y = np.asarray(infos["y_m"], dtype=np.float64)
        den = float((x * per[:, :, 0] + y * per[:, :, 1]).sum())
        self.area = float((x * x + y * y).sum()) / den if den > 0 else 1.0

    def state(self, infos: Mapping[str, Any], centers: np.ndarray) -> np.ndarray:
        area = self.area if self.area is not None else 1.0
        x = np.asarray(infos["x_m"], dtype=np.float64)
        n, u = x.shape
        served = np.asarray(infos["users_served"], dtype=np.float64)
        users = served.sum(axis=1, keepdims=True)  # each user is served by exactly one UAV
        out = np.empty((n, _STATE_FEATURES * u + 1), dtype=np.float32)
        per = out[:, : _STATE_FEATURES * u].reshape(n, u, _STATE_FEATURES)
        per[:, :, 0] = x / area
        per[:, :, 1] = np.asarray(infos["y_m"], dtype=np.float64) / area
        per[:, :, 2:4] = centers
        per[:, :, 4] = np.asarray(infos["radius_m"], dtype=np.float64) / self.radius_max
        per[:, :, 5] = np.asarray(infos["height_m"], dtype=np.float64) / self.height_max
        per[:, :, 6] = served / np.maximum(users, 1.0)
        out[:, -1] = 1.0  # t / T at t = T
        return out


__all__ = ["FwuavEnv", "GROUP", "INFO_KEYS"]

"""The envs' API beyond the dynamics: observation and state names from the extension, reset
options, seeded action spaces, integer-scalar actions, rendering."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import fwuav
from fwuav import _common, _core

KW = dict(preset="quick", steps=6)


def make(kind: str, **kw):
    args = {**KW, **kw}
    if kind == "vector":
        return fwuav.VectorEnv(2, **args)
    return fwuav.aec_env(**args) if kind == "aec" else fwuav.parallel_env(**args)


def obs_size(env) -> int:
    if isinstance(env, fwuav.VectorEnv):
        return env.single_observation_space.shape[0]
    return env.observation_space(env.possible_agents[0]).shape[0]


# -- observation and state names ------------------------------------------------------------


@pytest.mark.parametrize("kind", ["aec", "parallel", "vector"])
@pytest.mark.parametrize(("encoding", "per_state"), [("scalar", 16), ("one-hot", 44)])
def test_observation_names_cover_the_observation(kind: str, encoding: str, per_state: int) -> None:
    env = make(kind, uavs=3, overrides={"ddqn.action_encoding": encoding})
    names = env.observation_names
    assert len(names) == obs_size(env) == 4 * per_state
    assert len(set(names)) == len(names) and all(isinstance(n, str) for n in names)
    assert names[:3] == ["t0.own.radius", "t0.own.height", "t0.own.ee_change"]
    assert names[per_state] == "t1.own.radius" and names[-1].startswith("t3.neighbour5.action")
    if encoding == "scalar":
        assert names[3:5] == ["t0.own.previous_action", "t0.neighbour0.distance"]
    else:
        assert names[3:8] == [f"t0.own.previous_action.{a}" for a in _common.ACTION_NAMES]
    assert len(env.state_names) == 7 * 3 + 1
    assert env.state_names[:2] == ["uav_0.x", "uav_0.y"] and env.state_names[-1] == "t"


def test_observation_names_follow_the_stack_depth() -> None:
    env = fwuav.parallel_env(uavs=2, overrides={"ddqn.state_stack": 2}, **KW)
    assert len(env.observation_names) == obs_size(env) == 32
    assert env.observation_names[-1] == "t1.neighbour5.action"
    assert not any(n.startswith("t2.") for n in env.observation_names)


def test_the_space_bounds_come_with_the_names() -> None:
    env = fwuav.parallel_env(uavs=2, **KW)
    box = env.observation_space("uav_0")
    bounds = dict(zip(env.observation_names, zip(box.low, box.high, strict=True), strict=True))
    assert bounds["t0.own.radius"] == (0.0, 1.0)
    assert bounds["t2.own.ee_change"] == (-1.0, math.inf)
    assert bounds["t0.own.previous_action"] == (-1.0, 1.0)
    assert bounds["t3.neighbour5.distance"] == (0.0, math.inf)
    hot = fwuav.parallel_env(uavs=2, overrides={"ddqn.action_encoding": "one-hot"}, **KW)
    box = hot.observation_space("uav_0")
    i = hot.observation_names.index("t1.neighbour2.action.radius_down")
    assert (box.low[i], box.high[i]) == (0.0, 1.0)


@pytest.mark.parametrize("encoding", ["scalar", "one-hot"])
def test_named_entries_hold_their_values(encoding: str) -> None:
    env = fwuav.parallel_env(uavs=2, overrides={"ddqn.action_encoding": encoding}, **KW)
    names = env.observation_names
    cfg = {
        k: float(env.config.get(f"flight.{k}"))
        for k in ("radius_min_m", "radius_max_m", "initial_height_m", "height_max_m")
    }

    def at(obs: np.ndarray, name: str) -> float:
        return float(obs[names.index(name)])

    obs, infos = env.reset(seed=3)
    o = obs["uav_0"]
    for d in range(4):  # t = 1: every frame is the first state, the common start (r_min, h_1)
        assert at(o, f"t{d}.own.radius") == pytest.approx(
            cfg["radius_min_m"] / cfg["radius_max_m"], rel=1e-6
        )
        assert at(o, f"t{d}.own.height") == pytest.approx(
            cfg["initial_height_m"] / cfg["height_max_m"], rel=1e-6
        )
        assert at(o, f"t{d}.own.ee_change") == 0.0
    # The neighbour (U = 2: the other UAV): its distance from my center-point / (2 r_max).
    world = env._session.world()
    distance = math.hypot(
        infos["uav_1"]["x_m"] - world["center_x_m"][0],
        infos["uav_1"]["y_m"] - world["center_y_m"][0],
    )
    assert at(o, "t0.neighbour0.distance") == pytest.approx(
        distance / (2 * cfg["radius_max_m"]), rel=1e-6
    )
    assert at(o, "t0.neighbour1.distance") == 0.0  # padding
    obs2, *_, infos2 = env.step({"uav_0": 3, "uav_1": 1})  # height up, radius up
    o2 = obs2["uav_0"]
    assert at(o2, "t0.own.height") == pytest.approx(
        infos2["uav_0"]["height_m"] / cfg["height_max_m"], rel=1e-6
    )
    assert at(o2, "t1.own.height") == at(o, "t0.own.height")  # newest first
    if encoding == "scalar":
        assert at(o, "t0.own.previous_action") == -1.0
        assert at(o2, "t0.own.previous_action") == 0.75
        assert at(o2, "t0.neighbour0.action") == 0.25  # the neighbour's previous action / 4
    else:
        prev = [at(o2, f"t0.own.previous_action.{a}") for a in _common.ACTION_NAMES]
        assert prev == [0, 0, 0, 1, 0]
        nb = [at(o2, f"t0.neighbour0.action.{a}") for a in _common.ACTION_NAMES]
        assert nb == [0, 1, 0, 0, 0]
        assert at(o2, "t1.own.previous_action.keep") == 0.0  # none at t = 1: all 0
    # The global state by name.
    s = env.state()
    i = env.state_names.index("uav_1.radius")
    assert s[i] == pytest.approx(infos2["uav_1"]["radius_m"] / cfg["radius_max_m"], rel=1e-6)
    assert s[env.state_names.index("t")] == pytest.approx(2 / 6)
    assert s[env.state_names.index("uav_0.center_x")] == pytest.approx(
        world["center_x_m"][0] / world["area_m"], rel=1e-6
    )


def test_the_extension_declares_the_layouts() -> None:
    assert _common.NUM_ACTIONS == _core.NUM_ACTIONS == len(_common.ACTION_NAMES) == 5
    assert _common.ACTION_RANGE == "0..4"
    assert _common.ACTION_NAMES[3] == "height_up"
    assert _common.MEASUREMENT_NAMES == tuple(_core.measurement_names())
    assert _core.state_names(1) == [
        "uav_0.x",
        "uav_0.y",
        "uav_0.center_x",
        "uav_0.center_y",
        "uav_0.radius",
        "uav_0.height",
        "uav_0.users_served",
        "t",
    ]


# -- reset options --------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["aec", "parallel", "vector"])
def test_unknown_reset_option_is_refused(kind: str) -> None:
    env = make(kind, uavs=2)
    env.reset(seed=4, options={"episode": 1})
    with pytest.raises(ValueError) as e:
        env.reset(seed=4, options={"epsiode": 3})
    assert "'epsiode'" in str(e.value) and "allowed keys: episode, strategy" in str(e.value)
    with pytest.raises(ValueError, match="'Episode'"):
        env.reset(options={"Episode": 3, "strategy": "hover"})
    # Refusals start nothing: the env still flies episode 1 of seed 4.
    if kind == "vector":
        assert list(env.episodes) == [1, 2]
    else:
        assert env.seed_and_episode == (4, 1)
    env.reset(seed=4, options={"options": 1})  # PettingZoo's api_test passes this one


# -- seeded action spaces -------------------------------------------------------------------


def sampled_trajectory(kind: str, seed: int) -> list:
    env = make(kind, uavs=3)
    out = []
    if kind == "vector":
        out.append(env.reset(seed=seed)[0])
        for _ in range(7):
            actions = env.action_space.sample()
            out += [actions, env.single_action_space.sample(), *env.step(actions)[:4]]
        return out
    if kind == "aec":
        env.reset(seed=seed)
        for agent in env.agent_iter():
            obs, reward, _, truncated, _ = env.last()
            action = None if truncated else env.action_space(agent).sample()
            out += [agent, obs, reward, action]
            env.step(action)
        return out
    obs, _ = env.reset(seed=seed)
    out.append(obs)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        out += [actions, *env.step(actions)[:2]]
    return out


def same(x, y) -> bool:
    if isinstance(x, dict):
        return x.keys() == y.keys() and all(same(x[k], y[k]) for k in x)
    if isinstance(x, (list, tuple)):
        return len(x) == len(y) and all(same(a, b) for a, b in zip(x, y, strict=True))
    return bool(np.array_equal(x, y))


@pytest.mark.parametrize("kind", ["aec", "parallel", "vector"])
def test_reset_seed_seeds_the_action_spaces(kind: str) -> None:
    a, b = sampled_trajectory(kind, 3), sampled_trajectory(kind, 3)
    assert same(a, b)
    assert not same(a, sampled_trajectory(kind, 4))


def test_agents_spaces_are_seeded_apart() -> None:
    env = fwuav.parallel_env(uavs=3, **KW)
    env.reset(seed=3)
    draws = [[env.action_space(a).sample() for _ in range(20)] for a in env.possible_agents]
    assert draws[0] != draws[1] != draws[2]
    env.reset()  # no seed: the streams go on
    assert [env.action_space("uav_0").sample() for _ in range(20)] != draws[0]
    env.reset(seed=3)
    assert [env.action_space("uav_0").sample() for _ in range(20)] == draws[0]
    with pytest.raises(ValueError, match="unknown agent 'uav_7'"):
        env.action_space("uav_7")


# -- integer-scalar actions -----------------------------------------------------------------

ACCEPTED = [2, np.int64(2), np.uint8(2), np.array(2), np.array(2, np.int16)]
REFUSED = [
    (2.0, "= 2.0: expected an integer"),
    (np.float64(2), "expected an integer"),
    (np.array(2.0), "expected an integer"),
    (np.array(True), "not a bool"),
    (True, "= True"),
    (np.array([2]), "expected a scalar, got shape (1,)"),
    (5, "= 5: must be in 0..4"),
    (np.int64(-1), "= -1: must be in 0..4"),
    (np.array(7), "= 7: must be in 0..4"),
]
try:
    import torch
except ImportError:  # pragma: no cover - torch is optional
    torch = None
if torch is not None:
    ACCEPTED += [torch.tensor(2), torch.tensor(2, dtype=torch.uint8)]
    REFUSED += [
        (torch.tensor(2.0), "expected an integer"),
        (torch.tensor(True), "not a bool"),
        (torch.tensor([2]), "expected a scalar, got shape (1,)"),
        (torch.tensor([1, 2]), "expected a scalar, got shape (2,)"),
        (torch.tensor(5), "= 5: must be in 0..4"),
    ]


@pytest.mark.parametrize("action", ACCEPTED, ids=repr)
def test_integer_scalars_are_actions(action) -> None:
    par = fwuav.parallel_env(uavs=2, **KW)
    par.reset(seed=1)
    obs, *_ = par.step({"uav_0": action, "uav_1": 0})
    prev = par.observation_names.index("t0.own.previous_action")
    assert obs["uav_0"][prev] == 0.5 and obs["uav_1"][prev] == 0.0  # a / 4
    aec = fwuav.aec_env(uavs=2, **KW)
    aec.reset(seed=1)
    first = aec.agent_selection
    aec.step(action)
    aec.step(0)
    assert aec.observe(first)[prev] == 0.5


@pytest.mark.parametrize(("action", "message"), REFUSED, ids=repr)
def test_other_actions_are_refused(action, message: str) -> None:
    par = fwuav.parallel_env(uavs=2, **KW)
    par.reset(seed=1)
    with pytest.raises(ValueError) as e:
        par.step({"uav_0": 0, "uav_1": action})
    assert "action of uav_1" in str(e.value) and message in str(e.value)
    aec = fwuav.aec_env(uavs=2, **KW)
    aec.reset(seed=1)
    with pytest.raises(ValueError, match=f"action of {aec.agent_selection}"):
        aec.step(action)
    assert par._session.t == 1 and aec._session.t == 1


@pytest.mark.skipif(torch is None, reason="torch is not installed")
def test_vector_takes_integer_tensors() -> None:
    vec = fwuav.VectorEnv(2, uavs=3, **KW)
    ref = fwuav.VectorEnv(2, uavs=3, **KW)
    vec.reset(seed=2)
    ref.reset(seed=2)
    actions = np.array([[0, 1, 3], [4, 2, 1]])
    for x, y in zip(vec.step(torch.tensor(actions))[:4], ref.step(actions)[:4], strict=True):
        np.testing.assert_array_equal(x, y)
    with pytest.raises(ValueError, match="integer array"):
        vec.step(torch.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"\(env 1, uav_0\) = 5: must be in 0..4"):
        vec.step(torch.tensor([[0, 0, 0], [5, 0, 0]]))


# -- rendering ------------------------------------------------------------------------------


def test_render_without_a_mode_warns() -> None:
    for env in (fwuav.parallel_env(uavs=1, **KW), fwuav.aec_env(uavs=1, **KW)):
        env.reset(seed=0)
        with pytest.warns(UserWarning, match="without specifying any render mode"):
            assert env.render() is None


def test_rgb_array_frame_has_legend_units_heights_and_ee() -> None:
    env = fwuav.parallel_env(uavs=3, render_mode="rgb_array", **KW)
    _, infos = env.reset(seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.flags.c_contiguous and len(np.unique(frame.reshape(-1, 3), axis=0)) > 3
    world = env._session.world()
    ax = fwuav.render.figure(world).axes[0]
    bits = sum(v["throughput_bits"] for v in infos.values())
    joules = sum(v["energy_j"] for v in infos.values())
    assert ax.get_title() == f"t = 1/6   EE_tot = {bits / joules:.4g} bits/J"
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (m)", "y (m)")
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["users", "center-points", "orbits", "UAVs"]
    labels = [t.get_text() for t in ax.texts]
    h = infos["uav_2"]["height_m"]
    assert labels[2] == f"uav_2\nh = {h:.0f} m" and len(labels) == 3
    env.step({a: 3 for a in env.agents})  # height up: the labels and the title follow
    ax = fwuav.render.figure(env._session.world()).axes[0]
    assert ax.get_title().startswith("t = 2/6")
    assert ax.texts[0].get_text() == f"uav_0\nh = {env._session.world()['height_m'][0]:.0f} m"
    assert env.render().shape == frame.shape


def test_team_reward_is_the_fleets_ee_change_for_every_agent() -> None:
    """ddqn.reward = "team": every agent's reward is (EE^{t+1} - EE^t) / EE^1 of the fleet,
    EE^t = sum of the agents' throughput_bits / sum of their energy_j (the infos), at U = 10,
    where it differs from the local-change reward (neighbourhoods of 7 UAVs)."""
    team = fwuav.parallel_env(uavs=10, overrides={"ddqn.reward": "team"}, **KW)
    local = fwuav.parallel_env(uavs=10, **KW)
    _, infos = team.reset(seed=5)
    local.reset(seed=5)

    def fleet_ee(inf: dict) -> float:
        bits = sum(inf[a]["throughput_bits"] for a in team.possible_agents)
        return bits / sum(inf[a]["energy_j"] for a in team.possible_agents)

    first = previous = fleet_ee(infos)
    gap = 0.0
    for t in range(5):
        actions = {a: (t + i) % 5 for i, a in enumerate(team.possible_agents)}
        _, rewards, _, _, infos = team.step(actions)
        _, local_rewards, _, _, _ = local.step(actions)
        ee = fleet_ee(infos)
        expected = (ee - previous) / first
        previous = ee
        assert len(set(rewards.values())) == 1
        assert rewards["uav_0"] == pytest.approx(expected, rel=1e-9, abs=1e-15)
        gap = max(gap, max(abs(rewards[a] - local_rewards[a]) for a in team.possible_agents))
    assert gap > 1e-4

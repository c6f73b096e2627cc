"""Named worlds from Python: ``world=`` of the factories reaches the C++ core as the CLI's
--world does (configs/worlds/NAME.toml over the preset, under the overrides)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import fwuav
from fwuav import _core


def users_of(env) -> int:
    """The user count of the trial the env has just reset to."""
    return len(env.unwrapped._session.world()["user_x_m"])


def test_world_names_are_compiled_in() -> None:
    assert _core.world_names() == [
        "dense-urban",
        "hotspots",
        "paper",
        "uma-av-sampled",
        "urban",
        "urban-hotspots",
        "urban-power",
    ]


def test_hotspots_reaches_the_trials_over_a_preset() -> None:
    hot = fwuav.parallel_env(uavs=4, preset="quick", steps=3, world="hotspots")
    plain = fwuav.parallel_env(uavs=4, preset="quick", steps=3)
    assert hot.config.get("trial.users") == "thomas"
    assert hot.config.get("trial.cluster_sigma_m") == "100.0"
    assert hot.config.get("ddqn.batch_size") == plain.config.get("ddqn.batch_size") == "64"
    assert plain.config.get("trial.users") == "ppp"
    counts_hot, counts_plain = [], []
    for seed in range(4):
        hot.reset(seed=seed)
        plain.reset(seed=seed)
        counts_hot.append(users_of(hot))
        counts_plain.append(users_of(plain))
    assert counts_hot != counts_plain  # same seeds, other users


def test_paper_world_is_the_default_and_overrides_go_over_the_world() -> None:
    paper = fwuav.VectorEnv(2, uavs=2, steps=3, world="paper")
    default = fwuav.VectorEnv(2, uavs=2, steps=3)
    assert json.loads(paper.config.to_json()) == json.loads(default.config.to_json())
    env = fwuav.aec_env(
        uavs=2, steps=3, world="hotspots", overrides={"trial.cluster_sigma_m": 50.0}
    )
    assert env.config.get("trial.cluster_sigma_m") == "50.0"
    cfg = _core.load_config(None, None, [], "hotspots")
    assert cfg.with_overrides([], "paper").get("trial.users") == "thomas"  # paper: no change


def test_bad_worlds_are_value_errors(tmp_path: Path) -> None:
    with pytest.raises(
        ValueError,
        match="unknown world; expected one of dense-urban, hotspots, paper, uma-av-sampled, "
        "urban, urban-hotspots, urban-power",
    ):
        fwuav.parallel_env(uavs=2, steps=3, world="mars")
    bad = tmp_path / "bad.toml"
    bad.write_text('[trial]\nusers = "thomas"\n[ddqn]\nbatch_size = 8\n')
    with pytest.raises(
        ValueError, match=r"\[ddqn\]: a world may set only \[channel\] and \[trial\]"
    ):
        fwuav.parallel_env(uavs=2, steps=3, world=str(bad))
    with pytest.raises(ValueError, match="applies only to trial.users = 'thomas'"):
        fwuav.parallel_env(uavs=2, steps=3, overrides={"trial.cluster_sigma_m": 50.0})


def test_evaluate_records_the_world(tmp_path: Path) -> None:
    out = tmp_path / "e"
    rows = fwuav.evaluate(
        lambda agent, obs: 0,
        uavs=2,
        episodes=2,
        seed=1,
        name="keep",
        out=out,
        steps=3,
        world="hotspots",
    )
    assert len(rows) == 2
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["run"]["world"] == "hotspots"
    assert cfg["trial"]["users"] == "thomas"


def test_urban_reaches_the_channel_on_the_same_trial() -> None:
    urban = fwuav.parallel_env(uavs=3, steps=4, world="urban")
    paper = fwuav.parallel_env(uavs=3, steps=4, world="paper")
    assert urban.config.get("channel.model") == "al-hourani"
    assert urban.config.get("channel.environment") == "urban"
    assert urban.config.get("channel.los") == "db-mean"
    assert paper.config.get("channel.model") == "paper"
    _, info_u = urban.reset(seed=5)
    _, info_p = paper.reset(seed=5)
    assert users_of(urban) == users_of(paper)  # the same trial: the channel draws nothing
    assert urban.agents == paper.agents
    # Same orbits (t = 1), another channel: every UAV's throughput moves, its energy does not.
    for agent in urban.agents:
        assert info_u[agent]["energy_j"] == info_p[agent]["energy_j"]
        assert info_u[agent]["throughput_bits"] != info_p[agent]["throughput_bits"]
    total_u = sum(i["throughput_bits"] for i in info_u.values())
    total_p = sum(i["throughput_bits"] for i in info_p.values())
    assert total_u < total_p  # the urban losses (eta, NLoS) exceed the paper's LoS-only law
    actions = {agent: 1 for agent in urban.agents}
    rewards_u, rewards_p = [], []
    while urban.agents:
        _, r_u, _, _, _ = urban.step(actions)
        _, r_p, _, _, _ = paper.step(actions)
        rewards_u.append([r_u[a] for a in sorted(r_u)])
        rewards_p.append([r_p[a] for a in sorted(r_p)])
    assert len(rewards_u) == len(rewards_p) == 3
    assert rewards_u != rewards_p


def test_channel_keys_that_do_not_apply_are_value_errors() -> None:
    with pytest.raises(
        ValueError,
        match="channel.decorrelation_m = 20.0 applies only to channel.los = 'sampled'",
    ):
        fwuav.parallel_env(
            uavs=2, steps=3, world="urban", overrides={"channel.decorrelation_m": 20.0}
        )
    with pytest.raises(
        ValueError,
        match="channel.pathloss_exponent = 3.0 applies only to channel.model = 'paper'",
    ):
        fwuav.parallel_env(
            uavs=2, steps=3, world="urban", overrides={"channel.pathloss_exponent": 3.0}
        )
    env = fwuav.parallel_env(
        uavs=2, steps=3, overrides={"channel.model": "3gpp-uma-av", "channel.carrier_ghz": 3.5}
    )
    assert env.config.get("channel.carrier_ghz") == "3.5"

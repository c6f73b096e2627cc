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
    assert _core.world_names() == ["hotspots", "paper"]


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
    with pytest.raises(ValueError, match="unknown world; expected one of hotspots, paper"):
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

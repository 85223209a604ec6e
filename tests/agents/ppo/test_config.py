"""The typed training config: parsed and validated once, frozen, its errors naming the file, the key and
the allowed values, and saved as the mapping it was read from."""

import dataclasses

import pytest
import yaml
from pps_agents.ppo.config import (
    DEFAULT_CONFIG,
    Curriculum,
    PretrainSpec,
    ResidualSpec,
    TrainConfig,
    apply_overrides,
    load_train_config,
)
from pps_agents.resources import package_path


def test_a_config_is_typed_and_frozen():
    cfg = load_train_config(DEFAULT_CONFIG)
    assert cfg.env_id == "PPS-Insert-v0" and isinstance(cfg.n_envs, int)
    assert cfg.pretrain == PretrainSpec(epochs=40, learning_rate=1e-3, policy="switch", episodes=300)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.n_envs = 3  # type: ignore[misc]
    scratch = load_train_config(package_path("configs", "ppo_insert_scratch.yaml"))
    assert isinstance(scratch.curriculum, Curriculum) and scratch.pretrain is None
    residual = load_train_config(package_path("configs", "ppo_insert_residual.yaml"))
    assert residual.residual == ResidualSpec("early_switch", 0.3)


def test_saving_and_parsing_again_gives_the_same_config(tmp_path):
    for name in ("ppo_insert.yaml", "ppo_insert_scratch.yaml", "ppo_insert_residual.yaml", "ppo_track.yaml"):
        cfg = load_train_config(package_path("configs", name))
        path = tmp_path / f"{name}"
        path.write_text(yaml.safe_dump({cfg.env_id: cfg.as_dict()}))
        assert load_train_config(path) == cfg


def test_errors_name_the_file_the_key_and_the_allowed_values(tmp_path):
    bad = tmp_path / "bad.yaml"
    data = yaml.safe_load(DEFAULT_CONFIG.read_text())
    data["PPS-Insert-v0"]["n_envs"] = 100
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(ValueError, match=r"bad\.yaml: n_envs must be in \[1, 64\], got 100"):
        load_train_config(bad)
    track = load_train_config(package_path("configs", "ppo_track.yaml")).as_dict()
    warm_start = {"policy": "switch", "episodes": 2, "epochs": 1, "learning_rate": 1e-3}
    with pytest.raises(ValueError, match=r"pretrain\.policy must be one of \['stiff', 'compliant'\], got 'switch'"):
        TrainConfig.parse({**track, "pretrain": warm_start}, "PPS-Track-v0")


def test_a_config_built_or_changed_by_hand_is_checked_too():
    cfg = load_train_config(DEFAULT_CONFIG)
    with pytest.raises(ValueError, match=r"eval_episodes must be in \[1, 100000\], got 0"):
        dataclasses.replace(cfg, eval_episodes=0)
    with pytest.raises(ValueError, match=r"n_timesteps must be an integer, got 'many'"):
        apply_overrides(cfg, ["n_timesteps=many"])
    assert apply_overrides(cfg, ["n_timesteps=4096"]).n_timesteps == 4096 and cfg.n_timesteps != 4096


def test_the_schema_checks_every_field_a_config_must_have():
    from pps_agents.ppo.config import _SCHEMA

    required = {f.name for f in dataclasses.fields(TrainConfig) if f.default is dataclasses.MISSING}
    assert set(_SCHEMA) == required - {"env_id"}


def test_an_override_may_open_an_env_section_the_config_leaves_at_its_defaults():
    cfg = load_train_config(DEFAULT_CONFIG)
    assert "reward_weights" not in cfg.env_kwargs
    changed = apply_overrides(cfg, ["env_kwargs.reward_weights.free_shape=0.2"])
    assert changed.env_kwargs["reward_weights"] == {"free_shape": 0.2}
    with pytest.raises(ValueError, match=r"'n_envs' is not a section of the config"):
        apply_overrides(cfg, ["n_envs.x=1"])  # a top-level key that is no section stays an error


def test_a_schedule_floor_the_budget_reaches_trains_the_same_as_none():
    from pps_agents.ppo.config import Recipe

    scratch = load_train_config(package_path("configs", "ppo_insert_scratch.yaml"))
    none = apply_overrides(scratch, ["n_timesteps=1000000", "schedule_min_timesteps=null"])
    reached = apply_overrides(none, ["schedule_min_timesteps=1000000"])
    assert Recipe.single(none).difference(Recipe.single(reached)) is None  # 1 M steps either way
    short, short_floor = (apply_overrides(c, ["n_timesteps=409600"]) for c in (none, reached))
    assert "schedule_min_timesteps=None here, 1000000 there" in Recipe.single(short).difference(
        Recipe.single(short_floor)
    )
    constant = ["hyperparameters.learning_rate=0.0003"]  # no lin_ schedule for the floor to stretch
    assert (
        Recipe.single(apply_overrides(short, constant)).difference(
            Recipe.single(apply_overrides(short_floor, constant))
        )
        is None
    )

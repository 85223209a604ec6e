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
    with pytest.raises(ValueError, match=r"bad\.yaml: n_envs must be an integer in \[1, 64\], got 100"):
        load_train_config(bad)
    track = load_train_config(package_path("configs", "ppo_track.yaml")).as_dict()
    warm_start = {"policy": "switch", "episodes": 2, "epochs": 1, "learning_rate": 1e-3}
    with pytest.raises(ValueError, match=r"pretrain\.policy must be one of \['stiff', 'compliant'\], got 'switch'"):
        TrainConfig.parse({**track, "pretrain": warm_start}, "PPS-Track-v0")


def test_a_config_built_or_changed_by_hand_is_checked_too():
    cfg = load_train_config(DEFAULT_CONFIG)
    with pytest.raises(ValueError, match=r"eval_episodes must be an integer in \[1, 100000\], got 0"):
        dataclasses.replace(cfg, eval_episodes=0)
    with pytest.raises(ValueError, match=r"n_timesteps must be an integer in \[1, 1000000000\], got 'many'"):
        apply_overrides(cfg, ["n_timesteps=many"])
    assert apply_overrides(cfg, ["n_timesteps=4096"]).n_timesteps == 4096 and cfg.n_timesteps != 4096


def test_every_key_of_every_section_carries_its_doc_and_its_range():
    from pps_agents.schema import allowed, field_doc

    for cls in (TrainConfig, PretrainSpec, Curriculum, ResidualSpec):
        for f in dataclasses.fields(cls):
            if f.name != "env_id":
                assert field_doc(cls, f.name) and allowed(cls, f.name), (cls.__name__, f.name)
    assert allowed(TrainConfig, "n_envs") == "an integer in [1, 64]"
    assert (
        allowed(TrainConfig, "torch_threads")
        == "null (the CPUs the workers leave free, at least 1) or an integer in [1, 64]"
    )
    assert allowed(Curriculum, "step") == "a number in (0, 1]"


def test_every_ppo_argument_is_a_hyperparameter_but_those_pps_train_sets():
    import inspect

    from pps_agents.ppo.config import set_by_trainer
    from stable_baselines3 import PPO

    cfg = load_train_config(DEFAULT_CONFIG)
    for name in set(inspect.signature(PPO).parameters) - set(set_by_trainer()):
        value = inspect.signature(PPO).parameters[name].default
        if value is not None and not callable(value):  # a default YAML can write is accepted as it is
            assert apply_overrides(cfg, [f"hyperparameters.{name}={yaml.safe_dump(value).splitlines()[0]}"])
    assert apply_overrides(cfg, ["hyperparameters.clip_range_vf=lin_0.2"]).hyperparameters["clip_range_vf"] == "lin_0.2"


def test_an_override_may_open_an_env_section_the_config_leaves_at_its_defaults():
    cfg = load_train_config(DEFAULT_CONFIG)
    assert "reward_weights" not in cfg.env_kwargs
    changed = apply_overrides(cfg, ["env_kwargs.reward_weights.free_shape=0.2"])
    assert changed.env_kwargs["reward_weights"] == {"free_shape": 0.2}
    with pytest.raises(ValueError, match=r"'n_envs' is not a section of the config"):
        apply_overrides(cfg, ["n_envs.x=1"])  # a top-level key that is no section stays an error


def test_a_schedule_floor_the_budget_reaches_trains_the_same_as_none():
    from pps_agents.ppo.recipe import Recipe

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

"""Residual policies: a scripted policy plus a learned correction, the same in training and in evaluation."""

import gymnasium as gym
import numpy as np
import pytest
import yaml
from gymnasium.utils.env_checker import check_env
from pps_agents.evaluation.policies import load_policy
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.ppo.config import (
    DEFAULT_CONFIG,
    ResidualSpec,
    TrainConfig,
    apply_overrides,
    load_train_config,
)
from pps_agents.ppo.residual import ResidualPolicy, ResidualWrapper
from pps_agents.ppo.train import train
from pps_agents.ppo.trained import TrainedPolicy
from pps_agents.runs import find_run, trained_residual
from pps_agents.scripted.insert import InsertScriptedPolicy
from pps_agents.zoo import export_run

import pps_gym  # noqa: F401
from pps_gym.envs.robot import ACTUATOR_SPEED

from .test_train import SMALL as TRAIN_SMALL

RESIDUAL_CONFIG = DEFAULT_CONFIG.parent / "ppo_insert_residual.yaml"
# the end-to-end test's tiny budget, without its warm start (a residual run has none)
SMALL = [*(o for o in TRAIN_SMALL if not o.startswith("pretrain.")), "n_timesteps=512"]


@pytest.fixture(scope="module")
def env():
    e = gym.make("PPS-Insert-v0")
    yield e
    e.close()


def _episode(env, act, seed, first_obs=None):
    """(peak force, success, steps, actions) of one episode of ``act(obs) -> action`` (from the reset of
    ``seed``, or from ``first_obs`` when the env was reset already)."""
    obs = env.reset(seed=seed)[0] if first_obs is None else first_obs
    actions = []
    while True:
        action = act(obs)
        actions.append(np.array(action))
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return info["peak_contact_force"], info["is_success"], len(actions), np.array(actions)


@pytest.mark.parametrize(
    "policy, scale, match",
    [
        ("", 0.3, r"residual.policy must be a non-empty string, got ''"),
        ("switch", 0.0, r"residual.scale must be a number in \(0, 1\], got 0.0"),
        ("switch", 1.5, r"residual.scale must be a number in \(0, 1\], got 1.5"),
        ("switch", True, r"residual.scale must be a number in \(0, 1\], got True"),
    ],
)
def test_spec_names_the_parameter_and_its_range(policy, scale, match):
    with pytest.raises(ValueError, match=match):
        ResidualSpec(policy, scale)


def test_config_section_is_checked():
    cfg = load_train_config(RESIDUAL_CONFIG)
    assert cfg.residual == ResidualSpec("early_switch", 0.3)
    assert cfg.pretrain is None
    keys = r"residual must be null or a mapping with the keys \['policy', 'scale'\]"
    with pytest.raises(ValueError, match=keys):
        TrainConfig.parse({**cfg.as_dict(), "residual": {"policy": "switch"}}, "PPS-Insert-v0")
    names = r"residual.policy must be one of \['stiff', 'compliant', 'switch', 'early_switch'\], got 'nope'"
    with pytest.raises(ValueError, match=names):  # the task's scripted policies
        TrainConfig.parse({**cfg.as_dict(), "residual": {"policy": "nope", "scale": 0.3}}, "PPS-Insert-v0")
    with pytest.raises(ValueError, match="residual and pretrain do not combine"):
        TrainConfig.parse(
            {**cfg.as_dict(), "pretrain": load_train_config(DEFAULT_CONFIG).as_dict()["pretrain"]}, "PPS-Insert-v0"
        )


def test_wrapper_spaces_pass_the_env_checker(env):
    wrapped = ResidualWrapper(env, "early_switch", 0.3)
    assert wrapped.observation_space.shape == (env.observation_space.shape[0] + 4,)
    assert wrapped.action_space == env.action_space
    with pytest.warns(UserWarning, match="different from the unwrapped"):
        check_env(wrapped, skip_render_check=True)
    obs, _ = wrapped.reset(seed=5)
    assert wrapped.observation_space.contains(obs)
    np.testing.assert_array_equal(obs[-4:], wrapped.control.base_action)


def test_a_zero_correction_is_the_scripted_policy(env):
    wrapped = ResidualWrapper(env, "early_switch", 0.3)
    for seed in (2500, 2501):
        scripted = InsertScriptedPolicy("early_switch", env)
        obs, _ = env.reset(seed=seed)
        scripted.reset(obs)
        alone = _episode(env, scripted, seed=None, first_obs=obs)
        sent = []  # the env's actions: with a zero correction, the base actions

        def zero(obs, sent=sent):
            sent.append(wrapped.control.act(np.zeros(4)))
            return np.zeros(4, dtype=np.float32)

        corrected = _episode(wrapped, zero, seed)
        assert alone[1:3] == corrected[1:3]
        assert corrected[0] == pytest.approx(alone[0], rel=1e-4)
        np.testing.assert_allclose(np.array(sent), alone[3], atol=1e-5)


def test_a_correction_is_added_scaled_and_the_base_follows_the_robot(env):
    wrapped = ResidualWrapper(env, "early_switch", 0.3)
    wrapped.reset(seed=7)
    base = wrapped.control.base_action.copy()
    correction = np.array([1.0, -1.0, 0.5, 2.0], dtype=np.float32)  # 2.0 is clipped to 1 first
    action = wrapped.control.act(correction)
    np.testing.assert_allclose(action, np.clip(base + 0.3 * np.array([1.0, -1.0, 0.5, 1.0]), -1, 1), atol=1e-6)
    with pytest.raises(ValueError, match=r"action must have 4 entries, got shape \(3,\)"):
        wrapped.control.act(np.zeros(3))
    robot = env.unwrapped.robot
    l_before = robot.l_cmd.copy()
    wrapped.step(correction)
    step = ACTUATOR_SPEED * robot.dt
    np.testing.assert_allclose(robot.l_cmd, l_before + action[:3] * step, atol=1e-9)
    # the scripted base planned its next action from what the robot was commanded, not from its own plan
    np.testing.assert_allclose(wrapped.control.base.l_cmd, robot.l_cmd + wrapped.control.base_action[:3] * step)


def test_a_residual_run_is_evaluated_as_it_was_trained(tmp_path):
    cfg = apply_overrides(load_train_config(RESIDUAL_CONFIG), SMALL)
    run = tmp_path / "residual"
    train(cfg, run, 3, progress_bar=False)
    env = gym.make("PPS-Insert-v0")
    try:
        policy = load_policy(str(run), env)
        assert isinstance(policy, ResidualPolicy)
        # training's path: the wrapper, whose observations the PPO policy acts on
        wrapped = ResidualWrapper(env, "early_switch", 0.3)
        trained = TrainedPolicy(find_run(str(run)), wrapped)
        in_training = _episode(wrapped, trained, seed=11)
    finally:
        env.close()
    rows = evaluate("PPS-Insert-v0", [str(run)], episodes=1, seed=11, workers=1)
    assert rows[0]["success"] == in_training[1]
    assert rows[0]["peak_force"] == pytest.approx(in_training[0], rel=1e-6)
    # exported to rl-zoo3's layout, the run still acts with its scripted base (the config.yml's env_wrapper)
    exported = export_run(str(run), tmp_path / "logs")
    assert trained_residual(find_run(str(exported))) == {"policy": "early_switch", "scale": 0.3}
    zoo_rows = evaluate("PPS-Insert-v0", [str(exported)], episodes=1, seed=11, workers=1)
    assert zoo_rows[0]["peak_force"] == pytest.approx(in_training[0], rel=1e-6)


@pytest.mark.parametrize(
    "wrapper_name", ["pps_agents.ppo.residual.ResidualWrapper", "pps_agents.residual.ResidualWrapper"]
)
def test_rl_zoo3s_own_saved_config_names_the_residual(tmp_path, wrapper_name):
    """rl-zoo3's train saves its hyperparameters as an OrderedDict (PyYAML's Python tag); experiments exported
    before the package had sub-packages name the wrapper by its old module."""
    from collections import OrderedDict

    model, stats = tmp_path / "PPS-Insert-v0.zip", tmp_path / "PPS-Insert-v0"
    model.write_bytes(b"")
    stats.mkdir()
    wrapper = [{wrapper_name: {"policy": "switch", "scale": 0.5}}]
    (stats / "config.yml").write_text(yaml.dump(OrderedDict([("env_wrapper", wrapper), ("n_envs", 2)])))
    assert trained_residual(find_run(str(tmp_path))) == {"policy": "switch", "scale": 0.5}
    (stats / "config.yml").write_text(yaml.dump(OrderedDict([("n_envs", 2)])))
    assert trained_residual(find_run(str(tmp_path))) is None


def test_rl_zoo3_wraps_a_residual_run_from_its_hyperparameters(env):
    from pps_agents.zoo import zoo_hyperparameters
    from rl_zoo3.utils import get_wrapper_class

    flat = zoo_hyperparameters(load_train_config(RESIDUAL_CONFIG))
    assert flat["env_wrapper"] == [
        {"pps_agents.ppo.residual.ResidualWrapper": {"policy": "early_switch", "scale": 0.3}}
    ]
    wrapped = get_wrapper_class(flat)(env)
    assert isinstance(wrapped, ResidualWrapper) and wrapped.control.spec == ResidualSpec("early_switch", 0.3)


def test_init_from_a_policy_trained_without_the_residual_is_refused(tmp_path):
    from pps_agents.ppo.train import prepare

    cfg = apply_overrides(load_train_config(RESIDUAL_CONFIG), [*SMALL, "init_from=pretrained"])
    with pytest.raises(
        ValueError,
        match=r"this config has residual=\{'policy': 'early_switch', 'scale': 0.3\}, init_from 'pretrained' was "
        r"trained with None",
    ):
        prepare(cfg, tmp_path / "run", 0)
    assert not (tmp_path / "run").exists()  # refused before anything is written

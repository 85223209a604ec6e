"""Every registered env id: both env checkers, determinism, bad actions, pickling, closing twice, and the
conventions shared by the suite (reset info with the step keys, ``dt``, the Robot/Task delegation)."""

import math
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pps_gym
from pps_gym.envs import RobotTaskEnv
from pps_gym.envs.pps_env import DEFAULT_DESIGN

ENV_IDS = sorted(pps_gym.ENVIRONMENTS)


def _rollout(env, seed: int, n: int = 20) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(n):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        out.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env_passes_without_warnings(env_id):
    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_stable_baselines3_check_env_passes(env_id):
    from stable_baselines3.common import env_checker as sb3_checker  # the train extra is part of `make test`

    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_checker.check_env(env.unwrapped, warn=True)
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_two_instances_are_bit_identical_for_equal_seeds(env_id):
    a, b = gym.make(env_id), gym.make(env_id)
    ra, rb = _rollout(a, 11), _rollout(b, 11)
    assert len(ra) == len(rb) and all(np.array_equal(x, y) for x, y in zip(ra, rb, strict=True))
    a.close()
    b.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("bad", [np.zeros(3), np.array([0.0, np.nan, 0.0, 0.0]), np.array([np.inf, 0, 0, 0])])
def test_bad_actions_raise_and_change_nothing(env_id, bad):
    env = gym.make(env_id)
    env.reset(seed=2)
    before = env.unwrapped.robot.sim.platform_pose()
    with pytest.raises(ValueError, match="action must"):
        env.step(bad)
    np.testing.assert_array_equal(env.unwrapped.robot.sim.platform_pose(), before)
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_pickled_copy_replays_and_close_is_idempotent(env_id):
    env = gym.make(env_id)
    clone = pickle.loads(pickle.dumps(env.unwrapped))
    np.testing.assert_array_equal(clone.reset(seed=4)[0], env.unwrapped.reset(seed=4)[0])
    clone.close()
    clone.close()
    env.close()
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_conventions_reset_info_dt_and_delegation(env_id):
    env = gym.make(env_id)
    unwrapped = env.unwrapped
    assert isinstance(unwrapped, RobotTaskEnv) and unwrapped.task.sim is unwrapped.robot.sim
    assert unwrapped.dt == pytest.approx(1.0 / env.metadata["render_fps"])
    _, reset_info = env.reset(seed=5)
    _, _, _, _, info = env.step(np.zeros(4, np.float32))
    assert set(info) <= set(reset_info)
    fresh = gym.make(env_id)
    with pytest.raises(RuntimeError, match="call reset"):
        fresh.unwrapped.step(np.zeros(4, np.float32))
    fresh.close()
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_time_limit_layout_and_documented_info(env_id):
    from gymnasium.envs.registration import load_env_creator

    env = gym.make(f"pps_gym:{env_id}")
    entry, steps = pps_gym.ENVIRONMENTS[env_id]
    assert env.spec.max_episode_steps == steps
    unwrapped = env.unwrapped
    covered = np.zeros(env.observation_space.shape[0], dtype=int)
    for e in unwrapped.layout.values():
        covered[e.slice] += 1
        low, high = env.observation_space.low[e.slice], env.observation_space.high[e.slice]
        assert e.unit and np.all(low == e.low) and np.all(high == e.high)
    assert np.all(covered == 1)
    # every info key is in the task's info_keys table and named in the env's docstring
    table = unwrapped.task.info_keys
    assert type(unwrapped) is load_env_creator(entry)
    _, info = env.reset(seed=1)
    assert set(info) == set(table) | {"scenario"}
    for key in table:
        assert f"``{key}``" in type(unwrapped).__doc__ or key.startswith("reward_"), key
    env.close()


@pytest.mark.parametrize("name", ["task_insert", "task_track", "task_flush"])
def test_task_config_files_hold_the_defaults(name):
    import dataclasses
    import pathlib

    from pps_gym.envs import load_env_config

    env_id, kwargs = load_env_config(pathlib.Path(__file__).resolve().parents[2] / "configs" / f"{name}.yaml")
    env = gym.make(env_id, **kwargs)
    default = gym.make(env_id)
    for section in ("randomisation", "reward_weights"):
        got, want = (
            dataclasses.asdict(getattr(env.unwrapped, section)),
            dataclasses.asdict(getattr(default.unwrapped, section)),
        )
        assert got.keys() == want.keys()
        for key in want:
            np.testing.assert_allclose(got[key], want[key], rtol=1e-4, err_msg=f"{name}: {section}.{key}")
    env.close()
    default.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_tool_length_moves_the_tip_and_a_bad_one_is_refused(env_id):
    env = gym.make(env_id, tool_length=0.12)
    try:
        assert env.unwrapped.robot.tool.length == 0.12
        env.reset(seed=0)
        tip = env.unwrapped.robot.sim.tool_tip()[0]
        mp = env.unwrapped.robot.sim.platform_pose()[:3]
        assert np.linalg.norm(np.asarray(mp) - tip) == pytest.approx(0.12, abs=2e-3)
    finally:
        env.close()
    with pytest.raises(ValueError, match=r"tool_length must be in \[0.03, 0.3\]"):
        gym.make(env_id, tool_length=0.5)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_design_given_as_a_mapping_changes_those_fields_and_a_bad_one_is_refused(env_id):
    env = gym.make(env_id, design={"gamma": math.radians(75.0), "b": 0.13})
    try:
        design = env.unwrapped.design
        assert (design.gamma, design.b, design.a) == (math.radians(75.0), 0.13, DEFAULT_DESIGN.a)
        env.reset(seed=0)
        assert env.unwrapped.robot.sim.design.gamma == design.gamma  # the simulated robot is that design
    finally:
        env.close()
    with pytest.raises(ValueError, match=r"design has unknown keys \['tilt'\]; allowed: \['a', 'b', 'delta'"):
        gym.make(env_id, design={"tilt": 1.0})
    with pytest.raises(ValueError, match=r"gamma must be in \[0, 1.5708\]"):
        gym.make(env_id, design={"gamma": 2.0})
    with pytest.raises(ValueError, match=r"pps_gym\.core\.Design or a mapping of its fields, got float"):
        gym.make(env_id, design=1.0)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_an_env_pickles_through_ezpickle_with_the_arguments_it_was_given(env_id):
    from gymnasium.utils import EzPickle

    env = gym.make(env_id, fixed_shape=0.5, render_width=64).unwrapped
    assert isinstance(env, EzPickle) and env._ezpickle_kwargs["fixed_shape"] == 0.5
    clone = pickle.loads(pickle.dumps(env))
    assert clone.fixed_shape == 0.5 and clone.render_size == (64, 240) and clone.task is not env.task
    env.close()
    clone.close()


def test_every_argument_of_every_task_env_is_documented_and_listed_in_its_docstring():
    from pps_gym.envs import PPSTaskEnv, env_class
    from pps_gym.envs.pps_env import SHARED_ARGUMENTS

    for env_id in ENV_IDS:
        cls = env_class(env_id)
        assert set(cls.kwarg_names()) == set(cls.ARGUMENTS) | set(SHARED_ARGUMENTS)
        for name in cls.kwarg_names():
            assert f"- ``{name}`` = " in cls.__doc__, (env_id, name)
        for key in cls.task_class.info_keys:
            assert f"- ``{key}``: " in cls.__doc__, (env_id, key)
        assert "@" not in cls.__doc__.replace("@dataclass", "")

    with pytest.raises(TypeError, match=r"Undocumented.ARGUMENTS must say what \['depth'\] are"):

        class Undocumented(PPSTaskEnv):
            """A task env.

            @info_and_arguments@
            """

            def __init__(self, depth: float = 1.0, **shared):
                super().__init__({"depth": depth}, **shared)

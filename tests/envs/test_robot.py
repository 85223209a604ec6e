"""The robot's health: the physics guard plus the pose estimate that the observation is built from."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pps_gym  # noqa: F401
from pps_gym.envs.robot import ESTIMATE_TOLERANCE, SHAPE_RANGE, SHAPE_SPEED


def test_health_flags_a_stale_or_jammed_pose_estimate_in_free_space():
    env = gym.make("PPS-Insert-v0")
    env.reset(seed=0)
    env.step(np.zeros(4, np.float32))
    robot = env.unwrapped.robot
    assert robot.health(free_space=True).ok
    z, psi, theta = robot.tracker.q
    robot.tracker._set((z, psi, theta + 2 * ESTIMATE_TOLERANCE / 0.094))  # the tip estimate moves ~1 cm
    jammed = robot.health(free_space=True)
    assert not jammed.ok and jammed.reason.startswith("estimated peg tip") and "(jammed)" in jammed.reason
    assert robot.health(free_space=False).ok  # near or in the hole the compliance deflects the tip: not a fault
    robot.tracker._set((z, psi, theta))
    robot.estimate_ok = False
    assert robot.health(free_space=False).reason == "no rigid pose fits the measured inputs (stale pose estimate)"
    env.close()


@pytest.mark.parametrize("env_id", ["PPS-Insert-v0", "PPS-Flush-v0", "PPS-Track-v0"])
def test_shape_target_action_names_the_shape_and_keeps_the_speed_limit(env_id):
    env = gym.make(env_id, shape_action="target")
    check_env(env.unwrapped, skip_render_check=True)
    env.reset(seed=0)
    robot = env.unwrapped.robot
    lo, hi = SHAPE_RANGE
    step = SHAPE_SPEED * robot.dt
    for a, goal in ((-1.0, lo), (1.0, hi), (0.0, 0.5 * (lo + hi)), (-0.5, lo + 0.25 * (hi - lo))):
        before = robot.delta_cmd
        robot.apply(np.array([0.0, 0.0, 0.0, a]))
        assert abs(robot.delta_cmd - before) <= step + 1e-12  # one step moves at most the speed limit
        assert abs(robot.delta_cmd - goal) < abs(before - goal) or robot.delta_cmd == pytest.approx(goal)
        for _ in range(int((hi - lo) / step) + 1):
            robot.apply(np.array([0.0, 0.0, 0.0, a]))
        assert robot.delta_cmd == pytest.approx(goal)  # a held action reaches its shape and stays there
    env.close()


def test_shape_rate_action_moves_the_shape_target_by_the_rate():
    rate = gym.make("PPS-Insert-v0").unwrapped
    rate.reset(seed=0)
    start = rate.robot.delta_cmd
    rate.robot.apply(np.array([0.0, 0.0, 0.0, -0.5]))
    assert rate.robot.delta_cmd == pytest.approx(start - 0.5 * SHAPE_SPEED * rate.robot.dt)
    rate.close()


START_SHAPES = tuple(np.radians([2.0, 15.0, 30.0]))


@pytest.mark.parametrize("control_mode", ["pose", "actuator"])
def test_start_shapes_are_drawn_from_np_random_and_settled_before_the_episode(control_mode):
    no_push = {"disturbance_force": 0.0}  # so that the F/T reads only its noise in free space
    env = gym.make("PPS-Insert-v0", control_mode=control_mode, start_shapes=START_SHAPES, randomisation=no_push)
    robot, task = env.unwrapped.robot, env.unwrapped.task
    drawn = set()
    for seed in range(20):
        _, info = env.reset(seed=seed)
        k = int(np.argmin(np.abs(np.array(START_SHAPES) - info["delta"])))
        drawn.add(k)
        assert info["delta"] == pytest.approx(START_SHAPES[k], abs=1e-3) and robot.delta_cmd == START_SHAPES[k]
        assert task.steps == 0 and info["contact_force"] == 0.0 and info["physics_ok"]
        np.testing.assert_allclose(robot.q_cmd, robot.sim.home_pose[2:5])  # the home (z, psi, theta)
        # the hole is placed from the tip where the episode starts
        sc = info["scenario"]
        hole_top = robot.sim.fixture_frame("hole")[0]
        np.testing.assert_allclose(hole_top - robot.sim.tool_tip()[0], [*sc.hole_offset, -sc.start_height], atol=1e-7)
        _, _, terminated, _, step_info = env.step(np.zeros(4, np.float32))
        assert step_info["physics_ok"] and not terminated
        assert np.linalg.norm(robot.ft[:3]) < 0.6  # tared at its own start state: only noise, N
    assert drawn == {0, 1, 2}
    first = env.reset(seed=4)[0]
    np.testing.assert_array_equal(env.reset(seed=4)[0], first)  # seeded: the same start, the same scenario
    env.close()


def test_a_start_shape_state_is_the_state_of_an_env_built_at_that_shape():
    from pps_gym.envs.pps_env import DEFAULT_DESIGN

    shaped = gym.make("PPS-Insert-v0", start_shapes=(START_SHAPES[1],)).unwrapped
    built = gym.make("PPS-Insert-v0", design=DEFAULT_DESIGN.with_shape(delta=START_SHAPES[1])).unwrapped
    for env in (shaped, built):
        env.reset(seed=0)
    np.testing.assert_allclose(shaped.robot.sim.tool_tip()[0], built.robot.sim.tool_tip()[0], atol=1e-6)
    np.testing.assert_allclose(shaped.robot.l_cmd, built.robot.l_cmd, atol=1e-9)
    np.testing.assert_allclose(shaped.robot.ft_bias, built.robot.ft_bias, atol=1e-3)
    shaped.close()
    built.close()


def test_start_shapes_take_one_draw_before_the_scenario_and_none_without_them():
    # (tests/envs/test_insert_regression.py holds whole recorded episodes: without start_shapes they are unchanged)
    plain = gym.make("PPS-Insert-v0")
    shaped = gym.make("PPS-Insert-v0", start_shapes=START_SHAPES[:2])
    rules = plain.unwrapped.task.rules
    _, info = plain.reset(seed=0)
    assert info["delta"] == pytest.approx(np.radians(60.0), abs=1e-3)
    np.testing.assert_array_equal(info["scenario"].hole_offset, rules.sample(np.random.default_rng(0)).hole_offset)
    _, info = shaped.reset(seed=0)
    rng = np.random.default_rng(0)
    assert info["delta"] == pytest.approx(START_SHAPES[int(rng.integers(2))], abs=1e-3)
    np.testing.assert_array_equal(info["scenario"].hole_offset, rules.sample(rng).hole_offset)
    plain.close()
    shaped.close()

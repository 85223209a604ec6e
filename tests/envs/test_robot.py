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

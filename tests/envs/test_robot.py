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


@pytest.mark.parametrize("control_mode", ["pose", "actuator"])
def test_start_shape_is_drawn_from_np_random_and_reached_before_the_episode(control_mode):
    low, high = np.radians(2.0), np.radians(30.0)
    env = gym.make("PPS-Insert-v0", control_mode=control_mode, start_shape=(low, high))
    robot, task = env.unwrapped.robot, env.unwrapped.task
    shapes = []
    for seed in (0, 1, 2):
        _, info = env.reset(seed=seed)
        shapes.append(info["delta"])
        assert low - 0.01 <= info["delta"] <= high + 0.01  # reached, within the shape servo's settling
        assert robot.delta_cmd == pytest.approx(info["delta"], abs=0.01)
        assert task.steps == 0 and info["contact_force"] == 0.0 and info["physics_ok"]
        # the hole is placed from the tip where the episode starts
        sc = info["scenario"]
        hole_top = robot.sim.hole_frame()[0]
        np.testing.assert_allclose(hole_top - robot.sim.peg_tip()[0], [*sc.hole_offset, -sc.start_height], atol=1e-7)
        _, _, terminated, _, step_info = env.step(np.zeros(4, np.float32))
        assert step_info["physics_ok"] and not terminated
        if control_mode == "pose":  # the commanded (z, psi, theta) were held while the shape moved
            np.testing.assert_allclose(robot.q_cmd, robot.sim.home_pose[2:5])
    assert len(set(np.round(shapes, 4))) == 3
    assert env.reset(seed=1)[1]["delta"] == shapes[1]  # the draw is the env's np_random: seeded
    env.close()


def test_without_start_shape_the_episode_starts_at_the_design_shape_and_draws_nothing():
    # (tests/envs/test_insert_regression.py holds whole recorded episodes: without start_shape they are unchanged)
    env = gym.make("PPS-Insert-v0")
    _, info = env.reset(seed=0)
    assert info["delta"] == pytest.approx(np.radians(60.0), abs=1e-3)
    with_shape = gym.make("PPS-Insert-v0", start_shape=(np.radians(60.0), np.radians(60.0)))
    _, shaped = with_shape.reset(seed=0)
    assert shaped["delta"] == pytest.approx(info["delta"], abs=1e-3)
    # the start shape is drawn first, so the scenario comes one draw later in the same stream
    assert not np.allclose(shaped["scenario"].hole_offset, info["scenario"].hole_offset)
    env.close()
    with_shape.close()

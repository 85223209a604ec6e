"""The robot's health: the physics guard plus the pose estimate that the observation is built from."""

import gymnasium as gym
import numpy as np

import pps_gym  # noqa: F401
from pps_gym.envs.robot import ESTIMATE_TOLERANCE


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

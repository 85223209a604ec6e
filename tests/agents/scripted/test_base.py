"""What every scripted policy shares."""

import math

import gymnasium as gym
import numpy as np
from pps_agents.scripted import TrackScriptedPolicy
from pps_agents.scripted.base import model_shape

import pps_gym  # noqa: F401


def test_a_sensed_shape_at_the_range_end_is_one_the_core_takes():
    sensed = float(np.float32(math.pi / 2))  # the observation is float32: pi/2 rounds up
    assert sensed > math.pi / 2 and model_shape(sensed) == math.pi / 2
    assert model_shape(0.0) == 1e-3 and model_shape(0.5) == 0.5


def test_a_policy_runs_at_the_t_shape():
    """A design held at delta = 90 deg (the paper's T shape, in the design study's grid) senses pi/2."""
    env = gym.make("PPS-Track-v0", fixed_shape=math.pi / 2)
    try:
        obs, _ = env.reset(seed=0)
        policy = TrackScriptedPolicy("stiff", env.unwrapped)
        policy.reset(obs)
        for _ in range(5):
            obs, *_ = env.step(policy(obs))
    finally:
        env.close()

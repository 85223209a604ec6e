"""PPS-Track-v0's and PPS-Flush-v0's success and failure rules on chosen states (as ``test_insert_rules.py``
checks Insert's): the step at which each rule turns, with the simulator's readings set by the test."""

from __future__ import annotations

from collections.abc import Iterator

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401
from pps_gym.envs.tasks.track import PATH_STEPS

NO_ACTION = np.zeros(4)


@pytest.fixture
def track() -> Iterator:
    env = gym.make("PPS-Track-v0").unwrapped
    env.reset(seed=0)
    yield env
    env.close()


@pytest.fixture
def flush() -> Iterator:
    env = gym.make("PPS-Flush-v0").unwrapped
    env.reset(seed=0, options={"scenario": {"plate_tilt": [0.0, 0.0]}})  # level: a vertical tool is flush
    yield env
    env.close()


def _evaluate(env):
    m = env.robot.sense(env.np_random, env.task.ft_noise, stepped=False)
    return env.task.evaluate(env.robot, m, NO_ACTION)


def _track_step(env, error: float) -> object:
    """One step of the Track task whose tool pose error is ``error`` m."""
    task = env.task
    task.steps += 1
    task.error = task.tip_error = error
    task._sq_sum += error**2
    task.max_error = max(task.max_error, error)
    return _evaluate(env)


def test_track_succeeds_at_the_paths_end_and_not_a_step_before(track):
    small = 0.5 * track.task.success_error
    for _ in range(PATH_STEPS - 1):
        result = _track_step(track, small)
        assert not result.terminated and not result.info["is_success"]
    result = _track_step(track, small)
    assert result.terminated and result.info["is_success"]


def test_track_fails_at_the_paths_end_above_the_rms_bound(track):
    for _ in range(PATH_STEPS):
        result = _track_step(track, 1.01 * track.task.success_error)
    assert result.terminated and not result.info["is_success"]


def test_a_lost_tool_ends_a_track_episode_as_a_failure_at_once(track):
    lost = track.task.w.lost_error
    assert not _track_step(track, lost).terminated  # at the bound: not lost yet
    result = _track_step(track, 1.001 * lost)
    assert result.terminated and not result.info["is_success"]
    assert result.info["reward_failure"] == -track.task.w.failure


def _flush_step(env, normal_force: float) -> object:
    """One step of the Flush task with the plate pushing the tool up with ``normal_force`` N."""
    env.task.sim.contact_wrench = lambda name: np.array([0.0, 0.0, normal_force])
    env.task.after_physics()
    return _evaluate(env)


def test_flush_succeeds_after_exactly_hold_steps_seated(flush):
    w = flush.task.w
    for step in range(1, w.hold_steps):
        result = _flush_step(flush, w.target_force)
        assert result.info["seated_steps"] == step and not result.terminated
    result = _flush_step(flush, w.target_force)
    assert result.info["seated_steps"] == w.hold_steps and result.terminated and result.info["is_success"]


def test_flush_counts_seated_steps_again_from_zero_when_the_pad_unseats(flush):
    w = flush.task.w
    for _ in range(w.hold_steps - 1):
        _flush_step(flush, w.target_force)
    result = _flush_step(flush, w.target_force - w.force_band - 0.5)  # below the band: not seated
    assert result.info["seated_steps"] == 0 and not result.terminated
    assert _flush_step(flush, w.target_force - w.force_band).info["seated_steps"] == 1  # the band's edge seats


def test_a_force_above_the_damage_limit_ends_a_flush_episode_as_a_failure(flush):
    assert not _flush_step(flush, flush.task.damage_force).terminated  # at the limit: no damage
    result = _flush_step(flush, 1.01 * flush.task.damage_force)
    assert result.terminated and not result.info["is_success"]
    assert result.info["reward_failure"] == -flush.task.w.failure

"""PPS-Track-v0: the path, the error's definition, the observation entries against the core, the ends,
and the trade-off it is built to show (stiff tracks, compliant strays)."""

import math

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401
from pps_gym.core import complete_pose, forward_position
from pps_gym.core.rotations import euler_zyx
from pps_gym.envs.tasks.track import PATH_STEPS, SEGMENT_STEPS, TRACK_OBS_LAYOUT, TrackPath
from pps_gym.envs.thresholds import STAR_SHAPE

WAYPOINTS = [[-0.01, 0.0, 0.02], [-0.012, 0.01, -0.01], [-0.008, 0.0, 0.0]]


def _get(obs, name):
    return TRACK_OBS_LAYOUT.read(obs, name)


def test_path_passes_the_waypoints_with_zero_rate_there():
    start = np.array([0.3, 0.0, 0.0])
    path = TrackPath(start, np.array(WAYPOINTS), 0.04)
    np.testing.assert_allclose(path.at(0)[0], start)
    for k, w in enumerate(WAYPOINTS, start=1):
        q, rate = path.at(k * SEGMENT_STEPS)
        np.testing.assert_allclose(q, start + np.array(w), atol=1e-12)
        np.testing.assert_allclose(rate, 0.0, atol=1e-12)
    mid, rate = path.at(SEGMENT_STEPS // 2)  # minimum jerk: half way, at 15/8 of the mean rate
    np.testing.assert_allclose(mid, start + 0.5 * np.array(WAYPOINTS[0]), atol=1e-12)
    np.testing.assert_allclose(rate, 1.875 * np.array(WAYPOINTS[0]) / (SEGMENT_STEPS * 0.04), atol=1e-12)
    np.testing.assert_allclose(path.at(PATH_STEPS + 50)[0], start + np.array(WAYPOINTS[-1]))


def test_observation_entries_and_error_match_their_definitions():
    env = gym.make("PPS-Track-v0", fixed_shape=STAR_SHAPE)
    obs, info = env.reset(seed=3, options={"scenario": {"waypoints": WAYPOINTS}})
    base = env.unwrapped
    rng = np.random.default_rng(0)
    for _ in range(12):
        obs, _, _, _, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
    task = base.task
    q, rate = task.path.at(task.steps)
    np.testing.assert_allclose(_get(obs, "target_pose"), q, rtol=1e-6)
    np.testing.assert_allclose(_get(obs, "target_pose_rate"), rate, rtol=1e-5, atol=1e-7)
    # the estimate is the core's forward kinematics of the measured inputs at the measured shape
    l = _get(obs, "actuator_position")
    delta = float(_get(obs, "delta")[0])
    est = np.asarray(forward_position(base.design.with_shape(delta=delta), l, guess=complete_pose(base.design, *q)))
    np.testing.assert_allclose(_get(obs, "pose_error_estimate"), q - est[[2, 3, 4]], atol=2e-6)
    # the error: the larger of the tip's and the MP centre's distances from the core's targets
    pose = np.asarray(complete_pose(base.design, *q))
    tip_target = pose[:3] + euler_zyx(*pose[3:]) @ np.array([0.0, 0.0, -base.robot.tool.length])
    tip, _ = base.robot.sim.tool_tip()
    centre = base.robot.sim.platform_pose()[:3]
    want = max(np.linalg.norm(tip - tip_target), np.linalg.norm(centre - pose[:3]))
    assert info["tracking_error"] == pytest.approx(want, rel=1e-9)
    assert info["tip_error"] == pytest.approx(np.linalg.norm(tip - tip_target), rel=1e-9)
    env.close()


def test_holding_still_fails_and_the_path_end_terminates():
    env = gym.make("PPS-Track-v0")
    env.reset(seed=0, options={"scenario": {"waypoints": WAYPOINTS}})
    steps, terminated = 0, False
    while not terminated:
        _, _, terminated, truncated, info = env.step(np.zeros(4, np.float32))
        steps += 1
        assert not truncated
    assert steps == PATH_STEPS and not info["is_success"] and info["rms_tracking_error"] > 0.007
    env.close()


def test_bad_scenarios_and_settings_are_rejected():
    env = gym.make("PPS-Track-v0")
    with pytest.raises(ValueError, match="waypoints"):
        env.reset(options={"scenario": {"waypoints": [[0.0, 0.0, 0.0]]}})
    with pytest.raises(ValueError, match="unknown keys"):
        env.reset(options={"scenario": {"hole_offset": [0, 0]}})
    env.close()
    with pytest.raises(ValueError, match="load_point"):
        gym.make("PPS-Track-v0", randomisation={"load_point": 2.0})
    with pytest.raises(ValueError, match="success_error"):
        gym.make("PPS-Track-v0", success_error=1.0)


def test_stiff_shape_tracks_within_a_third_of_the_compliant_error():
    from pps_agents.scripted.track import TrackScriptedPolicy

    env = gym.make("PPS-Track-v0")
    rms = {}
    for kind in ("stiff", "compliant"):
        policy = TrackScriptedPolicy(kind, env)
        errors = []
        for seed in (21, 22):
            obs, _ = env.reset(seed=seed)
            policy.reset(obs)
            done = False
            while not done:
                obs, _, terminated, truncated, info = env.step(policy(obs))
                done = terminated or truncated
            assert info["is_success"], (kind, seed)
            errors.append(info["rms_tracking_error"])
        rms[kind] = np.mean(errors)
    assert rms["stiff"] <= rms["compliant"] / 3
    assert math.isfinite(rms["compliant"])
    env.close()

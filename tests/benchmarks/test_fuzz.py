"""The fuzz, short: adversarial episodes pass every check; and its checks do catch what they look for."""

import gymnasium as gym
import numpy as np

import pps_gym  # noqa: F401
from benchmarks.fuzz import _check_step, fuzz, independent_fault


def test_short_fuzz_passes_every_check():
    report = fuzz(physics_steps=40_000, workers=1, seed=5)
    assert report.failures == [], report.failures[:5]
    assert report.physics_steps >= 40_000 and report.env_steps * 20 == report.physics_steps
    assert set(report.resets) == {"seeded", "explicit scenario"} and len(report.strategies) >= 4
    assert report.malformed_rejected > 0
    assert report.memory_growth_mb < 20.0


def test_the_checks_catch_faults_the_guard_would_miss():
    env = gym.make("PPS-Insert-v0")
    obs, info = env.reset(seed=0)
    assert independent_fault(env, None) == ""
    tracker = env.unwrapped.robot.tracker
    z, psi, theta = tracker.q
    tracker._set((z, psi, theta + 0.2))  # an estimate far from the simulated mechanism
    assert "from the forward kinematics of its measured inputs in free space" in independent_fault(env, None)
    tracker._set((z, psi, theta))
    far = env.unwrapped.robot.sim.platform_pose()[:3] + np.array([0.0, 0.0, 0.1])  # 0.1 m in one 40 ms step
    assert "MP speed" in independent_fault(env, far)
    bad = obs.copy()
    bad[0] = np.nan
    assert _check_step(env, bad, 0.0, False, info, "here") == ["here: observation outside its space or not finite"]
    faulty = {**info, "physics_ok": False, "physics_reason": "x"}
    assert _check_step(env, obs, float("inf"), False, faulty, "here") == [
        "here: reward inf not finite",
        "here: guard fault 'x' did not end the episode",
    ]
    env.close()

"""PPS-Flush-v0: the plate fixture, the observation entries against their definitions, seating, the
potentials of the reward, and the errors of bad settings."""

import math

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401
from pps_gym.core.rotations import euler_zyx
from pps_gym.envs.tasks.flush import FLUSH_OBS_LAYOUT
from pps_gym.envs.thresholds import STAR_SHAPE

SCENARIO = {"plate_tilt": [0.0, math.radians(2.0)], "start_gap": 0.005, "tilt_error": [0.0, 0.004], "gap_error": 3e-4}


def _get(obs, name):
    return FLUSH_OBS_LAYOUT.read(obs, name)


def test_plate_is_placed_under_the_tip_with_the_scenario_tilt():
    env = gym.make("PPS-Flush-v0", fixed_shape=STAR_SHAPE)
    obs, info = env.reset(seed=0, options={"scenario": SCENARIO})
    sim = env.unwrapped.robot.sim
    pos, rot = sim.fixture_frame("plate")
    tip, _ = sim.tool_tip()
    np.testing.assert_allclose(pos[:2], tip[:2], atol=1e-9)
    assert tip[2] - pos[2] == pytest.approx(0.005, abs=1e-9)
    np.testing.assert_allclose(rot[:, 2], euler_zyx(0.0, math.radians(2.0), 0.0)[:, 2], atol=1e-9)
    assert info["gap"] == pytest.approx(float((tip - pos) @ rot[:, 2]), rel=1e-9)
    assert info["alignment_error"] == pytest.approx(math.radians(2.0), abs=2e-6)  # the settled tool: 0.3 urad
    # the estimates: tilt plus its error, and the estimated tip's height over the estimated plane
    np.testing.assert_allclose(_get(obs, "plate_tilt_estimate"), [0.0, math.radians(2.0) + 0.004], rtol=1e-6)
    tip_est = env.unwrapped.robot.tracker.tool_point()
    normal_est = euler_zyx(0.0, math.radians(2.0) + 0.004, 0.0)[:, 2]
    assert _get(obs, "gap_estimate")[0] == pytest.approx(float((tip_est - pos) @ normal_est) + 3e-4, abs=1e-8)
    env.close()


def test_scripted_stiff_press_seats_the_tool_and_potentials_telescope():
    from pps_agents.scripted.flush import FlushScriptedPolicy

    env = gym.make("PPS-Flush-v0")
    policy = FlushScriptedPolicy("stiff", env)
    obs, info = env.reset(seed=0, options={"scenario": SCENARIO})
    policy.reset(obs)
    start = (info["gap"], info["force_error"], info["alignment_error"])
    sums = dict.fromkeys(("approach", "force", "alignment"), 0.0)
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        for k in sums:
            sums[k] += info[f"reward_{k}"]
        done = terminated or truncated
    assert info["is_success"] and info["seated_steps"] >= 10
    assert info["normal_force"] >= 7.0 and info["alignment_error"] <= math.radians(0.3)
    # potential differences: the sums are the potentials' changes over the episode
    assert sums["approach"] == pytest.approx((min(start[0], 0.02) - max(info["gap"], 0.0)) / 0.01, abs=1e-9)
    assert sums["force"] == pytest.approx(2.0 * (min(start[1] / 10, 1) - min(info["force_error"] / 10, 1)), abs=1e-9)
    want = 0.5 * (min(start[2], math.radians(5)) - info["alignment_error"]) / math.radians(1)
    assert sums["alignment"] == pytest.approx(want, abs=1e-9)
    env.close()


def _press(env, kind, scenario):
    from pps_agents.scripted.flush import FlushScriptedPolicy

    policy = FlushScriptedPolicy(kind, env)
    obs, info = env.reset(seed=0, options={"scenario": scenario})
    policy.reset(obs)
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        done = terminated or truncated
    return info


@pytest.mark.parametrize("misfit_deg", [-1.2, 1.2])
def test_a_misfit_about_y_costs_the_stiff_shape_force_and_the_compliant_shape_little(misfit_deg):
    env = gym.make("PPS-Flush-v0")
    scenario = {
        "plate_tilt": [0.0, math.radians(2.0)],
        "start_gap": 0.005,
        "tilt_error": [0.0, math.radians(misfit_deg)],
    }
    stiff, compliant, active = (_press(env, kind, scenario) for kind in ("stiff", "compliant", "stiff_active"))
    env.close()
    assert stiff["is_success"] and compliant["is_success"] and active["is_success"]
    # 1.2 deg against about 150 N m/rad at a 40 mm half width: the stiff pad is pressed far past 10 N
    assert stiff["peak_contact_force"] > 30.0
    assert compliant["peak_contact_force"] < 0.5 * stiff["peak_contact_force"]
    assert active["peak_contact_force"] < 0.5 * stiff["peak_contact_force"]  # the moment loop's software compliance


def test_tilt_estimate_errors_are_uniform_within_their_tolerances():
    from types import SimpleNamespace

    from pps_gym.envs.tasks.flush import FlushRandomisation, FlushTask

    rand = FlushRandomisation()
    rng = np.random.default_rng(0)
    errors = np.array([FlushTask.sample(SimpleNamespace(rand=rand), rng).tilt_error for _ in range(2000)])  # type: ignore[arg-type]
    assert np.all(np.abs(errors[:, 0]) <= rand.tilt_noise_x) and np.all(np.abs(errors[:, 1]) <= rand.tilt_noise)
    # uniform: a quarter of the draws in each quarter of the range, about y
    counts = np.histogram(errors[:, 1], bins=4, range=(-rand.tilt_noise, rand.tilt_noise))[0]
    assert np.all(np.abs(counts - 500) < 80)


def test_doing_nothing_never_seats():
    env = gym.make("PPS-Flush-v0")
    env.reset(seed=1)
    done = False
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(4, np.float32))
        done = terminated or truncated
    assert truncated and not info["is_success"] and info["peak_contact_force"] == 0.0
    env.close()


def test_bad_scenarios_and_settings_are_rejected():
    env = gym.make("PPS-Flush-v0")
    with pytest.raises(ValueError, match="start_gap"):
        env.reset(options={"scenario": {"start_gap": 0.5}})
    with pytest.raises(ValueError, match="plate_tilt"):
        env.reset(options={"scenario": {"plate_tilt": [0.0, 1.0]}})
    env.close()
    with pytest.raises(ValueError, match="target_force"):
        gym.make("PPS-Flush-v0", reward_weights={"target_force": 100.0})
    with pytest.raises(ValueError, match="hold_steps"):
        gym.make("PPS-Flush-v0", reward_weights={"hold_steps": 0})
    with pytest.raises(ValueError, match="tilt_noise_x"):
        gym.make("PPS-Flush-v0", randomisation={"tilt_noise_x": 1.0})

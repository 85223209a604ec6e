"""Every model-derived observation entry against the core's own functions, called directly.

The pose estimate is the forward kinematics of the observed actuator positions at the observed shape,
the tip-to-hole vector uses that pose's peg tip and the scenario's hole estimate, and the compliance
entries are the 6x6 compliance at that tip: lateral x (``C[0, 0]``) and rotation about y (``C[4, 4]``).
"""

import math

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401
from pps_gym.core import cartesian_compliance, forward_position
from pps_gym.core.rotations import euler_zyx
from pps_gym.envs import OBS_LAYOUT

SCENARIO = {
    "hole_offset": [0.002, -0.0003],
    "start_height": 0.012,
    "hole_tilt": [0.002, 0.03],
    "friction": 0.3,
    "position_error": [0.0007, -0.0004, 0.0002],
    "angle_error": [0.004, -0.003],
}


def entry(obs: np.ndarray, name: str) -> np.ndarray:
    return OBS_LAYOUT.read(obs, name)


def test_observed_entries_make_up_the_observation_and_a_wrong_name_lists_the_names():
    env = gym.make("PPS-Insert-v0")
    obs, _ = env.reset(seed=7, options={"scenario": SCENARIO})
    np.testing.assert_array_equal(np.concatenate([entry(obs, name) for name in OBS_LAYOUT]), obs.astype(float))
    assert entry(obs, "delta").dtype == np.float64
    with pytest.raises(KeyError, match="hole_position_estimate"):
        entry(obs, "hole_position")
    env.close()


@pytest.mark.parametrize(("control_mode", "shape_action"), [("actuator", 0.0), ("actuator", -1.0), ("pose", -0.5)])
def test_model_derived_entries_equal_the_cores_functions(control_mode, shape_action):
    env = gym.make("PPS-Insert-v0", control_mode=control_mode)
    unwrapped = env.unwrapped
    obs, _ = env.reset(seed=7, options={"scenario": SCENARIO})
    for _ in range(12):  # move and reshape, still in free space
        obs, *_ = env.step(np.array([0.3, -0.2, 0.1, shape_action], np.float32))
    l, delta = entry(obs, "actuator_position"), float(entry(obs, "delta")[0])
    design = unwrapped.design.with_shape(delta=delta)
    pose = forward_position(design, l, guess=unwrapped.robot.sim.home_pose)
    np.testing.assert_allclose(entry(obs, "mp_position_estimate"), pose[:3], atol=2e-6)
    np.testing.assert_allclose(entry(obs, "mp_orientation_estimate"), pose[3:], atol=2e-5)
    tip = pose[:3] + euler_zyx(*pose[3:]) @ np.array([0.0, 0.0, -unwrapped.robot.tool.length])
    hole_top = unwrapped.robot.sim.fixture_frame("hole")[0]  # placed from the start tip (tests/envs/test_robot.py)
    hole_estimate = hole_top + np.array(SCENARIO["position_error"])
    np.testing.assert_allclose(entry(obs, "hole_position_estimate"), hole_estimate, atol=1e-6)
    np.testing.assert_allclose(entry(obs, "hole_tilt_estimate"), [0.006, 0.027], atol=1e-7)
    np.testing.assert_allclose(entry(obs, "tip_to_hole_estimate"), hole_estimate - tip, atol=2e-6)
    config = unwrapped.robot.config
    comp = cartesian_compliance(design, pose, config.k_actuator, config.k_constraint, point=tip)
    expected = [math.log10(comp[0, 0]), math.log10(comp[4, 4])]  # lateral x; rotation about y
    np.testing.assert_allclose(entry(obs, "log10_compliance"), expected, atol=1e-4)
    assert abs(math.log10(comp[3, 3]) - expected[1]) > 1e-3 or shape_action == 0.0  # about x differs
    env.close()


def _critic(obs: np.ndarray, name: str) -> np.ndarray:
    from pps_gym.envs.tasks.insert import CRITIC_OBS_LAYOUT

    return CRITIC_OBS_LAYOUT.read(obs, name)


def test_the_critic_entries_follow_the_policys_and_report_the_simulators_truth():
    from pps_gym.envs.tasks.insert import CRITIC_ENTRIES

    plain, critic = gym.make("PPS-Insert-v0"), gym.make("PPS-Insert-v0", critic_observation=True)
    extra = sum(e.size for e in CRITIC_ENTRIES)
    assert critic.observation_space.shape == (plain.observation_space.shape[0] + extra,)
    scenario = {**SCENARIO, "friction": 0.35}
    for env in (plain, critic):
        env.reset(seed=3, options={"scenario": scenario})
    down = np.array([-0.6, -0.6, -0.6, -1.0], np.float32)  # all three actuators down: the peg descends
    for step in range(40):
        mine = plain.step(down)[0]
        theirs, _, terminated, _, info = critic.step(down)
        np.testing.assert_array_equal(theirs[: mine.size], mine)  # the policy's entries are unchanged
        np.testing.assert_allclose(_critic(theirs, "critic_tip_depth"), [info["depth"]], atol=1e-6)
        lateral = np.linalg.norm(_critic(theirs, "critic_tip_offset"))
        np.testing.assert_allclose(lateral, info["tip_lateral_error"], atol=1e-6)
        for name, key in (
            ("critic_contact_force", "contact_force"),
            ("critic_peak_contact_force", "peak_contact_force"),
        ):
            np.testing.assert_allclose(_critic(theirs, name), [min(info[key], 60.0)], rtol=1e-5)  # clipped at 60 N
        np.testing.assert_allclose(_critic(theirs, "critic_elapsed_time"), [(step + 1) * 0.04], rtol=1e-5)
        if terminated:
            break
    np.testing.assert_allclose(_critic(theirs, "critic_hole_position_error"), SCENARIO["position_error"], rtol=1e-5)
    np.testing.assert_allclose(_critic(theirs, "critic_friction"), [0.35], rtol=1e-6)
    np.testing.assert_allclose(_critic(theirs, "critic_clearance"), [5e-4], rtol=1e-6)
    assert info["peak_contact_force"] > 1.0  # the peg touched: the force entries were exercised
    with pytest.raises(ValueError, match="critic_observation must be True or False"):
        gym.make("PPS-Insert-v0", critic_observation="yes")

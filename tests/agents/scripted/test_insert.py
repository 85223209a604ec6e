import math

import gymnasium as gym
import numpy as np
import pytest
from pps_agents.scripted.insert import (
    POLICIES,
    InsertScriptedPolicy,
    height_above_hole_estimate,
)

import pps_gym  # noqa: F401
from pps_gym.envs import OBS_LAYOUT

SCENARIO = {
    "hole_offset": [0.002, 0.0002],
    "start_height": 0.012,
    "hole_tilt": [0.0, 0.005],
    "friction": 0.3,
    "position_error": [0.0008, -0.0003, 0.0],
}


def _episode(kind):
    env = gym.make("PPS-Insert-v0")
    policy = InsertScriptedPolicy(kind, env)
    obs, _ = env.reset(seed=0, options={"scenario": SCENARIO})
    policy.reset(obs)
    deltas, touched = [], []
    while True:
        obs, _, term, trunc, info = env.step(policy(obs))
        deltas.append(info["delta"])
        touched.append(info["peak_contact_force"] > 0.5)
        if term or trunc:
            break
    env.close()
    return np.array(deltas), np.array(touched), info


@pytest.mark.parametrize("error_z", [0.0, 5e-4, -5e-4])
def test_height_above_hole_estimate_is_the_start_height_less_the_estimates_error(error_z):
    env = gym.make("PPS-Insert-v0")
    scenario = {**SCENARIO, "position_error": [0.0008, -0.0003, error_z]}
    obs, _ = env.reset(seed=0, options={"scenario": scenario})
    assert height_above_hole_estimate(obs) == pytest.approx(SCENARIO["start_height"] - error_z, abs=1e-6)
    env.close()


@pytest.mark.parametrize("kind", POLICIES)
def test_scripted_policies_insert_with_their_shape(kind):
    deltas, touched, info = _episode(kind)
    assert info["is_success"], info
    free, contact = deltas[~touched], deltas[touched]
    if kind == "stiff":
        assert np.allclose(deltas, math.radians(60), atol=1e-3)
    elif kind == "compliant":
        assert contact.max() < math.radians(3.1)
    elif kind == "switch":
        assert free.min() > math.radians(59) and contact[-1] < math.radians(3.1)
    else:  # early_switch: stiff at the start, compliant before the first touch
        assert deltas[0] > math.radians(59) and contact.max() < math.radians(3.1)


def test_policy_rejects_bad_arguments():
    env = gym.make("PPS-Insert-v0", control_mode="pose")
    with pytest.raises(ValueError, match="kind must be one of"):
        InsertScriptedPolicy("soft", env)
    with pytest.raises(ValueError, match="control_mode='actuator'"):
        InsertScriptedPolicy("stiff", env)
    env.close()
    env = gym.make("PPS-Insert-v0")
    for gain in (-1e-5, 2e-3, math.nan):
        with pytest.raises(ValueError, match=r"admittance must be in \[0, 0.001\]"):
            InsertScriptedPolicy("early_switch", env, admittance=gain)
    assert InsertScriptedPolicy("early_switch", env).admittance == 2e-4
    assert InsertScriptedPolicy("switch", env).admittance == 6e-5
    assert InsertScriptedPolicy("switch", env, admittance=1e-4).admittance == 1e-4
    with pytest.raises(ValueError, match=r"shapes\[1\] \(contact\) must be in \[0.0349066, 1.5708\]"):
        InsertScriptedPolicy("switch", env, shapes=(1.0, 0.0))
    custom = InsertScriptedPolicy("switch", env, shapes=(0.5, 0.1))
    assert (custom.positioning_shape, custom.contact_shape) == (0.5, 0.1)
    env.close()
    env = gym.make("PPS-Insert-v0", shape_action="target")
    with pytest.raises(ValueError, match="shape_action='rate'"):
        InsertScriptedPolicy("switch", env)
    env.close()
    assert OBS_LAYOUT["delta"].slice == slice(6, 7)

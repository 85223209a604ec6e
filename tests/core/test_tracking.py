import math

import numpy as np
import pytest

from pps_gym.core import (
    Design,
    InfeasiblePoseError,
    SingularStiffnessError,
    cartesian_compliance,
    complete_pose,
    inverse_position,
    jacobian,
    tool_point,
)
from pps_gym.core.tracking import PoseTracker

from .helpers import random_cases

KA, KC = 2e4, 1e5
TOOL = np.array([0.01, -0.005, -0.094])


def tracker_at(design, q):
    return PoseTracker(design, complete_pose(design, *q), KA, KC, TOOL)


def test_jacobian_tool_point_and_compliance_equal_the_batch_functions(rng):
    for design, q in random_cases(rng, 200):
        tr = tracker_at(design, q)
        pose = np.asarray(complete_pose(design, *q))
        np.testing.assert_allclose(tr.pose, pose, rtol=0, atol=1e-15)
        np.testing.assert_allclose(tr.inputs, inverse_position(design, *q), rtol=0, atol=1e-14)
        np.testing.assert_allclose(tr.jacobian(), jacobian(design, *q), rtol=1e-10, atol=1e-13)
        tip = tool_point(design, q, TOOL)
        np.testing.assert_allclose(tr.tool_point(), tip, rtol=0, atol=1e-14)
        c = cartesian_compliance(design, pose, KA, KC, tip)
        np.testing.assert_allclose(tr.tool_compliance(), c, rtol=1e-8, atol=1e-9 * np.abs(c).max())


def test_update_tracks_a_trajectory_with_changing_shape(rng):
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    q = np.array([0.3, 0.0, 0.0])
    tr = tracker_at(design, q)
    delta = design.delta
    for _ in range(200):
        q = q + rng.uniform(-1, 1, 3) * [8e-4, 4e-3, 4e-3]
        q[1:] = np.clip(q[1:], -0.15, 0.15)
        delta = float(np.clip(delta + rng.uniform(-0.08, 0.08), math.radians(2), math.pi / 2))
        shaped = design.with_shape(delta=delta)
        pose = tr.update(inverse_position(shaped, *q), delta, tol=1e-12)
        np.testing.assert_allclose(pose, complete_pose(shaped, *q), rtol=0, atol=1e-9)
        assert tr.delta == delta and tr.design.delta == delta


def test_update_continues_through_a_large_jump():
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    tr = tracker_at(design, [0.3, 0.0, 0.0])
    target = design.with_shape(delta=math.radians(3.0))
    q = np.array([0.31, 0.12, -0.15])
    pose = tr.update(inverse_position(target, *q), target.delta, tol=1e-12)
    np.testing.assert_allclose(pose, complete_pose(target, *q), rtol=0, atol=1e-9)


def test_pose_after_is_one_newton_step():
    design = Design.from_degrees(0.125, 0.125, 50.0, 60.0)
    q = np.array([0.3, 0.05, -0.02])
    tr = tracker_at(design, q)
    dl = np.array([1e-4, -2e-4, 5e-5])
    dq = np.linalg.solve(jacobian(design, *q), dl)
    np.testing.assert_allclose(tr.pose_after(dl), complete_pose(design, *(q + dq)), rtol=0, atol=1e-14)
    # first order: the input error is second order in the step (here about 1e-3 of it)
    miss = inverse_position(design, *tr.pose_after(dl)[2:5]) - (tr.inputs + dl)
    assert np.linalg.norm(miss) < 1e-2 * np.linalg.norm(dl)


def test_unreachable_inputs_raise_and_keep_the_tracked_pose():
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    tr = tracker_at(design, [0.3, 0.0, 0.0])
    before = tr.pose
    with pytest.raises(InfeasiblePoseError, match="no assembly reachable"):
        tr.update(tr.inputs + np.array([0.2, -0.2, 0.0]), tol=1e-12)
    np.testing.assert_array_equal(tr.pose, before)
    assert tr.delta == design.delta


def test_singular_stiffness_and_bad_input_are_named():
    flat = Design.from_degrees(0.125, 0.125, 60.0, 0.0)  # gamma = 0: free translation along z
    with pytest.raises(SingularStiffnessError):
        tracker_at(flat, [0.3, 0.0, 0.0]).tool_compliance()
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    tr = tracker_at(design, [0.3, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"delta must be in \(0, 1.5708\]"):
        tr.set_shape(0.0)
    with pytest.raises(ValueError, match="l must be finite"):
        tr.update([np.nan, 0.2, 0.2])
    with pytest.raises(ValueError, match="k_actuator and k_constraint"):
        PoseTracker(design, complete_pose(design, 0.3, 0.0, 0.0), -1.0, KC, TOOL)
    with pytest.raises(ValueError, match="tool must be a finite point"):
        PoseTracker(design, complete_pose(design, 0.3, 0.0, 0.0), KA, KC, [0.0, np.inf, 0.0])

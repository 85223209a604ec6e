import numpy as np
import pytest

from pps_gym.core import (
    Design,
    SingularStiffnessError,
    cartesian_compliance,
    complete_pose,
    compliance_centre,
    jacobian,
    pose_delta0,
    stiffness_matrix,
    twist_jacobian,
)
from pps_gym.core.rotations import euler_zyx


def test_rigid_constraints_reduce_to_jt_kp_j(rng):
    """C(k_c) -> T (J^T K_p J)^-1 T^T with an error falling like 1/k_c."""
    for _ in range(30):
        design = Design(0.125, rng.uniform(0.11, 0.14), rng.uniform(0.2, np.pi / 2), rng.uniform(0.3, np.pi / 2))
        q = np.array([0.3, *rng.uniform(-0.03, 0.03, 2)])
        pose = complete_pose(design, *q)
        kp = rng.uniform(1e4, 5e4, 3)
        jac, t = jacobian(design, *q), twist_jacobian(design, *q)
        reduced = t @ np.linalg.inv(jac.T @ np.diag(kp) @ jac) @ t.T
        err = [
            np.abs(cartesian_compliance(design, pose, kp, kc) - reduced).max() / np.abs(reduced).max()
            for kc in (1e8, 1e9, 1e11)
        ]
        assert err[0] / err[1] == pytest.approx(10.0, rel=0.05)
        assert err[2] < 1e-5


def test_compliance_at_a_point_is_the_rigid_body_transform(rng):
    design = Design.from_degrees(0.125, 0.125, 30, 60)
    pose = complete_pose(design, 0.3, 0.01, -0.02)
    point = pose[:3] + np.array([0.01, -0.02, -0.1])
    c_point = cartesian_compliance(design, pose, 2e4, 1e5, point=point)
    c_origin = cartesian_compliance(design, pose, 2e4, 1e5, point=np.zeros(3))
    for _ in range(10):
        force = rng.normal(size=3)
        twist = c_origin @ np.r_[force, np.cross(point, force)]
        disp = twist[:3] + np.cross(twist[3:], point)
        np.testing.assert_allclose(c_point @ np.r_[force, 0, 0, 0], np.r_[disp, twist[3:]], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(c_point, c_point.T, rtol=1e-9, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(c_point) > 0)


def test_lateral_compliance_grows_like_inverse_sin_squared():
    """At gamma = 90 deg the lateral x compliance tends to 1 / (k_c sin^2 delta) times a constant."""
    kc = 1e5
    vals = []
    for deg in (4.0, 2.0, 1.0, 0.5):
        d = Design.from_degrees(0.125, 0.125, deg, 90)
        c = cartesian_compliance(d, complete_pose(d, 0.3, 0.0, 0.0), 2e4, kc)
        vals.append(c[0, 0] * np.sin(d.delta) ** 2 * kc)
    np.testing.assert_allclose(vals, vals[-1], rtol=2e-3)
    stiff = Design.from_degrees(0.125, 0.125, 60, 90)
    c60 = cartesian_compliance(stiff, complete_pose(stiff, 0.3, 0.0, 0.0), 2e4, kc)[0, 0]
    assert vals[-1] / np.sin(np.radians(0.5)) ** 2 / kc > 1000 * c60


def test_singular_shape_raises_and_stiffness_has_a_null_twist():
    design = Design(0.125, 0.125, 0.0, 1.0)
    pose = pose_delta0(design, 0.0, 0.3, 0.0)
    with pytest.raises(SingularStiffnessError, match="singular"):
        cartesian_compliance(design, pose, 2e4, 1e5)
    assert np.linalg.matrix_rank(stiffness_matrix(design, pose, 2e4, 1e5)) == 5


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"k_actuator": 0.0}, "k_actuator"),
        ({"k_constraint": -1}, "k_constraint"),
        ({"k_constraint": np.inf}, "k_constraint"),
        ({"k_actuator": [1, 2]}, "k_actuator"),
    ],
)
def test_bad_springs_are_rejected(kwargs, name):
    design = Design.from_degrees(0.125, 0.125, 60, 90)
    args = {"k_actuator": 2e4, "k_constraint": 1e5, **kwargs}
    with pytest.raises(ValueError, match=name):
        cartesian_compliance(design, complete_pose(design, 0.3, 0, 0), **args)


def test_batched_compliance_equals_loop(rng):
    design = Design.from_degrees(0.125, 0.125, 45, 70)
    poses = complete_pose(design, 0.3, rng.uniform(-0.03, 0.03, 4), rng.uniform(-0.03, 0.03, 4))
    batch = cartesian_compliance(design, poses, 2e4, 1e5)
    for i in range(4):
        np.testing.assert_allclose(batch[i], cartesian_compliance(design, poses[i], 2e4, 1e5), rtol=1e-12)


@pytest.mark.parametrize(("gamma", "delta", "psi"), [(60.0, 3.0, 0.0), (45.0, 10.0, 0.01), (30.0, 60.0, -0.02)])
def test_the_compliance_centre_is_the_least_compliant_point_of_the_mp_axis(gamma, delta, psi):
    design = Design.from_degrees(0.125, 0.125, delta, gamma)
    pose = complete_pose(design, 0.3, psi, 0.0)
    centre = compliance_centre(design, pose, 2e4, 1e5)
    axis = euler_zyx(*pose[3:])[:, 2]
    depths = np.linspace(centre - 0.05, centre + 0.05, 201)
    c = cartesian_compliance(design, np.broadcast_to(pose, (201, 6)), 2e4, 1e5, pose[:3] - depths[:, None] * axis)
    assert depths[np.argmin(c[:, 0, 0])] == pytest.approx(centre, abs=6e-4)  # the grid's step is 0.5 mm


def test_the_compliance_centre_tends_to_g_near_the_singular_shape():
    for gamma in (30.0, 60.0):
        design = Design.from_degrees(0.125, 0.125, 0.2, gamma)
        g = np.sqrt(3) / 4 * 0.125 * np.tan(np.radians(gamma))
        assert compliance_centre(design, complete_pose(design, 0.3, 0.0, 0.0), 2e4, 1e5) == pytest.approx(g, rel=2e-3)
    with pytest.raises(ValueError, match="direction must be 0"):
        compliance_centre(design, complete_pose(design, 0.3, 0.0, 0.0), 2e4, 1e5, direction=2)

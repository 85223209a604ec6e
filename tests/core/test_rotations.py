import numpy as np
from scipy.spatial.transform import Rotation

from pps_gym.core.linalg3 import inv3, sym3_eigvalsh
from pps_gym.core.rotations import (
    euler_from_matrix,
    euler_rate_matrix,
    euler_zyx,
    rot_x,
    rot_y,
    rot_z,
    skew,
    small_rotation,
)


def test_euler_is_the_product_and_inverts(rng):
    ang = rng.uniform(-1.2, 1.2, size=(50, 3))
    r = euler_zyx(ang[:, 0], ang[:, 1], ang[:, 2])
    ref = rot_z(ang[:, 2]) @ rot_y(ang[:, 1]) @ rot_x(ang[:, 0])
    np.testing.assert_allclose(r, ref, atol=1e-15)
    np.testing.assert_allclose(np.swapaxes(r, -1, -2) @ r, np.broadcast_to(np.eye(3), r.shape), atol=1e-14)
    np.testing.assert_allclose(euler_from_matrix(r), ang, atol=1e-12)


def test_euler_rate_matrix_matches_finite_difference(rng):
    h = 1e-6
    for _ in range(20):
        ang, rate = rng.uniform(-1, 1, 3), rng.normal(size=3)
        rdot = (euler_zyx(*(ang + h * rate)) - euler_zyx(*(ang - h * rate))) / (2 * h)
        w_skew = rdot @ euler_zyx(*ang).T
        np.testing.assert_allclose(w_skew, skew(euler_rate_matrix(*ang) @ rate), atol=1e-8)


def test_closed_form_3x3_linear_algebra(rng):
    m = rng.normal(size=(500, 3, 3))
    inv, det = inv3(m)
    np.testing.assert_allclose(inv, np.linalg.inv(m), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(det, np.linalg.det(m), rtol=1e-10, atol=1e-12)
    s = m @ np.swapaxes(m, -1, -2)
    np.testing.assert_allclose(sym3_eigvalsh(s), np.linalg.eigvalsh(s), rtol=1e-9, atol=1e-12)
    diag = np.zeros((2, 3, 3))
    diag[0] = np.diag([3.0, 1.0, 2.0])  # already diagonal, and a zero matrix
    np.testing.assert_allclose(sym3_eigvalsh(diag), [[1, 2, 3], [0, 0, 0]], atol=1e-15)


def test_small_rotation_is_the_angle_vector_of_a_small_turn(rng):
    r0 = Rotation.random(random_state=1).as_matrix()
    angle = 1e-4 * rng.normal(size=3)
    r1 = Rotation.from_rotvec(angle).as_matrix() @ r0  # turned by `angle` in the world frame
    assert np.allclose(small_rotation(r1, r0), angle, rtol=1e-6, atol=1e-12)
    assert np.allclose(small_rotation(r0, r0), 0.0)

import numpy as np
import pytest

from pps_gym.core import (
    Design,
    complete_pose,
    free_twists,
    limb_points,
    pose_delta0,
    screw_axis,
    wrench_matrix,
    wrench_rank,
)


def paper_q(design, pose):
    """Eq. (60) as printed (its row order n_1, f_1, n_2, f_2, n_3, f_3; n_i of opposite sign)."""
    (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = limb_points(design, pose)
    sd, cd, sg, cg = np.sin(design.delta), np.cos(design.delta), np.sin(design.gamma), np.cos(design.gamma)
    return np.array(
        [
            [0, 1, 0, -z1, 0, x1],
            [-cg, 0, sg, y1 * sg, -z1 * cg - x1 * sg, y1 * cg],
            [-sd, -cd, 0, z2 * cd, -z2 * sd, y2 * sd - x2 * cd],
            [cd * cg, -cg * sd, sg, y2 * sg + z2 * cg * sd, z2 * cd * cg - x2 * sg, -cg * (y2 * cd + x2 * sd)],
            [sd, -cd, 0, z3 * cd, z3 * sd, -x3 * cd - y3 * sd],
            [cd * cg, cg * sd, sg, y3 * sg - z3 * cg * sd, z3 * cd * cg - x3 * sg, -cg * (y3 * cd - x3 * sd)],
        ]
    )


def test_wrench_matrix_matches_eq_60(rng):
    for _ in range(50):
        design = Design(0.125, 0.125, rng.uniform(0.05, np.pi / 2), rng.uniform(0.05, np.pi / 2))
        pose = complete_pose(design, 0.3, *rng.uniform(-0.05, 0.05, 2))
        w = wrench_matrix(design, pose)
        q = paper_q(design, pose)
        np.testing.assert_allclose(w[[1, 0, 3, 2, 5, 4]] * [[-1], [1], [-1], [1], [-1], [1]], q, atol=1e-14)


def test_rank_six_at_ordinary_shapes(rng):
    for _ in range(50):
        design = Design(0.125, 0.125, rng.uniform(0.05, np.pi / 2), rng.uniform(0.05, np.pi / 2))
        pose = complete_pose(design, 0.3, *rng.uniform(-0.05, 0.05, 2))
        assert wrench_rank(design, pose) == 6
        assert free_twists(design, pose).shape == (0, 6)


@pytest.mark.parametrize("gamma_deg", [20.0, 45.0, 60.0, 80.0])
def test_delta_zero_rotation_about_g_eqs_62_63(rng, gamma_deg):
    g = np.radians(gamma_deg)
    design = Design(0.125, 0.125, 0.0, g)
    for _ in range(10):
        pose = pose_delta0(design, rng.uniform(-0.01, 0.01), rng.uniform(0.2, 0.4), rng.uniform(-0.05, 0.05))
        assert wrench_rank(design, pose) == 5
        (twist,) = free_twists(design, pose)
        axis = screw_axis(twist)
        np.testing.assert_allclose(np.abs(axis.direction), [0, 1, 0], atol=1e-12)
        assert axis.pitch == pytest.approx(0.0, abs=1e-12)
        (x1, _, z1), (x2, _, z2), _ = limb_points(design, pose)
        r_g = [(z1 - z2) / 2 / np.tan(g) + (x1 + x2) / 2, 0.0, (x1 - x2) / 2 * np.tan(g) + (z1 + z2) / 2]
        np.testing.assert_allclose(axis.point, r_g, atol=1e-12)
        # eq. (62): (w; v) = (0, 1, 0; r_G x j)
        w = twist[3:] / twist[4]
        np.testing.assert_allclose(np.r_[w, twist[:3] / twist[4]], np.r_[0, 1, 0, np.cross(r_g, [0, 1, 0])], atol=1e-12)


def test_g_lies_below_the_mp_centre_by_sqrt3_over_4_a_tan_gamma():
    a, g = 0.125, np.radians(70)
    design = Design(a, a, 0.0, g)
    pose = pose_delta0(design, 0.0, 0.3, 0.0)
    axis = screw_axis(free_twists(design, pose)[0])
    assert axis.point[2] == pytest.approx(0.3 - np.sqrt(3) / 4 * a * np.tan(g), abs=1e-12)


def test_delta_zero_vertical_actuators_translate_along_x():
    design = Design(0.125, 0.125, 0.0, np.pi / 2)
    (twist,) = free_twists(design, pose_delta0(design, 0.0, 0.3, 0.01))
    np.testing.assert_allclose(twist, [1, 0, 0, 0, 0, 0], atol=1e-12)
    assert screw_axis(twist).point is None


def test_gamma_zero_translates_along_z_eq_65(rng):
    for delta in (0.3, np.pi / 3, np.pi / 2):
        design = Design(0.125, 0.125, delta, 0.0)
        pose = complete_pose(design, 0.3, *rng.uniform(-0.03, 0.03, 2))
        assert wrench_rank(design, pose) == 5
        np.testing.assert_allclose(free_twists(design, pose), [[0, 0, 1, 0, 0, 0]], atol=1e-12)


def test_pose_validation():
    design = Design(0.125, 0.125, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"pose must have shape \(\.\.\., 6\)"):
        wrench_matrix(design, [0, 0, 0.3])
    with pytest.raises(ValueError, match="pose must be finite"):
        wrench_matrix(design, [0, 0, np.nan, 0, 0, 0])

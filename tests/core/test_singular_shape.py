import numpy as np
import pytest

from pps_gym.core import (
    Design,
    InfeasiblePoseError,
    inverse_position_delta0,
    jacobian_delta0,
    local_indices,
    pose_delta0,
)

SQ3 = np.sqrt(3.0)


def test_inverse_position_matches_eqs_41_to_43(rng):
    for _ in range(100):
        a = rng.uniform(0.05, 0.3)
        g = rng.uniform(0, np.pi / 2)
        design = Design(a, a, 0.0, g)
        x, z, th = rng.uniform(-0.02, 0.02), rng.uniform(0.1, 0.5), rng.uniform(-0.2, 0.2)
        l = inverse_position_delta0(design, x, z, th)
        sg, cg, b = np.sin(g), np.cos(g), a
        l1 = (z + SQ3 / 3 * a * np.sin(th)) * sg - (x - SQ3 / 3 * a * np.cos(th) + SQ3 / 3 * b) * cg
        l2 = (z - SQ3 / 6 * a * np.sin(th)) * sg + (x + SQ3 / 6 * a * np.cos(th) - SQ3 / 6 * b) * cg
        np.testing.assert_allclose(l, [l1, l2, l2], atol=1e-14)


def test_jacobian_matches_eq_47_and_differences(rng):
    h = 1e-6
    for _ in range(100):
        a = rng.uniform(0.05, 0.3)
        g = rng.uniform(0, np.pi / 2)
        design = Design(a, a, 0.0, g)
        q = np.array([rng.uniform(-0.02, 0.02), rng.uniform(0.1, 0.5), rng.uniform(-0.2, 0.2)])
        jac = jacobian_delta0(design, *q)
        sg, cg, st, ct = np.sin(g), np.cos(g), np.sin(q[2]), np.cos(q[2])
        j3 = np.array(
            [
                [-cg, sg, SQ3 / 3 * a * (sg * ct - cg * st)],
                [cg, sg, -SQ3 / 6 * a * (sg * ct + cg * st)],
                [cg, sg, -SQ3 / 6 * a * (sg * ct + cg * st)],
            ]
        )
        np.testing.assert_allclose(jac, j3, atol=1e-14)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            fd = (inverse_position_delta0(design, *(q + e)) - inverse_position_delta0(design, *(q - e))) / (2 * h)
            np.testing.assert_allclose(jac[:, k], fd, atol=1e-8)
        lci, p_min, s_max = local_indices(jac, rotational_columns=(2,))
        assert lci == 0.0 and p_min == 0.0 and np.isinf(s_max)


@pytest.mark.parametrize("b", [0.10, 0.15])
def test_unequal_platforms_cannot_reach_delta_zero(b):
    with pytest.raises(InfeasiblePoseError, match="a == b"):
        pose_delta0(Design(0.125, b, 0.0, 1.0), 0.0, 0.3, 0.0)


def test_delta0_api_rejects_other_shapes_and_bad_input():
    with pytest.raises(ValueError, match=r"design\.delta must be 0"):
        pose_delta0(Design(0.125, 0.125, 0.1, 1.0), 0.0, 0.3, 0.0)
    with pytest.raises(ValueError, match="theta must be in"):
        pose_delta0(Design(0.125, 0.125, 0.0, 1.0), 0.0, 0.3, 2.0)
    pose, ok = pose_delta0(
        Design(0.125, 0.125, 0.0, np.pi / 2, passive_stroke=0.05), [0.0, 0.2], 0.3, 0.0, return_mask=True
    )
    assert ok.tolist() == [True, False] and np.isnan(pose[1]).all()
    np.testing.assert_array_equal(pose[0], [0.0, 0.0, 0.3, 0.0, 0.0, 0.0])

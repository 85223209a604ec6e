import numpy as np
import pytest

from pps_gym.core import (
    Design,
    InfeasiblePoseError,
    complete_pose,
    forward_position,
    inverse_position,
    jacobian,
    joint_coordinates,
    limb_axes,
    limb_points,
    passive_displacement,
    tool_inverse,
    tool_point,
    triangle_points,
    twist_jacobian,
)

from .helpers import random_cases

SQ3 = np.sqrt(3.0)


def paper_parasitic(design, psi, theta):
    """Eqs. (20)-(24) as printed (delta in (0, 90) deg)."""
    a, b, td = design.a, design.b, np.tan(design.delta)
    m = np.cos(psi) * td + SQ3 * np.cos(theta)
    n = np.sin(psi) * np.sin(theta) * td
    phi = np.arctan(n / m)
    cf, sf = np.cos(phi), np.sin(phi)
    x = (
        SQ3
        / (6 * td)
        * (
            b * td
            - SQ3 * b
            + SQ3 * a * cf * np.cos(psi)
            - a * cf * np.cos(theta) * td
            + SQ3 * a * sf * np.sin(psi) * np.sin(theta)
        )
    )
    y = SQ3 / 3 * a * np.cos(theta) * sf
    return x, y, phi


def test_complete_pose_matches_eqs_20_to_24(rng):
    for design, q in random_cases(rng, 200):
        if design.delta == np.pi / 2:
            continue
        pose = complete_pose(design, *q)
        np.testing.assert_allclose(pose[[0, 1, 5]], paper_parasitic(design, q[1], q[2]), rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(pose[2:5], q)


def test_complete_pose_at_exactly_90_deg_matches_eqs_25_to_27(rng):
    for design, q in random_cases(rng, 200):
        design = design.with_shape(delta=np.pi / 2)
        pose = complete_pose(design, *q)
        phi = np.arctan(np.sin(q[2]) * np.tan(q[1]))
        x = SQ3 / 6 * (design.b - design.a * np.cos(phi) * np.cos(q[2]))
        y = SQ3 / 3 * design.a * np.cos(q[2]) * np.sin(phi)
        np.testing.assert_allclose(pose[[0, 1, 5]], [x, y, phi], rtol=1e-12, atol=1e-15)
        assert np.all(np.isfinite(jacobian(design, *q)))


def test_limb_plane_constraints_hold(rng):
    for design, q in random_cases(rng, 100):
        pose = complete_pose(design, *q)
        off = limb_points(design, pose) - triangle_points(design.b)
        _, g, n = limb_axes(design.delta, design.gamma)
        np.testing.assert_allclose(np.einsum("ij,ij->i", off, n), 0.0, atol=1e-14)
        # a_i = b_i + l_i f_i + d_i g_i, eq. (34)
        l, d = inverse_position(design, *q), passive_displacement(design, *q)
        f = limb_axes(design.delta, design.gamma)[0]
        np.testing.assert_allclose(
            triangle_points(design.b) + l[:, None] * f + d[:, None] * g, off + triangle_points(design.b), atol=1e-14
        )


def test_inverse_position_closed_forms(rng):
    """Eq. (35) and (38) hold as printed; (36)-(37) and (39)-(40) only corrected (docs/reproduction.md)."""
    for design, q in random_cases(rng, 200):
        a_pts = limb_points(design, complete_pose(design, *q))
        (x1, _, z1), (x2, y2, z2), (x3, y3, z3) = a_pts
        sg, cg, cd = np.sin(design.gamma), np.cos(design.gamma), np.cos(design.delta)
        b = design.b
        l = inverse_position(design, *q)
        assert l[0] == pytest.approx(z1 * sg - x1 * cg - SQ3 / 3 * b * cg, abs=1e-13)  # (35), (38)
        if design.delta == np.pi / 2:
            # (39)-(40) with b/2 in place of the printed sqrt(3)/2 b
            assert l[1] == pytest.approx(z2 * sg - y2 * cg - 0.5 * b * cg, abs=1e-13)
            assert l[2] == pytest.approx(z3 * sg + y3 * cg - 0.5 * b * cg, abs=1e-13)
            printed = z2 * sg - y2 * cg - SQ3 / 2 * b * cg
            assert printed - l[1] == pytest.approx(-(SQ3 - 1) / 2 * b * cg, abs=1e-13)
        else:
            # corrected (36)-(37): l = z sin(gamma) + (x - sqrt(3)/6 b) cos(gamma) / cos(delta)
            assert l[1] == pytest.approx(z2 * sg + (x2 - SQ3 / 6 * b) * cg / cd, abs=1e-12)
            assert l[2] == pytest.approx(z3 * sg + (x3 - SQ3 / 6 * b) * cg / cd, abs=1e-12)


def test_printed_eq_36_differs_from_the_general_form():
    design = Design.from_degrees(0.125, 0.125, 60, 90)
    (_, _, _), (x2, _, z2), _ = limb_points(design, complete_pose(design, 0.3, 0.0, 0.0))
    printed = z2 * np.sin(design.gamma) * np.cos(design.delta) + x2 * np.cos(design.gamma)
    assert inverse_position(design, 0.3, 0.0, 0.0)[1] == pytest.approx(0.3)
    assert printed == pytest.approx(0.15)  # the stray cos(delta) halves l_2 at the star shape


def test_jacobian_matches_central_differences_at_1000_cases(rng):
    h = 1e-6
    worst = 0.0
    for design, q in random_cases(rng, 1000):
        jac = jacobian(design, *q)
        fd = np.empty((3, 3))
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            fd[:, k] = (inverse_position(design, *(q + e)) - inverse_position(design, *(q - e))) / (2 * h)
        worst = max(worst, np.linalg.norm(jac - fd) / np.linalg.norm(jac))
    assert worst < 1e-6


def test_twist_jacobian_matches_pose_differences(rng):
    h = 1e-6
    for design, q in random_cases(rng, 50):
        t = twist_jacobian(design, *q)
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            dpose = (complete_pose(design, *(q + e)) - complete_pose(design, *(q - e))) / (2 * h)
            np.testing.assert_allclose(t[:3, k], dpose[:3], atol=1e-7)


def test_forward_position_round_trip(rng):
    """Without a guess (the level start) for gamma >= 30 deg; from a nearby guess (tracking) everywhere."""
    worst_pos, worst_ang, n_free = 0.0, 0.0, 0
    for design, q in random_cases(rng, 1000):
        pose = complete_pose(design, *q)
        l = inverse_position(design, *q)
        got = [forward_position(design, l, guess=q + rng.normal(0.0, 1e-3, 3))]
        if design.gamma >= np.radians(30):
            got.append(forward_position(design, l))
            n_free += 1
        for g in got:
            worst_pos = max(worst_pos, np.max(np.abs(g[:3] - pose[:3])))
            worst_ang = max(worst_ang, np.max(np.abs(g[3:] - pose[3:])))
    assert n_free > 500
    assert worst_pos < 1e-9
    assert worst_ang < 1e-8


def test_forward_position_picks_the_assembly_of_the_guess():
    design = Design.from_degrees(0.125, 0.125, 60, 90)
    l = inverse_position(design, 0.3, 0.02, -0.01)
    np.testing.assert_allclose(forward_position(design, l, guess=[0.3, 0.0, 0.0])[2:5], [0.3, 0.02, -0.01], atol=1e-12)
    with pytest.raises(ValueError, match="guess must have shape"):
        forward_position(design, l, guess=[0.3, 0.0])


def test_forward_position_errors():
    design = Design.from_degrees(0.125, 0.125, 60, 90)
    with pytest.raises(ValueError, match=r"l must have shape \(3,\)"):
        forward_position(design, [0.3, 0.3])
    with pytest.raises(ValueError, match="l must be finite"):
        forward_position(design, [0.3, np.nan, 0.3])
    with pytest.raises(InfeasiblePoseError, match="singular shape"):
        forward_position(design.with_shape(delta=0.0), [0.3, 0.3, 0.3])
    with pytest.raises(InfeasiblePoseError):
        forward_position(design, [0.3, 0.3, 5.0])  # tilt far beyond any assembly


def test_batch_equals_loop_of_scalars(rng):
    design = Design.from_degrees(0.13, 0.12, 40, 70)
    z = rng.uniform(0.2, 0.4, (4, 5))
    psi = rng.uniform(-0.1, 0.1, (4, 5))
    theta = rng.uniform(-0.1, 0.1, (4, 5))
    for fn in (complete_pose, inverse_position, passive_displacement, jacobian, twist_jacobian):
        batch = fn(design, z, psi, theta)
        for idx in np.ndindex(z.shape):
            np.testing.assert_allclose(batch[idx], fn(design, z[idx], psi[idx], theta[idx]), rtol=1e-12, atol=1e-15)


def test_infeasible_scalar_raises_and_batch_gives_nan_and_mask():
    design = Design.from_degrees(0.10, 0.125, 0.5, 90)  # a < b: delta -> 0 is out of reach
    with pytest.raises(InfeasiblePoseError, match="passive_stroke"):
        complete_pose(design, 0.3, 0.0, 0.0)
    with pytest.raises(InfeasiblePoseError, match="passive_stroke"):
        jacobian(design, 0.3, 0.0, 0.0)
    designs_ok = Design.from_degrees(0.10, 0.125, 30, 90)
    assert np.all(np.isfinite(complete_pose(designs_ok, 0.3, 0.0, 0.0)))
    big = Design.from_degrees(0.10, 0.125, 0.5, 90, passive_stroke=np.inf)
    pose, ok = complete_pose(big, [0.3, 0.3], [0.0, 0.01], [0.0, 0.0], return_mask=True)
    assert ok.all() and abs(pose[0, 0]) > 1.0  # the 1/sin(delta) runaway, when the stroke is unbounded
    stroke = Design.from_degrees(0.125, 0.125, 1.0, 90, passive_stroke=0.01)
    pose, ok = complete_pose(stroke, 0.3, [0.0, 0.1, 0.3], 0.0, return_mask=True)
    assert ok.tolist() == [True, False, False]
    assert np.all(np.isnan(pose[1:])) and np.all(np.isfinite(pose[0]))
    l, ok2 = inverse_position(stroke, 0.3, [0.0, 0.1, 0.3], 0.0, return_mask=True)
    assert ok2.tolist() == ok.tolist() and np.isnan(l[1:]).all()
    assert np.isnan(complete_pose(stroke, 0.3, [0.0, 0.3], 0.0)[1]).all()


def test_delta_zero_is_not_a_coordinate_chart():
    with pytest.raises(InfeasiblePoseError, match="singular_shape"):
        complete_pose(Design(0.125, 0.125, 0.0, 1.0), 0.3, 0.0, 0.0)


@pytest.mark.parametrize(("name", "args"), [("z", (np.nan, 0, 0)), ("psi", (0.3, 2.0, 0)), ("theta", (0.3, 0, np.inf))])
def test_bad_coordinates_name_the_parameter(name, args):
    with pytest.raises(ValueError, match=f"^{name} must be"):
        complete_pose(Design(0.125, 0.125, 1.0, 1.0), *args)


def test_tool_inverse_places_a_tip_by_tilting(rng):
    design = Design.from_degrees(0.125, 0.125, 60, 60)
    tool = np.array([0.0, 0.0, -0.094])
    for _ in range(20):
        target = np.array([*rng.uniform(-0.005, 0.005, 2), rng.uniform(0.18, 0.22)])
        q = tool_inverse(design, tool, target)
        np.testing.assert_allclose(tool_point(design, q, tool), target, atol=1e-9)
        assert abs(q[2]) > 0 or abs(target[0]) < 1e-4  # lateral x needs a tilt about y
    with pytest.raises(ValueError, match=r"target must have shape \(3,\)"):
        tool_inverse(design, tool, [0.0, 0.0])


def test_tool_inverse_out_of_reach_is_infeasible():
    """A tip target far to the side asks for a tilt past pi/2: InfeasiblePoseError, not a coordinate error."""
    design = Design.from_degrees(0.125, 0.125, 60, 60)
    with pytest.raises(InfeasiblePoseError, match="no pose puts the tool point"):
        tool_inverse(design, [0.0, 0.0, -0.094], [0.3, 0.0, 0.2])


def test_joint_coordinates_of_a_pose_are_its_inputs_and_passive_displacements():
    design = Design.from_degrees(0.125, 0.125, 60, 60)
    z, psi, theta = np.array([0.3, 0.28]), np.array([0.01, -0.05]), np.array([-0.02, 0.04])
    l, d = joint_coordinates(design, complete_pose(design, z, psi, theta))
    assert l.shape == d.shape == (2, 3)
    assert np.allclose(l, inverse_position(design, z, psi, theta), atol=1e-14)
    assert np.allclose(d, passive_displacement(design, z, psi, theta), atol=1e-14)

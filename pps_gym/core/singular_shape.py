"""The singular shape delta = 0 in the paper's coordinates (x, z, theta), eqs. (41)-(43) and (47).

At delta = 0 the planes of limbs 2 and 3 are parallel (y = -b/2 and y = +b/2), y = psi = phi = 0,
and the independent coordinates become (x, z, theta). The shape is assemblable only when a == b
(limbs 2 and 3 hold A2 and A3 in planes b apart, while the level MP holds them a apart): with a < b it
cannot be reached, with a > b the MP would have to tilt.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import check_finite
from .design import Design, InfeasiblePoseError
from .geometry import limb_axes, triangle_points
from .kinematics import _finish, actuator_jacobian_from, limb_points, pose_feasibility

__all__ = ["pose_delta0", "inverse_position_delta0", "jacobian_delta0", "delta0_joint_rates"]

Array = NDArray[np.float64]


def _check_design(design: Design) -> None:
    if design.delta != 0.0:
        raise ValueError(f"design.delta must be 0 for the delta = 0 coordinates, got {design.delta!r} rad")
    if not math.isclose(design.a, design.b, rel_tol=1e-9):
        raise InfeasiblePoseError(
            f"delta = 0 is assemblable with psi = phi = 0 only when a == b (got a={design.a:g} m, "
            f"b={design.b:g} m): limbs 2 and 3 hold A2, A3 on the planes y = -b/2 and y = +b/2"
        )


def _coords(x: ArrayLike, z: ArrayLike, theta: ArrayLike) -> tuple[Array, Array, Array]:
    for name, v in (("x", x), ("z", z), ("theta", theta)):
        check_finite(name, v)
    x, z, theta = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, z, theta)))
    if np.any(np.abs(theta) >= np.pi / 2):
        raise ValueError(f"theta must be in (-pi/2, pi/2) rad, got {theta!r}")
    return x, z, theta


def _pose(x: Array, z: Array, theta: Array) -> Array:
    zero = np.zeros_like(x)
    return np.stack([x, zero, z, zero, theta, zero], axis=-1)


def pose_delta0(
    design: Design, x: ArrayLike, z: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Full pose [x, 0, z, 0, theta, 0] (..., 6) at delta = 0, after the assembly checks."""
    _check_design(design)
    x, z, theta = _coords(x, z, theta)
    pose = _pose(x, z, theta)
    ok, reasons = pose_feasibility(design, pose)
    return _finish(pose, ok, reasons, return_mask)


def inverse_position_delta0(
    design: Design, x: ArrayLike, z: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Actuator inputs l_i (..., 3) in metres at delta = 0 (general form; equals eqs. 41-43)."""
    _check_design(design)
    x, z, theta = _coords(x, z, theta)
    pose = _pose(x, z, theta)
    ok, reasons = pose_feasibility(design, pose)
    f = limb_axes(0.0, design.gamma)[0]
    values = np.einsum("...ij,ij->...i", limb_points(design, pose) - triangle_points(design.b), f)
    return _finish(values, ok, reasons, return_mask)


def delta0_joint_rates(a: ArrayLike, theta: ArrayLike) -> Array:
    """d a_i / d(x, z, theta) at delta = 0, (..., 3, 3, 3) with axes (limb, xyz, q).

    x and z translate the MP; theta rotates it about Y (omega = e_y), so d a_i/d theta = e_y x r_i.
    """
    a, theta = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(theta, dtype=float))
    c, s = np.cos(theta), np.sin(theta)
    u = triangle_points(a)[..., 0]  # x offsets of a'_i (y offsets do not move under Ry)
    # r_i = Ry(theta) a'_i has x = u c, z = -u s; e_y x r = (r_z, 0, -r_x)
    zero = np.zeros(u.shape)
    one = np.ones(u.shape)
    rx, rz = u * c[..., None], -u * s[..., None]
    dx = np.stack([one, zero, zero], axis=-1)
    dz = np.stack([zero, zero, one], axis=-1)
    dth = np.stack([rz, zero, -rx], axis=-1)
    return np.stack([dx, dz, dth], axis=-1)


def jacobian_delta0(design: Design, x: ArrayLike, z: ArrayLike, theta: ArrayLike) -> Array:
    """J3 = dl / d(x, z, theta) (..., 3, 3) at delta = 0, eq. (47); rows 2 and 3 are equal (singular).

    Column 2 is in m/rad. Raises like :func:`pose_delta0` for infeasible designs or poses.
    """
    pose = np.asarray(pose_delta0(design, x, z, theta))
    f = limb_axes(0.0, design.gamma)[0]
    return actuator_jacobian_from(delta0_joint_rates(design.a, pose[..., 4]), f)

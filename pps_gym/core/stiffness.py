"""6x6 Cartesian stiffness and compliance with actuator and constraint springs.

The paper's 3x3 J^T K_p J sees only the actuated directions; near the shape singularities what changes
is in the constraint directions (the limb-plane forces along n_i, eqs. 53-58), so the compliance needs
both springs.

K = sum_i k_a,i w_f,i w_f,i^T + k_c,i w_n,i w_n,i^T, with w the unit wrench lines of
:func:`pps_gym.core.wrench_matrix`. K maps a small twist displacement (dp of the body point
at the origin; dtheta) to the wrench (F; M about the origin) that holds it. With k_c -> inf it
reduces to the paper's J^T K_p J on the actuated subspace (eq. 10).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .design import Design, InfeasiblePoseError
from .rotations import euler_zyx, skew
from .screws import wrench_matrix

__all__ = [
    "stiffness_matrix",
    "cartesian_compliance",
    "compliance_centre",
    "wrench_transform",
    "SingularStiffnessError",
]

Array = NDArray[np.float64]


class SingularStiffnessError(InfeasiblePoseError):
    """The stiffness matrix is singular: the pose has a free twist and unbounded compliance."""


def _springs(name: str, k: ArrayLike) -> Array:
    arr = np.asarray(k, dtype=float)
    if arr.shape not in ((), (3,)) or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be a positive finite stiffness in N/m (scalar or one per limb), got {k!r}")
    return np.broadcast_to(arr, (3,))


def stiffness_matrix(design: Design, pose: ArrayLike, k_actuator: ArrayLike, k_constraint: ArrayLike) -> Array:
    """Stiffness K (..., 6, 6) about the world origin; springs in N/m, scalar or one per limb."""
    ka, kc = _springs("k_actuator", k_actuator), _springs("k_constraint", k_constraint)
    w = wrench_matrix(design, pose)
    k = np.stack([ka, kc], axis=-1).reshape(6)
    return np.einsum("...ki,k,...kj->...ij", w, k, w)


def wrench_transform(point: ArrayLike) -> Array:
    """X (..., 6, 6) with (F; M_origin) = X @ (F; M_point); its transpose maps twists at the
    origin to twists at ``point`` (dp_point = dp_origin + dtheta x point)."""
    p = np.asarray(point, dtype=float)
    x = np.zeros((*p.shape[:-1], 6, 6))
    x[..., :3, :3] = np.eye(3)
    x[..., 3:, 3:] = np.eye(3)
    x[..., 3:, :3] = skew(p)
    return x


def cartesian_compliance(
    design: Design,
    pose: ArrayLike,
    k_actuator: ArrayLike,
    k_constraint: ArrayLike,
    point: ArrayLike | None = None,
) -> Array:
    """Compliance C (..., 6, 6): (dp of ``point``; dtheta) = C @ (F; M about ``point``).

    Units: m/N, m/(N m), rad/N, rad/(N m). ``point`` is in the world frame (metres), default the
    MP centre. Raises :class:`SingularStiffnessError` where K is singular (delta = 0, gamma = 0).
    """
    pose = np.asarray(pose, dtype=float)
    k = stiffness_matrix(design, pose, k_actuator, k_constraint)
    p = pose[..., :3] if point is None else np.broadcast_to(np.asarray(point, dtype=float), (*pose.shape[:-1], 3))
    if not np.all(np.isfinite(p)):
        raise ValueError(f"point must be finite (world frame, metres), got {point!r}")
    # Jacobi scaling makes the rank test independent of units.
    scale = 1.0 / np.sqrt(np.einsum("...ii->...i", k))
    ks = k * scale[..., :, None] * scale[..., None, :]
    eig = np.linalg.eigvalsh(ks)
    if np.any(eig[..., 0] <= 1e-12 * eig[..., -1]):
        raise SingularStiffnessError(
            "the stiffness matrix is singular at this pose (a free twist exists, e.g. delta = 0 or "
            "gamma = 0): the compliance is unbounded"
        )
    c_origin = np.linalg.inv(k)
    x = wrench_transform(p)
    return np.swapaxes(x, -1, -2) @ c_origin @ x


def compliance_centre(
    design: Design, pose: ArrayLike, k_actuator: ArrayLike, k_constraint: ArrayLike, direction: int = 0
) -> float:
    """The remote centre of compliance on the MP's axis: how far below the MP centre (m, along the MP's
    -z axis) lies the point whose translational compliance along world axis ``direction`` (0: x, 1: y) is
    least, at ``pose`` (x, y, z, psi, theta, phi). Near a shape singularity the MP turns about it under a
    lateral force, so a tool tip placed there is pushed sideways with the least motion of its axis; at
    a = b and delta -> 0 it tends to G, sqrt(3)/4 a tan(gamma) below the MP centre.

    The compliance at a point d below the centre is a quadratic in d, so three points give its minimum
    exactly; a negative result lies above the MP centre.
    """
    if direction not in (0, 1):
        raise ValueError(f"direction must be 0 (x) or 1 (y), got {direction!r}")
    pose = np.asarray(pose, dtype=float)
    if pose.shape != (6,):
        raise ValueError(f"pose must be one pose (x, y, z, psi, theta, phi), got shape {pose.shape}")
    axis = euler_zyx(pose[3], pose[4], pose[5])[:, 2]
    depths = np.array([0.0, 0.1, 0.2])
    points = pose[:3] - depths[:, None] * axis
    c = cartesian_compliance(design, np.broadcast_to(pose, (3, 6)), k_actuator, k_constraint, points)
    values = c[:, direction, direction]
    curvature = values[0] - 2 * values[1] + values[2]  # (0.1 m)^2 * 2 * the quadratic's leading coefficient
    if not curvature > 0:
        raise ValueError("the lateral compliance does not vary with the point along the MP axis: no centre")
    return float(0.1 * (values[0] - values[2]) / (2 * curvature) + 0.1)

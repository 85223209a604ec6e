"""Screw theory of the 3-PPS (paper Section 4.3, eqs. 53-65).

Wrenches are rows (s; a_i x s): a unit force along s through a_i, moment about the world origin.
Twists are (v; w): v the velocity of the body point at the world origin, w the angular velocity.
A twist t is free (unresisted by every limb wrench) when W @ t = 0 (reciprocal product s.v + m.w).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import check_finite
from .design import Design
from .geometry import limb_axes
from .kinematics import limb_points

__all__ = ["wrench_matrix", "free_twists", "wrench_rank", "ScrewAxis", "screw_axis"]

Array = NDArray[np.float64]


def _pose(pose: ArrayLike) -> Array:
    pose = np.asarray(pose, dtype=float)
    if pose.shape[-1:] != (6,):
        raise ValueError(f"pose must have shape (..., 6) as [x, y, z, psi, theta, phi], got {pose.shape}")
    check_finite("pose", pose)
    return pose


def wrench_matrix(design: Design, pose: ArrayLike) -> Array:
    """Limb wrench matrix Q (..., 6, 6), eqs. (59)-(60); rows f_1, n_1, f_2, n_2, f_3, n_3.

    ``pose`` is [x, y, z, psi, theta, phi] (metres, radians), e.g. from ``complete_pose`` or
    ``pose_delta0``. Rows f_i are the actuator forces, rows n_i the limb-plane constraint forces.
    """
    pose = _pose(pose)
    f, _, n = limb_axes(design.delta, design.gamma)
    pts = limb_points(design, pose)
    s = np.stack([f, n], axis=-2)  # (limb, [f, n], xyz)
    s = np.broadcast_to(s, (*pts.shape[:-1], 2, 3))
    m = np.cross(pts[..., :, None, :], s)
    rows = np.concatenate([s, m], axis=-1)
    return rows.reshape((*rows.shape[:-3], 6, 6))


def _null_space(w: Array, rtol: float) -> tuple[Array, int]:
    _, sv, vt = np.linalg.svd(w)
    rank = int(np.sum(sv > rtol * sv[0]))
    return vt[rank:], rank


def wrench_rank(design: Design, pose: ArrayLike, rtol: float = 1e-9) -> int:
    """Rank of the wrench matrix Q at one pose (6 at ordinary shapes)."""
    return _null_space(wrench_matrix(design, pose), rtol)[1]


def free_twists(design: Design, pose: ArrayLike, rtol: float = 1e-9) -> Array:
    """Orthonormal basis (k, 6) of the twists (v; w) reciprocal to every limb wrench.

    k = 0 at ordinary shapes. At delta = 0 the basis is a rotation about an axis parallel to Y0
    (eq. 62), at gamma = 0 the translation along Z0 (eq. 65). Each row is scaled so that its largest
    entry is positive.
    """
    basis, _ = _null_space(wrench_matrix(design, pose), rtol)
    signs = np.sign(basis[np.arange(len(basis)), np.argmax(np.abs(basis), axis=1)]) if len(basis) else []
    return basis * np.asarray(signs).reshape(-1, 1) if len(basis) else basis.reshape(0, 6)


class ScrewAxis(NamedTuple):
    """Axis of a twist: ``point`` nearest the origin (None for a pure translation), unit
    ``direction``, and ``pitch`` in metres per radian (inf for a pure translation)."""

    point: Array | None
    direction: Array
    pitch: float


def screw_axis(twist: ArrayLike, atol: float = 1e-12) -> ScrewAxis:
    """Axis of a twist (v; w) with v the velocity of the body point at the origin."""
    t = np.asarray(twist, dtype=float)
    if t.shape != (6,):
        raise ValueError(f"twist must have shape (6,) as (v; w), got {t.shape}")
    v, w = t[:3], t[3:]
    ww = float(w @ w)
    if ww <= atol**2:
        return ScrewAxis(None, v / np.linalg.norm(v), float("inf"))
    return ScrewAxis(np.cross(w, v) / ww, w / np.sqrt(ww), float(w @ v) / ww)

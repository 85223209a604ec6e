"""Rotation helpers for R = Rz(phi) Ry(theta) Rx(psi), vectorised over leading dims.

No simulator imports: this module is tested on its own.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["rot_x", "rot_y", "rot_z", "euler_zyx", "euler_rate_matrix", "euler_from_matrix", "skew", "small_rotation"]

Array = NDArray[np.float64]


def _stack(rows: list[list[Array]]) -> Array:
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def rot_x(angle: ArrayLike) -> Array:
    """Rotation matrix about X by ``angle`` (radians), shape (..., 3, 3)."""
    t = np.asarray(angle, dtype=float)
    c, s, o, z = np.cos(t), np.sin(t), np.ones_like(t), np.zeros_like(t)
    return _stack([[o, z, z], [z, c, -s], [z, s, c]])


def rot_y(angle: ArrayLike) -> Array:
    """Rotation matrix about Y by ``angle`` (radians), shape (..., 3, 3)."""
    t = np.asarray(angle, dtype=float)
    c, s, o, z = np.cos(t), np.sin(t), np.ones_like(t), np.zeros_like(t)
    return _stack([[c, z, s], [z, o, z], [-s, z, c]])


def rot_z(angle: ArrayLike) -> Array:
    """Rotation matrix about Z by ``angle`` (radians), shape (..., 3, 3)."""
    t = np.asarray(angle, dtype=float)
    c, s, o, z = np.cos(t), np.sin(t), np.ones_like(t), np.zeros_like(t)
    return _stack([[c, -s, z], [s, c, z], [z, z, o]])


def euler_zyx(psi: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> Array:
    """R = Rz(phi) Ry(theta) Rx(psi) (the paper's eq. (14)), shape (..., 3, 3)."""
    if np.ndim(psi) == 0 and np.ndim(theta) == 0 and np.ndim(phi) == 0:  # scalar fast path
        cps, sps, cth, sth = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)  # type: ignore[arg-type]
        cph, sph = math.cos(phi), math.sin(phi)  # type: ignore[arg-type]
        return np.array(
            [
                [cph * cth, cph * sth * sps - sph * cps, cph * sth * cps + sph * sps],
                [sph * cth, sph * sth * sps + cph * cps, sph * sth * cps - cph * sps],
                [-sth, cth * sps, cth * cps],
            ]
        )
    psi, theta, phi = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (psi, theta, phi)))
    cps, sps = np.cos(psi), np.sin(psi)
    cth, sth = np.cos(theta), np.sin(theta)
    cph, sph = np.cos(phi), np.sin(phi)
    return _stack(
        [
            [cph * cth, cph * sth * sps - sph * cps, cph * sth * cps + sph * sps],
            [sph * cth, sph * sth * sps + cph * cps, sph * sth * cps - cph * sps],
            [-sth, cth * sps, cth * cps],
        ]
    )


def euler_rate_matrix(psi: ArrayLike, theta: ArrayLike, phi: ArrayLike) -> Array:
    """E with omega = E @ [dpsi, dtheta, dphi] (world-frame angular velocity), shape (..., 3, 3).

    Columns: Rz(phi) Ry(theta) e_x, Rz(phi) e_y, e_z. ``psi`` does not enter but is accepted
    for a uniform signature.
    """
    if np.ndim(psi) == 0 and np.ndim(theta) == 0 and np.ndim(phi) == 0:  # scalar fast path
        ct, st, cp, sp = math.cos(theta), math.sin(theta), math.cos(phi), math.sin(phi)  # type: ignore[arg-type]
        return np.array([[cp * ct, -sp, 0.0], [sp * ct, cp, 0.0], [-st, 0.0, 1.0]])
    psi, theta, phi = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (psi, theta, phi)))
    cth, sth = np.cos(theta), np.sin(theta)
    cph, sph = np.cos(phi), np.sin(phi)
    z, o = np.zeros_like(phi), np.ones_like(phi)
    return _stack([[cph * cth, -sph, z], [sph * cth, cph, z], [-sth, z, o]])


def euler_from_matrix(r: ArrayLike) -> Array:
    """Inverse of :func:`euler_zyx`: (..., 3, 3) -> (..., 3) as [psi, theta, phi], ``|theta| < pi/2``."""
    r = np.asarray(r, dtype=float)
    theta = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    psi = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    phi = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([psi, theta, phi], axis=-1)


def skew(v: ArrayLike) -> Array:
    """Cross-product matrix [v]x with [v]x @ u = v x u, shape (..., 3, 3)."""
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return _stack([[o, -z, y], [z, o, -x], [-y, x, o]])


def small_rotation(r1: ArrayLike, r0: ArrayLike) -> Array:
    """The small rotation (3,), rad, that turns ``r0`` into ``r1`` (3, 3): the axial vector of the skew part
    of r1 r0^T, exact to first order in the angle."""
    rr = np.asarray(r1, dtype=float) @ np.asarray(r0, dtype=float).T
    return 0.5 * np.array([rr[2, 1] - rr[1, 2], rr[0, 2] - rr[2, 0], rr[1, 0] - rr[0, 1]])

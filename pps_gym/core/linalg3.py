"""Closed-form 3x3 linear algebra, vectorised over leading dims (faster than LAPACK per matrix)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["cross3", "det3", "inv3", "solve3", "sym3_eigvalsh"]

Array = NDArray[np.float64]


def cross3(a: Array, b: Array) -> Array:
    """Cross product over the last axis (broadcasting); much cheaper than ``np.cross`` on small arrays."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def det3(m: Array) -> Array:
    """Determinant of (..., 3, 3) matrices."""
    return np.einsum("...i,...i->...", m[..., 0, :], cross3(m[..., 1, :], m[..., 2, :]))


def inv3(m: Array) -> tuple[Array, Array]:
    """Inverse and determinant of (..., 3, 3) matrices via the adjugate.

    Singular matrices give inf/NaN entries (no exception); check the returned determinant.
    """
    r0, r1, r2 = m[..., 0, :], m[..., 1, :], m[..., 2, :]
    adj = np.stack([cross3(r1, r2), cross3(r2, r0), cross3(r0, r1)], axis=-1)
    det = np.einsum("...i,...i->...", r0, adj[..., :, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        return adj / det[..., None, None], det


def solve3(m: Array, rhs: Array) -> Array:
    """Solve m @ x = rhs for (..., 3, 3) m and (..., 3, k) rhs."""
    inv, _ = inv3(m)
    return inv @ rhs


def sym3_eigvalsh(s: Array) -> Array:
    """Eigenvalues of symmetric (..., 3, 3) matrices in ascending order (trigonometric method).

    Accurate to about eps * largest eigenvalue; the caller may refine the smallest one from
    the determinant when it matters.
    """
    s00, s11, s22 = s[..., 0, 0], s[..., 1, 1], s[..., 2, 2]
    s01, s02, s12 = s[..., 0, 1], s[..., 0, 2], s[..., 1, 2]
    q = (s00 + s11 + s22) / 3.0
    p1 = s01 * s01 + s02 * s02 + s12 * s12
    d0, d1, d2 = s00 - q, s11 - q, s22 - q
    p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1
    p = np.sqrt(p2 / 6.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        detb = d0 * (d1 * d2 - s12 * s12) - s01 * (s01 * d2 - s12 * s02) + s02 * (s01 * s12 - d1 * s02)
        r = np.where(p > 0, detb / (2.0 * p * p * p), 0.0)
    phi = np.arccos(np.clip(r, -1.0, 1.0)) / 3.0
    big = q + 2.0 * p * np.cos(phi)
    small = q + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0)
    mid = 3.0 * q - big - small
    return np.stack([small, mid, big], axis=-1)

"""Platform points and joint axes of the 3-PPS (paper eqs. (15), (19), (28)-(33)).

Every function broadcasts over array-valued ``a``, ``b``, ``delta``, ``gamma``; the last two
axes are (limb i = 1..3, xyz).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["triangle_points", "actuator_axes", "passive_axes", "constraint_normals", "limb_axes"]

Array = NDArray[np.float64]

_SQ3 = np.sqrt(3.0)
_UNIT_TRIANGLE = np.array([[-_SQ3 / 3.0, 0.0, 0.0], [_SQ3 / 6.0, -0.5, 0.0], [_SQ3 / 6.0, 0.5, 0.0]])


def triangle_points(side: ArrayLike) -> Array:
    """Vertices of the equilateral triangle of ``side`` (metres) about its centroid, (..., 3, 3).

    With ``side = a`` these are the MP points a'_i (eq. 15); with ``side = b`` the base points b_i (eq. 19).
    """
    return np.asarray(side, dtype=float)[..., None, None] * _UNIT_TRIANGLE


def limb_axes(delta: ArrayLike, gamma: ArrayLike) -> tuple[Array, Array, Array]:
    """Unit axes (f_i, g_i, n_i) of each limb, each (..., 3, 3); n_i = g_i x f_i.

    f_i: active prismatic axis (eqs. 28-30); g_i: passive prismatic axis (eqs. 31-33);
    n_i: normal of the limb plane, the direction of the limb's constraint force.
    """
    d, g = np.broadcast_arrays(np.asarray(delta, dtype=float), np.asarray(gamma, dtype=float))
    cd, sd, cg, sg = np.cos(d), np.sin(d), np.cos(g), np.sin(g)
    z = np.zeros_like(d)
    f = np.stack(
        [
            np.stack([-cg, z, sg], axis=-1),
            np.stack([cd * cg, -sd * cg, sg], axis=-1),
            np.stack([cd * cg, sd * cg, sg], axis=-1),
        ],
        axis=-2,
    )
    gg = np.stack(
        [
            np.stack([sg, z, cg], axis=-1),
            np.stack([-sg * cd, sg * sd, cg], axis=-1),
            np.stack([-sg * cd, -sg * sd, cg], axis=-1),
        ],
        axis=-2,
    )
    n = constraint_normals(d)
    return f, gg, n


def actuator_axes(delta: ArrayLike, gamma: ArrayLike) -> Array:
    """Active prismatic axes f_i, (..., 3, 3)."""
    return limb_axes(delta, gamma)[0]


def passive_axes(delta: ArrayLike, gamma: ArrayLike) -> Array:
    """Passive prismatic axes g_i, (..., 3, 3)."""
    return limb_axes(delta, gamma)[1]


def constraint_normals(delta: ArrayLike) -> Array:
    """Limb-plane normals n_i = g_i x f_i, (..., 3, 3); they do not depend on gamma."""
    d = np.asarray(delta, dtype=float)
    cd, sd, z, o = np.cos(d), np.sin(d), np.zeros_like(d), np.ones_like(d)
    return np.stack(
        [np.stack([z, -o, z], axis=-1), np.stack([sd, cd, z], axis=-1), np.stack([-sd, cd, z], axis=-1)],
        axis=-2,
    )

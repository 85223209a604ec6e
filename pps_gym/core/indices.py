"""Performance indices (paper Section 2): LCI/GCI, P_min/GPI and S_max/GSI.

All three come from the singular values of the (unit-homogenised) Jacobian:
LCI = 1/kappa(J), P_min = sigma_min (eq. 8), S_max = 1/sigma_min^2 (eq. 12 with K_p = I).
Closed-form 3x3 eigenvalues make the maps faster than a batched SVD.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import check_range
from .design import Design
from .geometry import actuator_axes
from .kinematics import _pose_rates, actuator_jacobian_from, parasitic_motion
from .linalg3 import det3, sym3_eigvalsh
from .singular_shape import delta0_joint_rates

__all__ = ["LocalIndices", "GlobalIndices", "IndexMaps", "Workspace", "local_indices", "global_indices", "index_maps"]

Array = NDArray[np.float64]
Norm = Literal["2", "fro"]


class LocalIndices(NamedTuple):
    """Local indices at each pose: ``lci`` = 1/kappa in [0, 1], ``p_min`` (eq. 8), ``s_max`` (eq. 12)."""

    lci: Array
    p_min: Array
    s_max: Array


class GlobalIndices(NamedTuple):
    """Workspace means of the local indices: GCI (eq. 4), GPI (eq. 9), GSI (eq. 13)."""

    gci: float
    gpi: float
    gsi: float


class IndexMaps(NamedTuple):
    """GCI, GPI, GSI over a (delta, gamma) grid, each (n_delta, n_gamma); angles in radians."""

    deltas: Array
    gammas: Array
    gci: Array
    gpi: Array
    gsi: Array


@dataclass(frozen=True)
class Workspace:
    """Uniform grid over psi, theta (radians, end points included) at height z (metres).

    The default is the paper's: z = 0.30 m, psi and theta in [-2 deg, +2 deg], 11 x 11 points.
    """

    z: float = 0.30
    psi_max: float = math.radians(2.0)
    theta_max: float = math.radians(2.0)
    n_psi: int = 11
    n_theta: int = 11

    def __post_init__(self) -> None:
        check_range("z", self.z, -math.inf, math.inf, low_open=True)
        check_range("psi_max", self.psi_max, 0.0, math.pi / 2, low_open=False)
        check_range("theta_max", self.theta_max, 0.0, math.pi / 2, low_open=False)
        for name in ("n_psi", "n_theta"):
            n = getattr(self, name)
            if not isinstance(n, int) or n < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {n!r}")
        if self.psi_max >= math.pi / 2 or self.theta_max >= math.pi / 2:
            raise ValueError("psi_max and theta_max must be below pi/2 rad")

    def grid(self) -> tuple[Array, Array]:
        """(psi, theta) meshgrid, each (n_psi, n_theta)."""
        psi = np.linspace(-self.psi_max, self.psi_max, self.n_psi)
        theta = np.linspace(-self.theta_max, self.theta_max, self.n_theta)
        return np.meshgrid(psi, theta, indexing="ij")


def _check_norm(norm: str) -> None:
    if norm not in ("2", "fro"):
        raise ValueError(f"norm must be '2' or 'fro', got {norm!r}")


def local_indices(
    jac: ArrayLike,
    norm: Norm = "2",
    characteristic_length: float = 1.0,
    rotational_columns: tuple[int, ...] = (1, 2),
) -> LocalIndices:
    """LCI, P_min and S_max of Jacobians (..., 3, 3).

    ``characteristic_length`` (metres) divides the ``rotational_columns`` (m/rad) to make the units
    homogeneous (Section 4.1): 1.0 keeps SI, 1e-3 reproduces the paper's millimetre-based numbers.
    ``norm="2"``: kappa = sigma_max / sigma_min. ``norm="fro"``: kappa = ||J||_F ||J^-1||_F / 3 (the
    weighted Frobenius norm of Gosselin and Angeles, so that kappa >= 1 too).
    Singular Jacobians give lci = 0, p_min = 0 and s_max = inf, never an exception.
    """
    _check_norm(norm)
    length = check_range("characteristic_length", characteristic_length, 0.0, math.inf, low_open=True)
    j = np.array(jac, dtype=float)
    if j.shape[-2:] != (3, 3):
        raise ValueError(f"jac must have shape (..., 3, 3), got {j.shape}")
    for c in rotational_columns:
        if c not in (0, 1, 2):
            raise ValueError(f"rotational_columns must index columns 0..2, got {rotational_columns!r}")
    if rotational_columns and length != 1.0:
        j[..., :, list(rotational_columns)] /= length
    s = np.einsum("...ki,...kj->...ij", j, j)
    lam = sym3_eigvalsh(s)
    det2 = det3(j) ** 2
    mid_big = lam[..., 1] * lam[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        lam_min = np.where(mid_big > 0, det2 / mid_big, 0.0)
        lam_min = np.clip(lam_min, 0.0, None)
        p_min = np.sqrt(lam_min)
        s_max = np.where(lam_min > 0, 1.0 / lam_min, np.inf)
        if norm == "2":
            lci = np.where(lam[..., 2] > 0, np.sqrt(lam_min / lam[..., 2]), 0.0)
        else:
            trace = s[..., 0, 0] + s[..., 1, 1] + s[..., 2, 2]
            minors = lam[..., 0] * lam[..., 1] + lam[..., 0] * lam[..., 2] + mid_big
            lci = np.where(trace * minors > 0, 3.0 * np.sqrt(det2 / (trace * minors)), 0.0)
    nan = np.isnan(j).any(axis=(-1, -2))
    if nan.any():
        lci, p_min, s_max = (np.where(nan, np.nan, v) for v in (lci, p_min, s_max))
    return LocalIndices(lci, p_min, s_max)


def _jacobians(a: float, deltas: Array, gammas: Array, psi: Array, theta: Array) -> Array:
    """Jacobians (n_delta, n_gamma, *psi.shape, 3, 3) for delta > 0."""
    _, _, phi = parasitic_motion(a, a, deltas[:, None, None], psi, theta)
    _, _, vel = _pose_rates(a, deltas[:, None, None], psi, theta, phi)  # (nd, np, nt, 3, 3, 3)
    f = actuator_axes(deltas[:, None], gammas[None, :])  # (nd, ng, 3, 3)
    return actuator_jacobian_from(vel[:, None], f[:, :, None, None])


def _delta0_jacobians(a: float, gammas: Array, theta: Array) -> Array:
    vel = delta0_joint_rates(a, theta)  # (np, nt, 3, 3, 3)
    f = actuator_axes(0.0, gammas)  # (ng, 3, 3)
    return actuator_jacobian_from(vel[None], f[:, None, None])


def index_maps(
    a: float = 0.125,
    deltas: ArrayLike | None = None,
    gammas: ArrayLike | None = None,
    workspace: Workspace | None = None,
    norm: Norm = "2",
    characteristic_length: float = 1.0,
) -> IndexMaps:
    """GCI, GPI and GSI over a (delta, gamma) grid, vectorised over every grid and workspace point.

    ``a`` is the MP side in metres (the Jacobian depends on a, delta, gamma, psi, theta only, not on
    b or z). ``deltas`` and ``gammas`` default to 0..90 deg at 1 deg (radians). delta = 0 uses the
    (x, z, theta) Jacobian J3, eq. (47), with its third column rotational.
    """
    _check_norm(norm)
    check_range("a", a, 0.0, math.inf, low_open=True)
    default = np.radians(np.arange(91.0))
    d = np.atleast_1d(np.asarray(default if deltas is None else deltas, dtype=float))
    g = np.atleast_1d(np.asarray(default if gammas is None else gammas, dtype=float))
    for name, v in (("deltas", d), ("gammas", g)):
        if v.ndim != 1 or not np.all(np.isfinite(v)) or np.any(v < 0) or np.any(v > np.pi / 2):
            raise ValueError(f"{name} must be a 1-D array of angles in [0, pi/2] rad")
    ws = workspace or Workspace()
    psi, theta = ws.grid()
    out = {k: np.empty((d.size, g.size)) for k in ("gci", "gpi", "gsi")}
    pos = d > 0
    if pos.any():
        jac = _jacobians(a, d[pos], g, psi, theta)
        loc = local_indices(jac, norm, characteristic_length, (1, 2))
        for key, val in zip(("gci", "gpi", "gsi"), loc, strict=True):
            out[key][pos] = val.mean(axis=(-1, -2))
    if (~pos).any():
        loc = local_indices(_delta0_jacobians(a, g, theta), norm, characteristic_length, (2,))
        for key, val in zip(("gci", "gpi", "gsi"), loc, strict=True):
            out[key][~pos] = val.mean(axis=(-1, -2))
    return IndexMaps(d, g, out["gci"], out["gpi"], out["gsi"])


def global_indices(
    design: Design, workspace: Workspace | None = None, norm: Norm = "2", characteristic_length: float = 1.0
) -> GlobalIndices:
    """GCI, GPI and GSI of one design over ``workspace`` (default: the paper's), see :func:`index_maps`."""
    maps = index_maps(design.a, [design.delta], [design.gamma], workspace, norm, characteristic_length)
    return GlobalIndices(float(maps.gci[0, 0]), float(maps.gpi[0, 0]), float(maps.gsi[0, 0]))

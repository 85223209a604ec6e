"""One 3-PPS tracked step by step: forward kinematics, Jacobian and tool-point compliance for control loops.

The batch functions of :mod:`~pps_gym.core.kinematics` and :mod:`~pps_gym.core.stiffness` pay NumPy's
per-call overhead on every small array; a 25 Hz controller evaluating one pose per step does not need
broadcasting. :class:`PoseTracker` evaluates the same equations (eqs. 15-34, the implicit
differentiation of the limb-plane constraints, the 6x6 spring model) for one pose in plain floats and
3x3 / 6x6 arrays, and follows the assembly by Newton steps from the previous pose (with continuation in
inputs and shape when a step stalls). Its results equal the batch functions' to rounding
(``tests/core/test_tracking.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import lapack

from .checks import check_range
from .design import Design, InfeasiblePoseError
from .stiffness import SingularStiffnessError

__all__ = ["PoseTracker"]

Array = NDArray[np.float64]
_SQ3 = math.sqrt(3.0)
_UNIT = np.array([[-_SQ3 / 3.0, 0.0, 0.0], [_SQ3 / 6.0, -0.5, 0.0], [_SQ3 / 6.0, 0.5, 0.0]])
_MAX_NEWTON = 8

Vec = tuple[float, float, float]
Mat = tuple[Vec, Vec, Vec]  # rows
Evaluation = tuple[tuple[float, ...], Mat, list[Vec], Vec]  # pose, rotation, MP offsets r_i, inputs l at one q


def _cross(u: Vec, v: Vec) -> Vec:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _dot(u: Vec, v: Vec) -> float:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _rotation(psi: float, theta: float, phi: float) -> Mat:
    """R = Rz(phi) Ry(theta) Rx(psi) (the core's convention), rows."""
    cps, sps, cth, sth = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)
    cph, sph = math.cos(phi), math.sin(phi)
    return (
        (cph * cth, cph * sth * sps - sph * cps, cph * sth * cps + sph * sps),
        (sph * cth, sph * sth * sps + cph * cps, sph * sth * cps - cph * sps),
        (-sth, cth * sps, cth * cps),
    )


def _solve3(m: Mat, rhs: tuple[Vec, ...]) -> list[Vec]:
    """m^-1 @ each column vector in ``rhs`` (Cramer's rule); raises ZeroDivisionError when singular."""
    (a, b, c), (d, e, f), (g, h, i) = m
    c00, c01, c02 = e * i - f * h, c * h - b * i, b * f - c * e
    c10, c11, c12 = f * g - d * i, a * i - c * g, c * d - a * f
    c20, c21, c22 = d * h - e * g, b * g - a * h, a * e - b * d
    det = a * c00 + b * c10 + c * c20
    if abs(det) <= 1e-300:
        raise ZeroDivisionError("singular 3x3 system")
    inv = 1.0 / det
    return [
        (
            (c00 * v[0] + c01 * v[1] + c02 * v[2]) * inv,
            (c10 * v[0] + c11 * v[1] + c12 * v[2]) * inv,
            (c20 * v[0] + c21 * v[1] + c22 * v[2]) * inv,
        )
        for v in rhs
    ]


class PoseTracker:
    """Pose estimate of one manipulator from its measured inputs, updated once per control step.

    Parameters
    ----------
    design : Design
        Geometry; its ``delta`` is the initial shape (change it with :meth:`set_shape`).
    pose : array (6,)
        Initial pose estimate [x, y, z, psi, theta, phi] (m, rad), e.g. the home pose.
    k_actuator, k_constraint : float
        Actuator and limb-plane constraint springs, N/m, for :meth:`tool_compliance`.
    tool : array (3,)
        A point fixed to the MP, MP frame (m), e.g. the peg tip.
    """

    def __init__(
        self, design: Design, pose: ArrayLike, k_actuator: float, k_constraint: float, tool: ArrayLike
    ) -> None:
        self.k = np.array([k_actuator, k_constraint] * 3, dtype=float)
        if not np.all(np.isfinite(self.k)) or np.any(self.k <= 0):
            raise ValueError(f"k_actuator and k_constraint must be positive N/m, got {k_actuator!r}, {k_constraint!r}")
        tool_arr = np.asarray(tool, dtype=float).reshape(3)
        if not np.all(np.isfinite(tool_arr)):
            raise ValueError(f"tool must be a finite point (3,) in the MP frame, metres, got {tool!r}")
        self._tool: Vec = tuple(tool_arr.tolist())
        self._a, self._b = design.a, design.b
        self._mp = [tuple(row) for row in (design.a * _UNIT).tolist()]
        self._base = [tuple(row) for row in (design.b * _UNIT).tolist()]
        self._design = design
        self.set_shape(design.delta)
        self.reset(pose)

    # ----------------------------------------------------------------- state
    @property
    def design(self) -> Design:
        """The design at the current shape."""
        if self._design.delta != self.delta:
            self._design = self._design.with_shape(delta=self.delta)
        return self._design

    @property
    def tool(self) -> Array:
        """The tool point (3,), MP frame, m."""
        return np.array(self._tool)

    @property
    def pose(self) -> Array:
        """Tracked pose [x, y, z, psi, theta, phi] (6,), m and rad."""
        return np.array(self._pose)

    @property
    def q(self) -> Array:
        """Tracked independent coordinates (z, psi, theta), m and rad."""
        return np.array(self._pose[2:5])

    @property
    def inputs(self) -> Array:
        """Actuator inputs l (3,) of the tracked pose, m."""
        return np.array(self._l)

    def reset(self, pose: ArrayLike) -> None:
        """Restart tracking from ``pose`` (6,): only its (z, psi, theta) are used."""
        p = np.asarray(pose, dtype=float).reshape(6)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"pose must be finite, got {pose!r}")
        self._set(tuple(p[2:5].tolist()))

    def set_shape(self, delta: float) -> None:
        """Current base shape delta, radians in (0, pi/2]; the tracked (z, psi, theta) are kept."""
        delta = check_range("delta", delta, 0.0, math.pi / 2, low_open=True)
        self.delta = delta
        gamma = self._design.gamma
        cd, sd, cg, sg = math.cos(delta), math.sin(delta), math.cos(gamma), math.sin(gamma)
        self._sd, self._cd = sd, cd
        self._f: Mat = ((-cg, 0.0, sg), (cd * cg, -sd * cg, sg), (cd * cg, sd * cg, sg))
        self._g: Mat = ((sg, 0.0, cg), (-sg * cd, sg * sd, cg), (-sg * cd, -sg * sd, cg))
        self._n: Mat = ((0.0, -1.0, 0.0), (sd, cd, 0.0), (-sd, cd, 0.0))
        if hasattr(self, "_pose"):
            self._set(self._pose[2:5])

    def _set(self, q: tuple[float, ...], evaluated: Evaluation | None = None) -> None:
        """Track q; ``evaluated`` is ``_evaluate(q)`` at the current shape when the caller has it already."""
        self._pose, self._rot, self._r, self._l = self._evaluate(q) if evaluated is None else evaluated

    # ------------------------------------------------------------ kinematics
    def _evaluate(self, q: tuple[float, ...]) -> Evaluation:
        """Pose, rotation (rows), MP offsets r_i = R a'_i and inputs l at q = (z, psi, theta)."""
        z, psi, theta = q
        a, b, sd, cd = self._a, self._b, self._sd, self._cd
        cps, sps, cth, sth = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)
        # eqs. (20)-(27) in sin/cos form, as kinematics.parasitic_motion
        phi = math.atan2(sd * sth * sps, sd * cps + _SQ3 * cd * cth)
        cph, sph = math.cos(phi), math.sin(phi)
        x = _SQ3 / 6.0 * (b - a * cph * cth) - cd * (b - a * (sph * sth * sps + cph * cps)) / (2.0 * sd)
        y = _SQ3 / 3.0 * a * cth * sph
        rot = _rotation(psi, theta, phi)
        r = [(_dot(rot[0], m), _dot(rot[1], m), _dot(rot[2], m)) for m in self._mp]
        l = tuple(
            (x + r[i][0] - self._base[i][0]) * self._f[i][0]
            + (y + r[i][1] - self._base[i][1]) * self._f[i][1]
            + (z + r[i][2] - self._base[i][2]) * self._f[i][2]
            for i in range(3)
        )
        return (x, y, z, psi, theta, phi), rot, r, l

    def _passive_ok(self, pose: tuple[float, ...], r: list[Vec]) -> bool:
        for i in range(3):
            off = (pose[0] + r[i][0] - self._base[i][0], pose[1] + r[i][1] - self._base[i][1], pose[2] + r[i][2])
            if abs(_dot(off, self._g[i])) > self._design.passive_stroke:
                return False
        return True

    def _jacobian(self, pose: tuple[float, ...], r: list[Vec]) -> Mat:
        """Actuated Jacobian (rows i, columns z, psi, theta) by implicit differentiation of the
        limb-plane constraints n_i . (dp + omega x r_i) = 0, as kinematics._pose_rates."""
        theta, phi = pose[4], pose[5]
        ct, st, cp, sp = math.cos(theta), math.sin(theta), math.cos(phi), math.sin(phi)
        e_cols = ((cp * ct, sp * ct, -st), (-sp, cp, 0.0), (0.0, 0.0, 1.0))  # omega per unit dpsi, dtheta, dphi
        n = self._n
        rn = [_cross(r[i], n[i]) for i in range(3)]
        me = [(_dot(rn[i], e_cols[0]), _dot(rn[i], e_cols[1]), _dot(rn[i], e_cols[2])) for i in range(3)]
        # unknowns (x, y, phi) rates, knowns (z, psi, theta): A_u du/dq_k = -A_q[:, k]
        a_u: Mat = tuple((n[i][0], n[i][1], me[i][2]) for i in range(3))  # type: ignore[assignment]
        rhs = ((0.0, 0.0, 0.0), (-me[0][0], -me[1][0], -me[2][0]), (-me[0][1], -me[1][1], -me[2][1]))
        du = _solve3(a_u, rhs)  # per column k: (dx, dy, dphi)/dq_k
        e0, e1 = e_cols[0], e_cols[1]  # e_cols[2] is z: dphi only turns about z
        lin = ((du[0][0], du[0][1], 1.0), (du[1][0], du[1][1], 0.0), (du[2][0], du[2][1], 0.0))
        omega = ((0.0, 0.0, du[0][2]), (e0[0], e0[1], e0[2] + du[1][2]), (e1[0], e1[1], e1[2] + du[2][2]))
        jac = []
        for i in range(3):
            f, rf = self._f[i], _cross(r[i], self._f[i])
            # dl_i/dq_k = f_i . (dp/dq_k + omega_k x r_i) = f_i . dp/dq_k + (r_i x f_i) . omega_k
            jac.append(
                (
                    _dot(f, lin[0]) + _dot(rf, omega[0]),
                    _dot(f, lin[1]) + _dot(rf, omega[1]),
                    _dot(f, lin[2]) + _dot(rf, omega[2]),
                )
            )
        return tuple(jac)  # type: ignore[return-value]

    def jacobian(self) -> Array:
        """Actuated Jacobian dl/d(z, psi, theta) (3, 3) at the tracked pose (columns m/m, m/rad, m/rad)."""
        return np.array(self._jacobian(self._pose, self._r))

    def _newton_step(self, pose: tuple[float, ...], r: list[Vec], dl: Vec) -> Vec:
        """dq with J dq = dl at ``pose``."""
        return _solve3(self._jacobian(pose, r), (dl,))[0]

    def update(self, l: ArrayLike, delta: float | None = None, tol: float = 1e-12) -> Array:
        """Pose (6,) producing inputs ``l`` (3,), m, near the tracked one; ``delta`` is the new shape (rad).

        Newton from the previous pose until the inputs agree within ``tol`` times the platform scale
        (metres); when that stalls (a large change of inputs or shape, near-singular shapes), the same
        iteration along the straight path of inputs and shape from the previous ones, in 4, 16 and 64
        steps. Raises :class:`~pps_gym.core.InfeasiblePoseError`, keeping the tracked pose, when no rigid assembly is
        reachable that way (e.g. a simulated mechanism whose springs hold it away from every rigid pose).
        """
        target = tuple(float(v) for v in np.asarray(l, dtype=float).reshape(3))
        if not all(math.isfinite(v) for v in target):
            raise ValueError(f"l must be finite, got {l!r}")
        d_end = self.delta if delta is None else check_range("delta", delta, 0.0, math.pi / 2, low_open=True)
        scale = max(self._a, self._b, max(abs(v) for v in target), 1e-3)
        d_start, l_start, q_start = self.delta, self._l, self._pose[2:5]
        for n_steps in (1, 4, 16, 64):
            q: Vec | None = q_start  # type: ignore[assignment]
            evaluated: Evaluation | None = None
            for k in range(1, n_steps + 1):
                t = k / n_steps
                if n_steps > 1 or d_end != self.delta:
                    self.set_shape(d_start + t * (d_end - d_start))
                goal = tuple(l_start[i] + t * (target[i] - l_start[i]) for i in range(3))
                # the first start is the tracked q, evaluated at the current shape by _set; a later one's
                # evaluation is at the shape before
                start = self._tracked() if k == 1 else None
                found = self._newton(q, goal, (tol if k == n_steps else 1e3 * tol) * scale, start)  # type: ignore[arg-type]
                if found is None:
                    q = None
                    break
                q, evaluated = found
            if q is not None:
                self._set(q, evaluated)
                return self.pose
        self.set_shape(d_start)
        self._set(q_start)
        raise InfeasiblePoseError(
            f"no assembly reachable from the tracked pose for l={list(target)} m at delta={d_end:.6g} rad"
        )

    def _tracked(self) -> Evaluation:
        """``_evaluate`` of the tracked q at the current shape, as :meth:`_set` stored it."""
        return self._pose, self._rot, self._r, self._l

    def _newton(
        self, q: Vec, target: Vec, tol: float, evaluated: Evaluation | None = None
    ) -> tuple[Vec, Evaluation] | None:
        """Undamped Newton from q to inputs ``target`` (m), within ``tol`` m: the solution and its
        evaluation, or None when it stalls. ``evaluated`` is ``_evaluate(q)`` when the caller has it."""
        current = self._evaluate(q) if evaluated is None else evaluated
        pose, _, r, li = current
        err = (li[0] - target[0], li[1] - target[1], li[2] - target[2])
        for _ in range(_MAX_NEWTON):
            if max(abs(v) for v in err) <= tol:
                return (q, current) if self._passive_ok(pose, r) else None
            try:
                dq = self._newton_step(pose, r, err)
            except ZeroDivisionError:
                return None
            q_new = (q[0] - dq[0], q[1] - dq[1], q[2] - dq[2])
            if abs(q_new[1]) >= 1.2 or abs(q_new[2]) >= 1.2:
                return None
            candidate = self._evaluate(q_new)
            l_new = candidate[3]
            err_new = (l_new[0] - target[0], l_new[1] - target[1], l_new[2] - target[2])
            if not all(math.isfinite(v) for v in err_new) or _dot(err_new, err_new) >= _dot(err, err):
                return None
            q, current, err = q_new, candidate, err_new
            pose, r = current[0], current[2]
        return None

    def pose_after(self, dl: ArrayLike) -> Array:
        """Pose (6,) after the inputs change by ``dl`` (3,), m, to first order (one Newton step)."""
        step = tuple(float(v) for v in np.asarray(dl, dtype=float).reshape(3))
        try:
            dq = self._newton_step(self._pose, self._r, step)  # type: ignore[arg-type]
        except ZeroDivisionError:
            raise np.linalg.LinAlgError("singular Jacobian at the tracked pose") from None
        q = self._pose[2:5]
        return np.array(self._evaluate((q[0] + dq[0], q[1] + dq[1], q[2] + dq[2]))[0])

    def tool_point(self, pose: ArrayLike | None = None) -> Array:
        """World position (3,) of the tool point at ``pose`` (6,) (default the tracked pose), m."""
        if pose is None:
            p, rot = self._pose, self._rot
        else:
            p = tuple(np.asarray(pose, dtype=float).reshape(6).tolist())
            rot = _rotation(p[3], p[4], p[5])
        t = self._tool
        return np.array([p[j] + _dot(rot[j], t) for j in range(3)])

    # ------------------------------------------------------------- stiffness
    def tool_compliance(self) -> Array:
        """Compliance C (6, 6) at the tool point of the tracked pose, as
        :func:`~pps_gym.core.cartesian_compliance` with ``point`` = the tool point:
        (dp of the point; dtheta) = C @ (F; M about the point), m/N, m/(N m), rad/N, rad/(N m).

        Raises :class:`~pps_gym.core.stiffness.SingularStiffnessError` when K is singular.
        """
        rot, t = self._rot, self._tool
        arm_tool = (_dot(rot[0], t), _dot(rot[1], t), _dot(rot[2], t))
        rows = []
        for i in range(3):
            arm = (self._r[i][0] - arm_tool[0], self._r[i][1] - arm_tool[1], self._r[i][2] - arm_tool[2])
            rows.append((*self._f[i], *_cross(arm, self._f[i])))  # joint point relative to the tool point
            rows.append((*self._n[i], *_cross(arm, self._n[i])))
        w = np.array(rows)
        k = (w.T * self.k) @ w
        diag = k.diagonal()
        c = None
        if diag.min() > 0.0:
            scale = 1.0 / np.sqrt(diag)
            ks = k * scale[:, None] * scale[None, :]
            # LAPACK's Cholesky routines directly: NumPy's inv and a norm product cost twice as much here.
            # rcond: cartesian_compliance's rank test (eigenvalue ratio 1e-12 of the scaled K) as a bound
            # on the 1-norm condition number
            chol, info = lapack.dpotrf(ks)
            if info == 0:
                rcond, _ = lapack.dpocon(chol, np.abs(ks).sum(0).max())
                inv, info = lapack.dpotri(chol)
                if info == 0 and rcond >= 1e-12:
                    c = inv + np.triu(inv, 1).T  # dpotri fills the upper triangle; the lower one is zero
        if c is None or not np.isfinite(c).all():
            raise SingularStiffnessError(
                "the stiffness matrix is singular at this pose (a free twist exists, e.g. delta = 0 or "
                "gamma = 0): the compliance is unbounded"
            )
        return c * scale[:, None] * scale[None, :]

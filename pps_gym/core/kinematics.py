"""Position and velocity kinematics of the 3-PPS for delta in (0, pi/2] (paper Section 3).

Independent coordinates q = (z, psi, theta); the parasitic x, y, phi follow from the three
limb-plane constraints (a_i - b_i) . n_i = 0 (eqs. 16-18). Everything uses the case-free general
form a_i = b_i + l_i f_i + d_i g_i (eq. 34), so l_i = (a_i - b_i) . f_i and d_i = (a_i - b_i) . g_i.
Poses are ``[x, y, z, psi, theta, phi]`` in metres and radians, R = Rz(phi) Ry(theta) Rx(psi).
"""

from __future__ import annotations

from functools import lru_cache
from typing import overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .checks import check_finite
from .design import Design, InfeasiblePoseError
from .geometry import constraint_normals, limb_axes, triangle_points
from .linalg3 import cross3, solve3
from .rotations import euler_rate_matrix, euler_zyx

__all__ = [
    "complete_pose",
    "inverse_position",
    "joint_coordinates",
    "passive_displacement",
    "forward_position",
    "jacobian",
    "twist_jacobian",
    "limb_points",
    "pose_feasibility",
    "tool_inverse",
    "tool_point",
]

Array = NDArray[np.float64]
_SQ3 = np.sqrt(3.0)
_ANGLE_LIMIT = np.pi / 2


def _coords(z: ArrayLike, psi: ArrayLike, theta: ArrayLike) -> tuple[Array, Array, Array]:
    for name, v in (("z", z), ("psi", psi), ("theta", theta)):
        check_finite(name, v)
    z, psi, theta = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (z, psi, theta)))
    for name, v in (("psi", psi), ("theta", theta)):
        if np.any(np.abs(v) >= _ANGLE_LIMIT):
            raise ValueError(f"{name} must be in (-pi/2, pi/2) rad, got {v!r}")
    return z, psi, theta


def parasitic_motion(
    a: ArrayLike, b: ArrayLike, delta: ArrayLike, psi: Array, theta: Array
) -> tuple[Array, Array, Array]:
    """Parasitic (x, y, phi) from the limb-plane constraints, eqs. (20)-(27) in sin/cos form.

    Written without tan(delta), so delta = pi/2 is exact; delta = 0 gives x = +-inf or NaN
    (no solution in these coordinates, see :mod:`pps_gym.core.singular_shape`).
    """
    a, b, delta = (np.asarray(v, dtype=float) for v in (a, b, delta))
    sd, cd = np.sin(delta), np.cos(delta)
    cps, sps, cth, sth = np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta)
    phi = np.arctan2(sd * sth * sps, sd * cps + _SQ3 * cd * cth)
    cph, sph = np.cos(phi), np.sin(phi)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = _SQ3 / 6.0 * (b - a * cph * cth) - cd * (b - a * (sph * sth * sps + cph * cps)) / (2.0 * sd)
    y = _SQ3 / 3.0 * a * cth * sph
    return x, y, phi


@lru_cache(maxsize=512)
def _axes(delta: float, gamma: float) -> tuple[Array, Array, Array]:
    """(f, g, n) of a shape, cached for the scalar hot paths (read-only arrays)."""
    out = limb_axes(delta, gamma)
    for v in out:
        v.setflags(write=False)
    return out


@lru_cache(maxsize=512)
def _triangle(side: float) -> Array:
    out = triangle_points(side)
    out.setflags(write=False)
    return out


def _unchecked_pose(design: Design, z: Array, psi: Array, theta: Array) -> Array:
    x, y, phi = parasitic_motion(design.a, design.b, design.delta, psi, theta)
    return np.stack(np.broadcast_arrays(x, y, z, psi, theta, phi), axis=-1)


def limb_points(design: Design, pose: ArrayLike) -> Array:
    """World positions a_i of the MP joints for ``pose`` (..., 6), returned as (..., 3, 3)."""
    pose = np.asarray(pose, dtype=float)
    rot = euler_zyx(pose[..., 3], pose[..., 4], pose[..., 5])
    return pose[..., None, :3] + np.einsum("...jk,ik->...ij", rot, _triangle(design.a))


def _limb_offsets(design: Design, pose: ArrayLike) -> Array:
    return limb_points(design, pose) - _triangle(design.b)


def pose_feasibility(design: Design, pose: ArrayLike) -> tuple[Array, list[str]]:
    """Mask of assemblable poses (..., ) and the reasons for the first infeasible ones.

    Checks that the pose is finite (delta = 0 has no solution in (z, psi, theta)), that every
    limb-plane constraint holds, and that the passive strokes satisfy ``|d_i| <= passive_stroke``.
    """
    pose = np.asarray(pose, dtype=float)
    finite = np.all(np.isfinite(pose), axis=-1)
    with np.errstate(invalid="ignore"):
        _, g, n = _axes(design.delta, design.gamma)
        off = _limb_offsets(design, np.where(finite[..., None], pose, 0.0))
        d = np.einsum("...ij,ij->...i", off, g)
        plane = np.einsum("...ij,ij->...i", off, n)
    stroke_ok = np.all(np.abs(d) <= design.passive_stroke, axis=-1)
    plane_ok = np.all(np.abs(plane) <= 1e-9 * max(design.a, design.b), axis=-1)
    ok = finite & stroke_ok & plane_ok
    reasons: list[str] = []
    if not np.all(finite):
        reasons.append(
            "delta = 0: the limb planes of limbs 2 and 3 are parallel and (z, psi, theta) are not "
            "coordinates there; use pps_gym.core.singular_shape (x, z, theta)"
        )
    elif not np.all(stroke_ok):
        worst = float(np.max(np.abs(d)))
        reasons.append(
            f"passive prismatic displacement |d_i| = {worst:.4g} m exceeds passive_stroke = "
            f"{design.passive_stroke:.4g} m (design a={design.a:g} m, b={design.b:g} m, "
            f"delta={np.degrees(design.delta):.4g} deg: with a != b the parasitic x grows like 1/sin(delta))"
        )
    elif not np.all(plane_ok):
        reasons.append("limb-plane constraints (eqs. 16-18) are violated: the pose is not assemblable")
    return ok, reasons


def _finish(values: Array, ok: Array, reasons: list[str], return_mask: bool) -> Array | tuple[Array, Array]:
    """Scalar call: raise on infeasible. Batch call: NaN where infeasible, plus the mask on request."""
    if ok.ndim == 0:
        if not bool(ok):
            raise InfeasiblePoseError(reasons[0])
    else:
        values = np.where(ok.reshape(ok.shape + (1,) * (values.ndim - ok.ndim)), values, np.nan)
    return (values, ok) if return_mask else values


@overload
def complete_pose(design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike) -> Array: ...
@overload
def complete_pose(
    design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, *, return_mask: bool
) -> Array | tuple[Array, Array]: ...
def complete_pose(
    design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Full pose [x, y, z, psi, theta, phi] (..., 6) from the independent coordinates.

    ``z`` in metres, ``psi`` and ``theta`` in radians (absolute value below pi/2), broadcast together.
    Scalar calls raise :class:`InfeasiblePoseError` for an infeasible pose; batch calls put NaN
    there and, with ``return_mask=True``, also return the boolean mask of feasible entries.
    """
    z, psi, theta = _coords(z, psi, theta)
    pose = _unchecked_pose(design, z, psi, theta)
    ok, reasons = pose_feasibility(design, pose)
    return _finish(pose, ok, reasons, return_mask)


def _project(design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, axis: str, return_mask: bool):
    z, psi, theta = _coords(z, psi, theta)
    pose = _unchecked_pose(design, z, psi, theta)
    ok, reasons = pose_feasibility(design, pose)
    f, g, _ = limb_axes(design.delta, design.gamma)
    with np.errstate(invalid="ignore"):
        values = np.einsum("...ij,ij->...i", _limb_offsets(design, pose), f if axis == "f" else g)
    return _finish(values, ok, reasons, return_mask)


def inverse_position(
    design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Actuator inputs l_i = (a_i - b_i) . f_i in metres, (..., 3): distance of the joint along f_i from B_i."""
    return _project(design, z, psi, theta, "f", return_mask)


def passive_displacement(
    design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Passive prismatic displacements d_i = (a_i - b_i) . g_i in metres, (..., 3)."""
    return _project(design, z, psi, theta, "g", return_mask)


def joint_coordinates(design: Design, pose: ArrayLike) -> tuple[Array, Array]:
    """Actuator inputs l_i = (a_i - b_i) . f_i and passive displacements d_i = (a_i - b_i) . g_i, metres,
    each (..., 3), of a full ``pose`` (..., 6) as it is (no feasibility check: a simulator writing its
    joints takes the pose it was given)."""
    f, g, _ = limb_axes(design.delta, design.gamma)
    off = _limb_offsets(design, pose)
    return np.einsum("...ij,ij->...i", off, f), np.einsum("...ij,ij->...i", off, g)


def _pose_rates(a: ArrayLike, delta: ArrayLike, psi: Array, theta: Array, phi: Array) -> tuple[Array, Array, Array]:
    """d(pose)/dq (..., 6, 3), MP-frame-to-world offsets r_i (..., 3, 3) and joint velocities (..., 3, 3, 3).

    Joint velocities are d a_i / d q with axes (limb, xyz, q). Implicit differentiation of the
    constraints n_i . (dp + omega x r_i) = 0 (r_i = R a'_i): they do not depend on gamma, b or z.
    """
    scalar = np.ndim(delta) == 0 and np.ndim(a) == 0
    n = _axes(float(delta), 0.0)[2] if scalar else constraint_normals(delta)  # type: ignore[arg-type]
    rot = euler_zyx(psi, theta, phi)
    r = np.einsum("...jk,...ik->...ij", rot, _triangle(float(a)) if scalar else triangle_points(a))  # type: ignore[arg-type]
    e = euler_rate_matrix(psi, theta, phi)
    m = cross3(r, n)
    n = np.broadcast_to(n, m.shape)
    me = np.einsum("...ij,...jk->...ik", m, e)  # (limb, [psi, theta, phi])
    # unknowns u = (x, y, phi), knowns q = (z, psi, theta); n has no z component
    a_u = np.concatenate([n[..., :2], me[..., 2:3]], axis=-1)
    a_q = np.concatenate([np.zeros_like(n[..., :1]), me[..., :2]], axis=-1)
    du = -solve3(a_u, a_q)  # rows x, y, phi
    shape = du.shape[:-2]
    eye = np.broadcast_to(np.eye(3), (*shape, 3, 3))
    t = np.stack([du[..., 0, :], du[..., 1, :], eye[..., 0, :], eye[..., 1, :], eye[..., 2, :], du[..., 2, :]], axis=-2)
    omega = np.einsum("...ij,...jk->...ik", e, t[..., 3:, :])  # (xyz, q)
    lin = t[..., :3, :]
    # d a_i / d q_k = lin_k + omega_k x r_i, with axes (limb, xyz, q)
    w = np.swapaxes(omega, -1, -2)[..., None, :, :]  # (1 limb, q, xyz)
    vel = lin[..., None, :, :] + np.swapaxes(cross3(w, r[..., :, None, :]), -1, -2)
    return t, r, vel


def actuator_jacobian_from(vel: Array, f: Array) -> Array:
    """J[..., i, k] = f_i . d a_i / d q_k from joint velocities (..., 3, 3, 3) and axes (..., 3, 3)."""
    return (
        f[..., :, 0, None] * vel[..., :, 0, :]
        + f[..., :, 1, None] * vel[..., :, 1, :]
        + f[..., :, 2, None] * vel[..., :, 2, :]
    )


def jacobian(
    design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Actuated Jacobian J = dl / d(z, psi, theta), (..., 3, 3), analytic.

    Column 0 is dimensionless (m/m), columns 1 and 2 are in m/rad. Infeasible poses behave as in
    :func:`complete_pose`.
    """
    z, psi, theta = _coords(z, psi, theta)
    pose = _unchecked_pose(design, z, psi, theta)
    ok, reasons = pose_feasibility(design, pose)
    f = limb_axes(design.delta, design.gamma)[0]
    with np.errstate(invalid="ignore", divide="ignore"):
        _, _, vel = _pose_rates(design.a, design.delta, psi, theta, pose[..., 5])
        jac = actuator_jacobian_from(vel, f)
    return _finish(jac, ok, reasons, return_mask)


def twist_jacobian(
    design: Design, z: ArrayLike, psi: ArrayLike, theta: ArrayLike, *, return_mask: bool = False
) -> Array | tuple[Array, Array]:
    """Twist of the MP per unit dq, (..., 6, 3): rows (velocity of the MP centre; angular velocity)."""
    z, psi, theta = _coords(z, psi, theta)
    pose = _unchecked_pose(design, z, psi, theta)
    ok, reasons = pose_feasibility(design, pose)
    with np.errstate(invalid="ignore", divide="ignore"):
        t, _, _ = _pose_rates(design.a, design.delta, psi, theta, pose[..., 5])
        e = euler_rate_matrix(psi, theta, pose[..., 5])
        twist = np.concatenate([t[..., :3, :], e @ t[..., 3:, :]], axis=-2)
    return _finish(twist, ok, reasons, return_mask)


def forward_position(
    design: Design, l: ArrayLike, guess: ArrayLike | None = None, *, tol: float = 1e-12, max_iter: int = 60
) -> Array:
    """Pose [x, y, z, psi, theta, phi] (6,) that produces actuator inputs ``l`` (3,), metres.

    Damped Newton iteration on (z, psi, theta) with the analytic Jacobian. With ``guess`` (a full
    pose (6,) or (z, psi, theta)) it returns the assembly reached from the guess (use the previous
    pose when tracking). Without one it starts from the level pose at the height matching the mean
    input; if that fails, from a 3 x 3 grid of tilts, returning the least tilted assembly found.
    A stalled iteration retries along the straight path of inputs from its start to ``l``
    (continuation). Several assemblies can exist for large tilts: pass a guess to pick one.
    Raises :class:`InfeasiblePoseError` at singular shapes (delta = 0 or gamma = 0), when no
    assembly exists near the guess, or when the iteration does not converge to ``tol`` metres.
    """
    l = np.asarray(l, dtype=float)
    if l.shape != (3,):
        raise ValueError(f"l must have shape (3,) (one input per actuator, metres), got shape {l.shape}")
    check_finite("l", l)
    if design.delta == 0.0 or design.gamma == 0.0:
        raise InfeasiblePoseError(
            f"forward position is not unique at the singular shape delta={design.delta:g}, gamma={design.gamma:g} rad"
        )
    if guess is None:
        level = np.asarray(_project(design, 0.0, 0.0, 0.0, "f", False)) if _level_ok(design) else None
        z0 = float(np.mean(l - level)) / np.sin(design.gamma) if level is not None else 0.0
        starts = [np.array([z0, p, t]) for p in (0.0, -0.2, 0.2) for t in (0.0, -0.2, 0.2)]
    else:
        g = np.asarray(guess, dtype=float)
        if g.shape == (6,):
            starts = [g[2:5].copy()]
        elif g.shape == (3,):
            starts = [g.copy()]
        else:
            raise ValueError(f"guess must have shape (6,) (a pose) or (3,) (z, psi, theta), got {g.shape}")
        check_finite("guess", starts[0])
        if _inputs_at(design, starts[0]) is None:
            raise InfeasiblePoseError(f"the guess {starts[0]} is not an assemblable pose")
    scale = max(design.a, design.b, float(np.max(np.abs(l))), 1e-3)
    found = [q for q in [_solve_from(design, l, starts[0], tol * scale, max_iter)] if q is not None]
    if not found:
        found = [q for q in (_solve_from(design, l, q0, tol * scale, max_iter) for q0 in starts[1:]) if q is not None]
    if found:
        best = min(found, key=lambda q: float(np.hypot(q[1], q[2])))
        pose = _unchecked_pose(design, np.asarray(best[0]), np.asarray(best[1]), np.asarray(best[2]))
        ok, reasons = pose_feasibility(design, pose)
        if not bool(ok):
            raise InfeasiblePoseError(reasons[0])
        return pose
    raise InfeasiblePoseError(
        f"forward position did not converge for l={l}: no assembly near the guess, or inputs out of reach"
    )


def _solve_from(design: Design, l: Array, q: Array, tol: float, max_iter: int) -> Array | None:
    """Newton from q, then continuation in 8 and 64 steps from the inputs at q; None on failure."""
    start = _inputs_at(design, q)
    if start is None:
        return None
    for n_steps in (1, 8, 64):
        qk: Array | None = q
        for t in np.linspace(0.0, 1.0, n_steps + 1)[1:]:
            assert qk is not None
            qk = _newton(design, start[0] + t * (l - start[0]), qk, tol if t == 1.0 else 1e3 * tol, max_iter)
            if qk is None:
                break
        if qk is not None:
            return qk
    return None


def _inputs_at(design: Design, q: Array) -> tuple[Array, Array] | None:
    """Actuator inputs and pose at q = (z, psi, theta), or None if q is not assemblable."""
    if abs(q[1]) >= 1.2 or abs(q[2]) >= 1.2:
        return None
    pose = _unchecked_pose(design, np.asarray(q[0]), np.asarray(q[1]), np.asarray(q[2]))
    if not np.all(np.isfinite(pose)):
        return None
    f, g, _ = _axes(design.delta, design.gamma)
    rot = euler_zyx(pose[3], pose[4], pose[5])
    off = pose[:3] + _triangle(design.a) @ rot.T - _triangle(design.b)
    if np.any(np.abs(np.einsum("ij,ij->i", off, g)) > design.passive_stroke):
        return None
    return np.einsum("ij,ij->i", off, f), pose


def _jacobian_at(design: Design, pose: Array) -> Array:
    """Actuated Jacobian at an assemblable pose, without the public function's checks."""
    _, _, vel = _pose_rates(design.a, design.delta, pose[3], pose[4], pose[5])
    return actuator_jacobian_from(vel, _axes(design.delta, design.gamma)[0])


def _newton(design: Design, target: Array, q: Array, tol: float, max_iter: int) -> Array | None:
    """Damped Newton on (z, psi, theta) to inputs ``target``; None when it stalls."""
    res = _inputs_at(design, q)
    if res is None:
        return None
    err, pose = res[0] - target, res[1]
    for _ in range(max_iter):
        if np.max(np.abs(err)) <= tol:
            return q
        try:
            step = np.linalg.solve(_jacobian_at(design, pose), -err)
        except np.linalg.LinAlgError:
            return None
        lam = 1.0
        for _ in range(30):
            trial = q + lam * step
            res = _inputs_at(design, trial)
            if res is not None and np.linalg.norm(res[0] - target) < np.linalg.norm(err):
                q, err, pose = trial, res[0] - target, res[1]
                break
            lam *= 0.5
        else:
            return None
    return q if np.max(np.abs(err)) <= tol else None


def _level_ok(design: Design) -> bool:
    pose = _unchecked_pose(design, np.asarray(0.0), np.asarray(0.0), np.asarray(0.0))
    return bool(pose_feasibility(design, pose)[0])


def tool_point(design: Design, q: ArrayLike, tool: ArrayLike) -> Array:
    """World position (3,) of the point ``tool`` (MP frame, m) at q = (z, psi, theta)."""
    q = np.asarray(q, dtype=float)
    pose = np.asarray(complete_pose(design, q[0], q[1], q[2]))
    return pose[:3] + euler_zyx(pose[3], pose[4], pose[5]) @ np.asarray(tool, dtype=float)


def tool_inverse(
    design: Design, tool: ArrayLike, target: ArrayLike, guess: ArrayLike | None = None, *, tol: float = 1e-10
) -> Array:
    """q = (z, psi, theta) that puts the MP-frame point ``tool`` (m) at the world ``target`` (m).

    The 3-PPS controls three coordinates, so a tool point such as a peg tip can be placed anywhere
    in reach: its lateral position is reached by tilting. Newton iteration from ``guess`` (default
    level at the target height); raises :class:`InfeasiblePoseError` when it does not converge or would
    tilt to +-pi/2.
    """
    tool, target = np.asarray(tool, dtype=float), np.asarray(target, dtype=float)
    for name, v in (("tool", tool), ("target", target)):
        if v.shape != (3,):
            raise ValueError(f"{name} must have shape (3,) (metres), got {v.shape}")
        check_finite(name, v)
    q = np.array([target[2] - tool[2], 0.0, 0.0]) if guess is None else np.asarray(guess, dtype=float).copy()
    for _ in range(50):
        pose = np.asarray(complete_pose(design, q[0], q[1], q[2]))
        rot = euler_zyx(pose[3], pose[4], pose[5])
        err = pose[:3] + rot @ tool - target
        if np.max(np.abs(err)) <= tol:
            return q
        t = np.asarray(twist_jacobian(design, q[0], q[1], q[2]))
        arm = rot @ tool
        jac = t[:3] + np.cross(t[3:].T, arm).T
        step = np.linalg.solve(jac, -err)
        scale = min(1.0, 0.2 / max(float(np.max(np.abs(step[1:]))), 1e-12))
        q = q + scale * step
        if np.max(np.abs(q[1:])) >= _ANGLE_LIMIT:  # the iteration left the coordinates' domain
            break
    raise InfeasiblePoseError(f"no pose puts the tool point {tool} at {target}")

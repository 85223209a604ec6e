"""Validation of an engine's model against the analytic core; ``python -m pps_gym.sim.validate [--engine E]``.

Each ``check_*`` function runs one experiment of the validation (pose, compliance, shape sweep, guard,
determinism) and returns its raw
numbers; the tests assert on them and :func:`main` writes a Markdown report with plots.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..core import (
    Design,
    InfeasiblePoseError,
    cartesian_compliance,
    forward_position,
    inverse_position,
    limb_axes,
    limb_points,
)
from ..core.rotations import euler_zyx, small_rotation
from .config import SimConfig
from .engine import ENGINES, cell_class, make_cell
from .fixtures import FixtureSpec, HoleSpec

Array = np.ndarray
SETTLE_STEPS = 1500
ENGINE_NAMES = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}
#: the largest relative error of a compared compliance term each engine's model is held to: PyBullet's loops
#: close by its solver's iterations (3.0 % off near the singular shapes), MuJoCo's by stiff equality constraints
COMPLIANCE_TARGET = {"pybullet": 0.05, "mujoco": 0.01}


def displacement(pose: Array, ref: Array, offset: Array | None = None) -> Array:
    """Small twist (dp of a body point; dtheta) from pose ``ref`` to ``pose``; ``offset`` is the point
    relative to the MP centre in the MP frame of ``ref`` (default the centre)."""
    r1, r0 = euler_zyx(*pose[3:]), euler_zyx(*ref[3:])
    off = np.zeros(3) if offset is None else offset
    dp = (pose[:3] + r1 @ off) - (ref[:3] + r0 @ off)
    return np.concatenate([dp, small_rotation(r1, r0)])


def gravity_wrench(design: Design, pose: Array, config: SimConfig) -> tuple[Array, Array]:
    """Weight of the MP and of the limb links as a wrench (F; M about the MP centre) on the MP.

    A limb link that moves with l_i adds its weight along f_i to the actuator, one that moves with d_i
    adds its weight along g_i (n_i is horizontal): by virtual work both act like the force
    (Q_l f_i + Q_d g_i) at A_i.
    """
    g = np.array([0.0, 0.0, config.gravity])
    f, gg, _ = limb_axes(design.delta, design.gamma)
    pts = limb_points(design, pose)
    m_l = config.carriage_mass + config.constraint_link_mass + config.slider_mass
    force = config.mp_mass * g
    moment = np.zeros(3)
    for i in range(3):
        fi = m_l * (g @ f[i]) * f[i] + config.slider_mass * (g @ gg[i]) * gg[i]
        force = force + fi
        moment = moment + np.cross(pts[i] - pose[:3], fi)
    return force, moment


def mechanism(
    engine: str, design: Design, config: SimConfig | None = None, home: tuple[float, float, float] = (0.3, 0.0, 0.0)
) -> Any:
    """The bare mechanism of ``design`` (no tool, no settling) in ``engine``: what every experiment drives."""
    return cell_class(engine).bare(design, config, home)


def _settle(sim: Any, steps: int = SETTLE_STEPS) -> Array:
    sim.step(steps)
    return sim.platform_pose()


def check_pose(n: int = 50, seed: int = 0, gamma: float = math.pi / 2, engine: str = "pybullet") -> dict[str, Any]:
    """Experiment 1: settled pose vs ``forward_position`` without gravity, and vs model pose plus
    compliance times the weight with gravity, for ``n`` random inputs and shapes."""
    rng = np.random.default_rng(seed)
    base = Design(0.125, 0.125, math.pi / 3, gamma)
    out: dict[str, Any] = {"pos_err": [], "ang_err": [], "grav_err": [], "grav_disp": [], "deltas": []}
    sims = {gz: mechanism(engine, base, SimConfig(gravity=gz)) for gz in (0.0, -9.81)}
    try:
        for _ in range(n):
            delta = rng.uniform(math.radians(5), math.radians(90))
            q = np.array([rng.uniform(0.28, 0.32), *rng.uniform(-math.radians(2), math.radians(2), 2)])
            design = base.with_shape(delta=delta)
            l = np.asarray(inverse_position(design, *q))
            for gz, sim in sims.items():
                sim.reset()
                sim.set_shape(delta)
                sim.step(int(abs(delta - base.delta) / sim.config.shape_speed_limit / sim.config.dt) + 50)
                sim.set_actuator_targets(l)
                pose = _settle(sim)
                model = forward_position(design.with_shape(delta=sim.shape_angle()), l, guess=q)
                if gz == 0.0:
                    err = displacement(pose, model)
                    out["pos_err"].append(float(np.max(np.abs(err[:3]))))
                    out["ang_err"].append(float(np.degrees(np.max(np.abs(err[3:])))))
                else:
                    d_now = design.with_shape(delta=sim.shape_angle())
                    force, moment = gravity_wrench(d_now, model, sim.config)
                    c = cartesian_compliance(d_now, model, sim.config.k_actuator, sim.config.k_constraint)
                    predicted = c @ np.concatenate([force, moment])
                    measured = displacement(pose, model)
                    out["grav_err"].append(float(np.max(np.abs(measured[:3] - predicted[:3]))))
                    out["grav_disp"].append(float(np.max(np.abs(measured[:3]))))
            out["deltas"].append(float(delta))
    finally:
        for sim in sims.values():
            sim.close()
    return out


def check_compliance(
    gammas_deg: Sequence[float] = (90, 60),
    deltas_deg: Sequence[float] = (60, 30, 10, 5),
    below: float = 0.1,
    target_disp: float = 2e-5,
    engine: str = "pybullet",
) -> list[dict[str, Any]]:
    """Experiment 2: diagonal compliance from settled displacements under small forces and moments at
    the MP centre and at a point ``below`` m under it, against ``cartesian_compliance``. Each load is sized to
    displace about ``target_disp`` (m or rad): the 6x6 model is linear, and near the singular shapes a larger
    load moves the geometry it acts through (at gamma 60, delta 5 deg, the z term below the MP came out 3.3 %
    above the model at 0.2 mm in both engines, 0.8 % at 0.05 mm and 0.2 % at 0.01 mm in MuJoCo's)."""
    rows = []
    for g in gammas_deg:
        for dd in deltas_deg:
            design = Design.from_degrees(0.125, 0.125, dd, g)
            with mechanism(engine, design, SimConfig(gravity=0.0)) as sim:
                ref = _settle(sim, 10)
                for label, offset in (("centre", np.zeros(3)), ("below", np.array([0.0, 0.0, -below]))):
                    point = ref[:3] + euler_zyx(*ref[3:]) @ offset
                    model = cartesian_compliance(design, ref, sim.config.k_actuator, sim.config.k_constraint, point)
                    diag_model = np.diag(model)
                    diag_sim = np.empty(6)
                    for i in range(6):
                        amp = target_disp / diag_model[i]
                        w = np.zeros(6)
                        w[i] = amp
                        sim.reset()
                        sim.apply_external_wrench(w[:3], w[3:], point)
                        pose = _settle(sim)
                        sim.clear_external_wrench()
                        diag_sim[i] = displacement(pose, ref, offset)[i] / amp
                    rows.append({"gamma": g, "delta": dd, "point": label, "model": diag_model, "sim": diag_sim})
    return rows


def compared_terms(row: dict[str, Any]) -> Array:
    """Mask of the diagonal terms compared: above 1 % of the largest of their own block (m/N or rad/(N m))."""
    m = row["model"]
    mask = np.zeros(6, dtype=bool)
    for block in (slice(0, 3), slice(3, 6)):
        mask[block] = m[block] > 0.01 * m[block].max()
    return mask


def check_shape_sweep(
    low_deg: float = 2.0, gamma: float = math.pi / 2, sample_every: int = 20, engine: str = "pybullet"
) -> dict[str, Any]:
    """Experiment 3: sweep delta 60 -> low -> 60 deg at the R speed limit while the actuators hold."""
    design = Design(0.125, 0.125, math.pi / 3, gamma)
    home = (0.3, math.radians(1.0), math.radians(-1.0))
    out: dict[str, Any] = {"t": [], "delta": [], "closure": [], "pose_err": [], "finite": True}
    with mechanism(engine, design, SimConfig(gravity=0.0), home=home) as sim:
        l = sim.home_inputs
        guess = sim.home_pose
        step = 0
        for target in (math.radians(low_deg), design.delta):
            sim.set_shape(target)
            # each leg from where the shape is now (the return leg too), plus 0.2 s to settle
            travel = abs(sim.shape_angle() - target) / sim.config.shape_speed_limit
            n = int((travel + 0.2) / sim.config.dt)
            for _ in range(n // sample_every):
                sim.step(sample_every)
                step += sample_every
                h = sim.health()
                out["finite"] &= h.finite
                d_now = sim.shape_angle()
                model = forward_position(design.with_shape(delta=d_now), l, guess=guess)
                guess = model
                out["t"].append(step * sim.config.dt)
                out["delta"].append(d_now)
                out["closure"].append(h.closure_error)
                out["pose_err"].append(float(np.max(np.abs(sim.platform_pose()[:3] - model[:3]))))
    return out


def _until_flagged(sim: Any, command: Any, onset: Any, max_steps: int, grace: int = 3) -> dict[str, Any]:
    """Step until the guard fails, then reset; ``command(k)`` runs before physics step k and
    ``onset()`` says whether the independent criterion sees the jam yet. When the guard flags first,
    up to ``grace`` more steps look for the criterion's onset (so that a guard a step ahead of the
    model is measured as such, not as a miss)."""
    first, flagged = None, None
    health = sim.health()
    for k in range(1, max_steps):
        command(k)
        sim.step(1)
        if first is None and onset():
            first = k
        if flagged is None:
            health = sim.health()
            if not health.ok:
                flagged = k
        if flagged is not None and (first is not None or k >= flagged + grace):
            break
    sim.reset()
    sim.step(5)
    return {
        "onset": first,
        "flagged_step": flagged,
        "reason": health.reason,
        "finite": health.finite,
        "recovered": sim.health().ok,
    }


def check_guard(engine: str = "pybullet") -> dict[str, Any]:
    """Experiment 4: jams are flagged within a step or two, the state stays finite, reset recovers."""
    out: dict[str, Any] = {}
    design = Design.from_degrees(0.125, 0.125, 60, 90)
    # (a) conflicting targets: the servos drive (at their speed limit) towards inputs that need a tilt
    # beyond the spherical joints' range; the model says when that happens
    with mechanism(engine, design) as sim:
        sim.set_actuator_targets([0.20, 0.40, 0.40])
        guess = [sim.home_pose]

        def beyond_range() -> bool:
            try:
                guess[0] = forward_position(design, sim.servo_positions(), guess=guess[0])
            except (InfeasiblePoseError, np.linalg.LinAlgError):  # no assembly for these inputs
                return True
            return math.acos(min(1.0, float(euler_zyx(*guess[0][3:])[2, 2]))) > sim.config.spherical_range

        run = _until_flagged(sim, lambda k: None, beyond_range, 3000)
    out["conflict"] = {"model_step": run.pop("onset"), **run}
    out["conflict_recovered"] = run["recovered"]
    # (b) an actuator ramped (1 mm per step) into its hard limit
    with mechanism(engine, design) as sim:
        hi = sim.config.actuator_range[1]
        target = [sim.home_inputs.copy()]

        def ramp(k: int) -> None:
            target[0] = np.minimum(target[0] + 1e-3, hi)
            sim.set_actuator_targets(target[0])

        run = _until_flagged(
            sim, ramp, lambda: bool(np.max(sim.servo_positions()) >= hi - sim.config.limit_margin), 4000
        )
    out["limit"] = {"reached_step": run.pop("onset"), **run}
    out["limit_recovered"] = run["recovered"]
    # (c) delta -> 0 with a != b: the passive joints run into their stroke
    jam = Design(0.12, 0.125, math.pi / 3, math.pi / 2, passive_stroke=0.02)
    with mechanism(engine, jam) as sim:
        sim.set_shape(0.0)

        def no_assembly() -> bool:
            d_now = sim.shape_angle()
            if d_now <= 0:
                return True
            try:
                forward_position(jam.with_shape(delta=d_now), sim.home_inputs, guess=sim.home_pose)
            except (InfeasiblePoseError, np.linalg.LinAlgError):  # no assembly at this shape
                return True
            return False

        run = _until_flagged(sim, lambda k: None, no_assembly, 4000)
    out["shape_jam"] = {"model_infeasible_step": run.pop("onset"), **run}
    out["shape_jam_recovered"] = run["recovered"]
    return out


def _trajectory(sim: Any, rng: np.random.Generator, n: int = 300) -> Array:
    rows = []
    l0 = sim.home_inputs
    for k in range(n):
        if k % 50 == 0:
            sim.set_actuator_targets(l0 + rng.uniform(-0.005, 0.005, 3))
        if k == 100:
            sim.set_shape(0.6)
        if k == 150:
            sim.apply_external_wrench([1.0, -2.0, 0.5], [0.0, 0.05, 0.0])
        sim.step(2)
        rows.append(np.concatenate([sim.platform_pose(), sim.actuator_positions(), [sim.shape_angle()]]))
    sim.clear_external_wrench()
    return np.array(rows)


def check_penetration(engine: str = "pybullet", side: float = 8.0, down: float = 20.0) -> dict[str, float]:
    """Experiment 6: the tool 5 mm into the task's hole (0.5 mm diametral clearance), its side at the wall, pushed
    at its tip by ``side`` N into the wall and ``down`` N down for 1 s: how deep it sinks into the wall (mm), the
    deepest contact point over the last 0.2 s (steady) and over the whole push (peak), and the wall's force (N)."""
    cell = make_cell(engine, Design.from_degrees(0.125, 0.125, 60, 60), scenery=False)
    try:
        cell.add_fixture("hole", FixtureSpec.of_hole(cell.tool_spec.width, HoleSpec(clearance=5e-4)))
        cell.reset()
        tip, _ = cell.tool_tip()
        gap = 0.5 * 5e-4  # the peg's +x face at the hole's +x wall: the push holds it there
        cell.place_fixture("hole", tip + np.array([-gap, 0.0, 0.005]))
        cell.refresh_contacts()
        cell.apply_external_wrench([side, 0.0, -down], point=tip)
        depths = []
        for _ in range(500):  # 1 s of 2 ms steps
            cell.step(1)
            depths.append(max([-c.distance for c in cell.contacts("hole")] + [0.0]))
        wall = float(-cell.contact_wrench("hole")[0])  # N: the wall's push back along -x
    finally:
        cell.close()
    steady, peak = 1e3 * max(depths[-100:]), 1e3 * max(depths)
    return {"steady_mm": steady, "peak_mm": peak, "side_n": side, "down_n": down, "wall_n": wall}


def check_determinism(seed: int = 3, engine: str = "pybullet") -> dict[str, bool]:
    """Experiment 5: same commands give bit-identical runs, across instances and after reset."""
    design = Design.from_degrees(0.125, 0.125, 60, 90)
    with mechanism(engine, design) as a, mechanism(engine, design) as b:
        ta = _trajectory(a, np.random.default_rng(seed))
        tb = _trajectory(b, np.random.default_rng(seed))
        a.reset()
        ta2 = _trajectory(a, np.random.default_rng(seed))
        # interleaved: stepping b with other commands between a's steps must not change a
        a.reset()
        b.reset()
        rng_a, rng_b = np.random.default_rng(seed), np.random.default_rng(seed + 1)
        rows = []
        l0 = a.home_inputs
        for k in range(300):
            if k % 50 == 0:
                a.set_actuator_targets(l0 + rng_a.uniform(-0.005, 0.005, 3))
                b.set_actuator_targets(l0 + rng_b.uniform(-0.01, 0.01, 3))
            if k == 100:
                a.set_shape(0.6)
                b.set_shape(0.2)
            if k == 150:
                a.apply_external_wrench([1.0, -2.0, 0.5], [0.0, 0.05, 0.0])
            a.step(2)
            b.step(3)
            rows.append(np.concatenate([a.platform_pose(), a.actuator_positions(), [a.shape_angle()]]))
        a.clear_external_wrench()
        ti = np.array(rows)
    return {
        "two_instances_identical": bool(np.array_equal(ta, tb)),
        "reset_replay_identical": bool(np.array_equal(ta, ta2)),
        "interleaved_identical": bool(np.array_equal(ta, ti)),
        "moved": bool(np.ptp(ta[:, 2]) > 1e-4),
    }


def _plot_compliance(path: Path, rows: list[dict[str, Any]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = ["x", "y", "z", "rx", "ry", "rz"]
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), dpi=100, sharex=True)
    for ax, (g, point) in zip(
        axes.ravel(), [(90, "centre"), (90, "below"), (60, "centre"), (60, "below")], strict=True
    ):
        sel = [r for r in rows if r["gamma"] == g and r["point"] == point]
        deltas = [r["delta"] for r in sel]
        for i, name in enumerate(names):
            ax.semilogy(deltas, [r["model"][i] for r in sel], "-", color=f"C{i}", label=f"{name} model")
            ax.semilogy(deltas, [r["sim"][i] for r in sel], "o", color=f"C{i}", label=f"{name} sim")
        ax.set_title(f"gamma = {g} deg, point: {point}", fontsize=9)
        ax.set_xlabel("delta (deg)")
        ax.set_ylabel("diagonal compliance (m/N, rad/(N m))")
        ax.grid(True, which="both", lw=0.3)
    axes[0, 0].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _plot_sweep(path: Path, sweep: dict[str, Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(7, 6), dpi=100, sharex=True)
    ax[0].plot(sweep["t"], np.degrees(sweep["delta"]))
    ax[0].set_ylabel("delta (deg)")
    ax[1].semilogy(sweep["t"], np.maximum(sweep["closure"], 1e-12))
    ax[1].set_ylabel("loop closure error (m)")
    ax[2].semilogy(sweep["t"], np.maximum(sweep["pose_err"], 1e-12))
    ax[2].set_ylabel("|pose - model| (m)")
    ax[2].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


@dataclass(frozen=True)
class Validation:
    """The experiments' results: poses per gamma (deg), compliance rows, the shape sweep, the guard
    runs, the determinism checks, and the run's wall time (s)."""

    cases: int
    poses: dict[int, dict[str, Any]]
    compliance: list[dict[str, Any]]
    sweep: dict[str, Any]
    guard: dict[str, Any]
    determinism: dict[str, bool]
    seconds: float
    engine: str = "pybullet"
    penetration: dict[str, float] | None = None

    @property
    def worst_compliance_error(self) -> float:
        """Largest relative error of a compared diagonal compliance term, sim against model."""
        rows = self.compliance
        return max(float(np.max(np.abs(r["sim"][compared_terms(r)] / r["model"][compared_terms(r)] - 1))) for r in rows)


def run_experiments(cases: int = 50, engine: str = "pybullet") -> Validation:
    """Every experiment (pose with ``cases`` random inputs per gamma, compliance, sweep, guard, determinism)."""
    t0 = time.perf_counter()
    poses = {g: check_pose(cases, gamma=math.radians(g), engine=engine) for g in (90, 60)}
    comp = check_compliance(engine=engine)
    sweep = check_shape_sweep(engine=engine)
    guard = check_guard(engine)
    det = check_determinism(engine=engine)
    contact = check_penetration(engine)
    return Validation(cases, poses, comp, sweep, guard, det, time.perf_counter() - t0, engine, contact)


def _pose_and_compliance_sections(v: Validation, out: Path) -> list[str]:
    worst = v.worst_compliance_error
    lines = [
        f"# The {ENGINE_NAMES[v.engine]} model versus the analytic core",
        "",
        f"`python -m pps_gym.sim.validate --engine {v.engine} --out {out}` ({v.seconds:.0f} s). Default SimConfig:",
        f"{SimConfig()}.",
        "",
        "## 1. Pose",
        f"{v.cases} random actuator inputs (z in [0.28, 0.32] m, tilts within +-2 deg) and shapes",
        "delta in [5, 90] deg reached through the shape actuator, per gamma:",
        "",
        "| gamma (deg) | no gravity: worst position error (mm) | worst angle error (deg) | gravity: worst error"
        " against model + C w (mm) | largest gravity displacement (mm) |",
        "|---|---|---|---|---|",
        *[
            f"| {g} | {max(p['pos_err']) * 1e3:.2e} | {max(p['ang_err']):.2e} | {max(p['grav_err']) * 1e3:.2e} |"
            f" {max(p['grav_disp']) * 1e3:.3f} |"
            for g, p in v.poses.items()
        ],
        "",
        "Targets: 0.1 mm and 0.01 deg without gravity, 0.2 mm with gravity (w: the MP and limb-link weights).",
        "",
        "## 2. Compliance (diagonal terms, sim / model)",
        f"Worst relative error over the compared terms: {worst * 100:.2f} % (target"
        f" {COMPLIANCE_TARGET[v.engine] * 100:g} %). Terms compared: those above",
        "1 % of the largest of their block (translation m/N, rotation rad/(N m)); each load displaces about",
        "0.02 mm or 0.02 mrad (the model is linear: near the singular shapes a larger load moves the geometry it",
        "acts through).",
        "",
        "| gamma | delta | point | sim / model (x, y, z, rx, ry, rz; - = not compared) |",
        "|---|---|---|---|",
    ]
    for r in v.compliance:
        mask = compared_terms(r)
        ratio = ", ".join(f"{s / m:.4f}" if k else "-" for s, m, k in zip(r["sim"], r["model"], mask, strict=True))
        lines.append(f"| {r['gamma']} | {r['delta']} | {r['point']} | {ratio} |")
    return lines


def _sweep_guard_determinism_sections(v: Validation) -> list[str]:
    sweep, guard, det = v.sweep, v.guard, v.determinism
    return [
        "",
        "![compliance](compliance.png)",
        "",
        "## 3. Shape sweep 60 -> 2 -> 60 deg at the R speed limit, actuators holding",
        f"Max loop-closure error {max(sweep['closure']) * 1e3:.2e} mm (target 0.5 mm), max |pose - model|",
        f"{max(sweep['pose_err']) * 1e3:.3f} mm (target 0.5 mm), state finite: {sweep['finite']}.",
        "",
        "![sweep](shape_sweep.png)",
        "",
        "## 4. Guard",
        f"- conflicting targets: the model passes the spherical range at step {guard['conflict']['model_step']},"
        f" the guard flags step {guard['conflict']['flagged_step']} ({guard['conflict']['reason']}), finite"
        f" {guard['conflict']['finite']}, recovered after reset: {guard['conflict_recovered']};",
        f"- actuators ramped into their limit: within the margin at step {guard['limit']['reached_step']}, flagged at"
        f" step {guard['limit']['flagged_step']} ({guard['limit']['reason']}), recovered: {guard['limit_recovered']};",
        f"- delta -> 0 with a = 0.12 m != b = 0.125 m: the model loses the assembly at step"
        f" {guard['shape_jam']['model_infeasible_step']}, the guard flags step {guard['shape_jam']['flagged_step']}"
        f" ({guard['shape_jam']['reason']}), finite {guard['shape_jam']['finite']}, recovered:"
        f" {guard['shape_jam_recovered']}.",
        "",
        "## 5. Determinism",
        *[f"- {k.replace('_', ' ')}: {v}" for k, v in det.items()],
        "",
        *_penetration_section(v.penetration),
    ]


def _penetration_section(pen: dict[str, float] | None) -> list[str]:
    if pen is None:
        return []
    return [
        "## 6. Contact penetration",
        f"The tool 5 mm into the hole (0.5 mm diametral clearance), pushed at its tip by {pen['side_n']:g} N sideways"
        f" and {pen['down_n']:g} N down for 1 s, its side against the wall (which pushes back {pen['wall_n']:.1f} N):"
        f" deepest contact {pen['steady_mm']:.3f} mm over the last 0.2 s (target 0.05 mm), {pen['peak_mm']:.3f} mm"
        " at any time.",
        "",
    ]


def report_text(v: Validation, out: Path) -> str:
    """``validation.md`` for the results ``v`` written into ``out``."""
    return "\n".join([*_pose_and_compliance_sections(v, out), *_sweep_guard_determinism_sections(v)])


def main(argv: Sequence[str] | None = None) -> int:
    """Run every experiment and write ``OUT/validation.md`` with its plots."""
    parser = argparse.ArgumentParser(prog="python -m pps_gym.sim.validate", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/validation"), help="output folder")
    parser.add_argument("--cases", type=int, default=50, help="random cases of the pose experiment")
    parser.add_argument("--engine", choices=sorted(ENGINES), default="pybullet", help="the engine of the model checked")
    args = parser.parse_args(argv)
    if args.cases < 1:
        parser.error(f"--cases must be >= 1, got {args.cases}")
    args.out.mkdir(parents=True, exist_ok=True)
    v = run_experiments(args.cases, args.engine)
    _plot_compliance(args.out / "compliance.png", v.compliance)
    _plot_sweep(args.out / "shape_sweep.png", v.sweep)
    (args.out / "validation.md").write_text(report_text(v, args.out))
    print(f"wrote {args.out / 'validation.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

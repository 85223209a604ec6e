"""The MuJoCo model of the 3-PPS work cell, built in code (``mujoco.MjSpec``) from the core's design.

The tree is PyBullet's (:mod:`pps_gym.sim.mechanism`), written at the zero configuration (every joint 0):

  limb 1 and the MP: world -slide(f_1 at B_1)-> carriage_1 -slide(n_1)-> constraint_1 -slide(g_1)-> slider_1
                     -ball-> platform (frame at A_1, MP axes) -fixed-> tool (frame at the MP centre)
  limb k in {2, 3}:  world -hinge(z at B_k)-> arm_k -slide(f)-> carriage_k -slide(n)-> constraint_k
                     -slide(g)-> slider_k, closed on the platform at A_k by a site-to-site ``connect``

The carriage's slide is the actuator input l_i. The actuator spring k_a to the moving servo is a ``general``
actuator on it, force = k_a ctrl - k_a l - c_a dl/dt, its control the servo's position plus c_a / k_a
times its speed (so the force is k_a (s - l) + c_a (ds/dt - dl/dt), PyBullet's PD force to the same
anchor); the constraint spring k_c along n_i is the joint's stiffness and damping; the passive sliders'
dampers are joint damping. The shape actuator R holds each arm at its angle with a joint equality whose
target the cell moves at the shape speed limit.

Only the tool collides (``contype``/``conaffinity``); a fixture is a mocap body of boxes (MuJoCo collides a
mesh as its convex hull, so a hole is built from boxes, as in PyBullet).

Solver settings, and why:

- ``implicitfast`` at the env's 2 ms step: the springs' damping is integrated implicitly, stable at any
  k dt^2 / m the SimConfig allows.
- the loop closures and the shape equality: ``LOOP_SOLREF`` "0.004 1" (a time constant of 2 dt, the
  stiffest MuJoCo allows at this step without ``refsafe`` off, critically damped) and ``LOOP_SOLIMP``
  "0.9999 0.9999 0.001" (an impedance near 1: MuJoCo's defaults let the loops open by about 1.5 mm under
  the compliance loads and made the compliance 3-18 times the 6x6 model's, ``benchmarks/mujoco_probe.py``).
- contacts: ``CONTACT_SOLREF`` "0.004 1" and ``CONTACT_SOLIMP`` "0.95 0.99 0.001" (stiffer than the
  defaults: a toy peg in a hole of 4 boxes at 0.5 mm clearance sank 0.10-0.18 mm into a wall with those,
  0.02 mm or less with these),
  elliptic friction cones and the Newton solver, ``ITERATIONS`` iterations.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from ...core import Design, limb_axes, triangle_points
from ..config import SimConfig, ToolSpec

__all__ = ["CONTACT_SOLIMP", "CONTACT_SOLREF", "LOOP_SOLIMP", "LOOP_SOLREF", "ModelIndex", "fixture_body", "mechanism"]

#: the loop closures' and the shape equality's softness (time constant s, damping ratio)
LOOP_SOLREF = (0.004, 1.0)
#: their impedance (dmin, dmax, width m)
LOOP_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
#: the tool's and the fixtures' contact softness
CONTACT_SOLREF = (0.004, 1.0)
#: their contact impedance
CONTACT_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
#: constraint solver iterations per physics step
ITERATIONS = 50
LIMBS = (1, 2, 3)
_SMALL_RADIUS = 0.02  # m: the spheres whose inertia PyBullet gives the limb links
_ARM_HALF = (0.03, 0.03, 0.01)  # m: the arm's box
_PLATFORM_HEIGHT = 0.01  # m: the MP's disc


@dataclass(frozen=True)
class ModelIndex:
    """Names of the model's parts, as MuJoCo looks them up."""

    actuated: tuple[str, ...] = tuple(f"l_{k}" for k in LIMBS)  # the carriages' slides
    constraint: tuple[str, ...] = tuple(f"n_{k}" for k in LIMBS)
    passive: tuple[str, ...] = tuple(f"d_{k}" for k in LIMBS)
    shape: tuple[str, ...] = ("r_2", "r_3")  # arm_2 at -delta, arm_3 at +delta
    loops: tuple[str, ...] = ("loop_2", "loop_3")
    shape_holds: tuple[str, ...] = ("hold_r_2", "hold_r_3")


def _sphere_inertia(mass: float) -> list[float]:
    return [0.4 * mass * _SMALL_RADIUS**2] * 3


def _box_inertia(mass: float, half: tuple[float, float, float]) -> list[float]:
    x, y, z = half
    return [mass / 3 * (y * y + z * z), mass / 3 * (x * x + z * z), mass / 3 * (x * x + y * y)]


def _limb(
    parent: mujoco.MjsBody, k: int, origin: np.ndarray, axes: tuple[np.ndarray, ...], cfg: SimConfig
) -> mujoco.MjsBody:
    """carriage_k -slide(f)-> constraint_k -slide(n)-> slider_k -slide(g), the carriage at ``origin`` in
    ``parent``'s frame; returns slider_k."""
    f, g, n = axes
    carriage = parent.add_body(
        name=f"carriage_{k}", pos=origin, mass=cfg.carriage_mass, inertia=_sphere_inertia(cfg.carriage_mass)
    )
    carriage.add_joint(name=f"l_{k}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=f)
    link = carriage.add_body(
        name=f"constraint_{k}", mass=cfg.constraint_link_mass, inertia=_sphere_inertia(cfg.constraint_link_mass)
    )
    link.add_joint(
        name=f"n_{k}",
        type=mujoco.mjtJoint.mjJNT_SLIDE,
        axis=n,
        stiffness=[cfg.k_constraint, 0, 0],
        damping=[cfg.constraint_damping, 0, 0],
    )
    slider = link.add_body(name=f"slider_{k}", mass=cfg.slider_mass, inertia=_sphere_inertia(cfg.slider_mass))
    joint = slider.add_joint(
        name=f"d_{k}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=g, damping=[cfg.passive_damping, 0, 0]
    )
    slider.add_site(name=f"slider_{k}")
    return slider, joint


def mechanism(design: Design, cfg: SimConfig, tool: ToolSpec | None) -> mujoco.MjSpec:
    """The spec of the mechanism of ``design``, with ``tool`` under the MP on the F/T sensor (None: the bare
    mechanism, as the validation drives it), every joint at 0 (the caller writes the pose)."""
    spec = mujoco.MjSpec()
    spec.modelname = "pps"
    opt = spec.option
    opt.timestep = cfg.dt
    opt.gravity = [0.0, 0.0, cfg.gravity]
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = ITERATIONS
    a_pts, b_pts = triangle_points(design.a), triangle_points(design.b)
    axes1 = tuple(v[0] for v in limb_axes(design.delta, design.gamma))
    axes0 = tuple(v[1] for v in limb_axes(0.0, design.gamma))  # limbs 2 and 3 in their arms' frames
    world = spec.worldbody
    slider_1, d_1 = _limb(world, 1, b_pts[0], axes1, cfg)
    r = design.a / math.sqrt(3.0)
    centre = -a_pts[0]  # the MP centre in the platform frame (origin A_1)
    platform = slider_1.add_body(
        name="platform",
        mass=cfg.mp_mass,
        ipos=centre,
        inertia=[cfg.mp_mass * (r * r / 4 + _PLATFORM_HEIGHT**2 / 12)] * 2 + [cfg.mp_mass * r * r / 2],
    )
    platform.add_joint(name="mp", type=mujoco.mjtJoint.mjJNT_BALL)
    for k in (2, 3):
        platform.add_site(name=f"platform_a_{k}", pos=a_pts[k - 1] - a_pts[0])
    platform.add_site(name="centre", pos=centre)  # the MP frame: its centre, its axes
    if tool is not None:
        _tool(spec, platform, centre, tool)
    sliders = {1: (slider_1, d_1)}
    for k in (2, 3):
        arm = world.add_body(
            name=f"arm_{k}", pos=b_pts[k - 1], mass=cfg.arm_mass, inertia=_box_inertia(cfg.arm_mass, _ARM_HALF)
        )
        arm.add_joint(name=f"r_{k}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
        sliders[k] = _limb(arm, k, np.zeros(3), axes0, cfg)
        spec.add_equality(
            name=f"loop_{k}",
            type=mujoco.mjtEq.mjEQ_CONNECT,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            name1=f"slider_{k}",
            name2=f"platform_a_{k}",
            solref=LOOP_SOLREF,
            solimp=LOOP_SOLIMP,
        )
        spec.add_equality(
            name=f"hold_r_{k}", type=mujoco.mjtEq.mjEQ_JOINT, name1=f"r_{k}", solref=LOOP_SOLREF, solimp=LOOP_SOLIMP
        )
    if math.isfinite(design.passive_stroke):
        for _, joint in sliders.values():
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            joint.range = [-design.passive_stroke, design.passive_stroke]
    for k in LIMBS:  # the actuator spring: k_a (ctrl - l) - c_a dl/dt, its force capped
        spec.add_actuator(
            name=f"spring_{k}",
            target=f"l_{k}",
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gaintype=mujoco.mjtGain.mjGAIN_FIXED,
            gainprm=[cfg.k_actuator] + [0.0] * 9,
            biastype=mujoco.mjtBias.mjBIAS_AFFINE,
            biasprm=[0.0, -cfg.k_actuator, -cfg.actuator_damping] + [0.0] * 7,
            forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
            forcerange=[-cfg.actuator_max_force, cfg.actuator_max_force],
        )
    return spec


def _tool(spec: mujoco.MjSpec, platform: mujoco.MjsBody, centre: np.ndarray, tool: ToolSpec) -> None:
    """The tool under the MP (frame at its centre, MP axes), its box the cell's only collider, and the F/T
    sensor at its joint (a force and a torque sensor at the site ``ft``, MP frame)."""
    tool_body = platform.add_body(
        name="tool",
        pos=centre,
        mass=tool.mass,
        ipos=[0.0, 0.0, -tool.length / 2],
        inertia=_box_inertia(tool.mass, (tool.width / 2, tool.width / 2, tool.length / 2)),
    )
    tool_body.add_site(name="ft")  # the F/T sensor: the MP centre, MP axes
    tool_body.add_geom(
        name="tool",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[tool.width / 2, tool.width / 2, tool.length / 2],
        pos=[0.0, 0.0, -tool.length / 2],
        friction=[tool.friction, 0.005, 0.0001],
        condim=3,
        solref=CONTACT_SOLREF,
        solimp=CONTACT_SOLIMP,
        contype=1,
        conaffinity=1,
        rgba=[0.8, 0.6, 0.2, 1],
    )
    spec.add_sensor(name="ft_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="ft")
    spec.add_sensor(
        name="ft_torque", type=mujoco.mjtSensor.mjSENS_TORQUE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="ft"
    )


def fixture_body(
    spec: mujoco.MjSpec, name: str, boxes: Sequence[tuple[tuple[float, ...], ...]], colour: tuple[float, ...]
) -> None:
    """A static fixture ``name``: a mocap body of boxes, each (half extents, position, quaternion (x, y, z, w),
    PyBullet's order), m, in the fixture's frame; it waits 1 m below the origin. Its geoms have priority over
    the tool's, so that a contact takes their friction (the cell sets it to the pair's)."""
    body = spec.worldbody.add_body(name=name, mocap=True, pos=[0.0, 0.0, -1.0])
    for i, (half, pos, (x, y, z, w)) in enumerate(boxes):
        body.add_geom(
            name=f"{name}_{i}", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half), pos=list(pos), quat=[w, x, y, z],
            friction=[1.0, 0.005, 0.0001], condim=3, priority=1, solref=CONTACT_SOLREF, solimp=CONTACT_SOLIMP,
            contype=1, conaffinity=1, rgba=list(colour),
        )  # fmt: skip

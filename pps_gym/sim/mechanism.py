"""Build the 3-PPS multibody from a core Design, so the simulated geometry cannot drift from the model.

Tree (one multibody, fixed base at the base centroid):
  limb 1: base -P(f_1)-> driver_1 -P(f_1)-> carriage_1 -P(n_1)-> constraint_1 -P(g_1)-> slider_1 -S-> platform
  limb k in {2, 3}: base -R(z at B_k)-> arm_k -P(f)-> driver_k -P(f)-> carriage_k -P(n)-> constraint_k
                    -P(g)-> slider_k
Each actuator is a stiff position servo (driver) in series with the actuator spring k_a (driver to
carriage): a series-elastic actuator whose input is l_i = driver + spring joint positions.
and the loops of limbs 2 and 3 are closed by point-to-point constraints slider_k <-> platform at A_k
(spherical joints). The shape actuator R turns arm_2 to -delta and arm_3 to +delta; the axes of limbs
2 and 3 are those of delta = 0 in the arm frame, which R rotates into f_k, n_k, g_k of the current delta.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pybullet

from ..core import Design, limb_axes, triangle_points
from .config import PegSpec, SimConfig
from .scenery import mechanism_visuals

__all__ = ["Mechanism", "build_mechanism"]

LIMBS = (1, 2, 3)


@dataclass
class Mechanism:
    """Handles of the built multibody: link indices by name and the loop-closure constraint ids."""

    body: int
    links: dict[str, int]
    loop_constraints: dict[int, int]
    platform_points: np.ndarray  # a'_i (3, 3), MP frame (m)
    driver: list[int] = field(default_factory=list)
    active: list[int] = field(default_factory=list)
    constraint: list[int] = field(default_factory=list)
    passive: list[int] = field(default_factory=list)
    shape: list[int] = field(default_factory=list)


def build_mechanism(
    client: Any, design: Design, config: SimConfig, peg: PegSpec | None = None, scenery: bool = True
) -> Mechanism:
    """Create the multibody in ``client`` (a BulletClient) and return its handles.

    ``scenery`` adds the visual-only rails, rods and shape motors (:mod:`~pps_gym.sim.scenery`).

    With ``peg``, a link ``peg`` is fixed under the MP (joint frame at the MP centre, MP axes) with a
    force/torque sensor on its joint; its collision box is the only collidable part of the mechanism.
    """
    c = client
    a_pts, b_pts = triangle_points(design.a), triangle_points(design.b)
    f1, g1, n1 = (v[0] for v in limb_axes(design.delta, design.gamma))
    f0, g0, n0 = (v[1] for v in limb_axes(0.0, design.gamma))  # limbs 2 and 3 in their arm frames
    r_mp = design.a / np.sqrt(3.0)

    vis = mechanism_visuals(c, design, peg, scenery)

    # Collision shapes give each link its inertia; collisions of the mechanism's links are filtered out.
    s_small = int(c.createCollisionShape(pybullet.GEOM_SPHERE, radius=0.02))
    s_arm = int(c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[0.03, 0.03, 0.01]))
    s_mp = int(
        c.createCollisionShape(pybullet.GEOM_CYLINDER, radius=r_mp, height=0.01, collisionFramePosition=list(-a_pts[0]))
    )
    names: list[str] = []
    masses, visuals, shapes, positions, parents, types, axes = [], [], [], [], [], [], []

    def add(
        name: str,
        parent: str | None,
        mass: float,
        visual: int,
        pos: np.ndarray,
        jtype: int,
        axis: np.ndarray,
        shape: int,
    ) -> None:
        names.append(name)
        masses.append(mass)
        visuals.append(visual)
        shapes.append(shape)
        positions.append([float(v) for v in pos])
        parents.append(0 if parent is None else names.index(parent) + 1)
        types.append(jtype)
        axes.append([float(v) for v in axis])

    zero3, z_axis = np.zeros(3), np.array([0.0, 0.0, 1.0])
    add("driver_1", None, config.carriage_mass, -1, b_pts[0], pybullet.JOINT_PRISMATIC, f1, s_small)
    add("carriage_1", "driver_1", config.carriage_mass, vis["carriage"], zero3, pybullet.JOINT_PRISMATIC, f1, s_small)
    add(
        "constraint_1",
        "carriage_1",
        config.constraint_link_mass,
        vis["constraint"],
        zero3,
        pybullet.JOINT_PRISMATIC,
        n1,
        s_small,
    )
    add("slider_1", "constraint_1", config.slider_mass, vis["slider_1"], zero3, pybullet.JOINT_PRISMATIC, g1, s_small)
    add("platform", "slider_1", config.mp_mass, vis["platform"], zero3, pybullet.JOINT_SPHERICAL, z_axis, s_mp)
    if peg is not None:  # listed right after its parent: PyBullet stores links depth first
        half = [peg.width / 2, peg.width / 2, peg.length / 2]
        s_peg = int(
            c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half, collisionFramePosition=[0, 0, -peg.length / 2])
        )
        add("peg", "platform", peg.mass, vis["peg"], -a_pts[0], pybullet.JOINT_FIXED, z_axis, s_peg)
    for k in (2, 3):
        add(f"arm_{k}", None, config.arm_mass, vis["arm"], b_pts[k - 1], pybullet.JOINT_REVOLUTE, z_axis, s_arm)
        add(f"driver_{k}", f"arm_{k}", config.carriage_mass, -1, zero3, pybullet.JOINT_PRISMATIC, f0, s_small)
        add(
            f"carriage_{k}",
            f"driver_{k}",
            config.carriage_mass,
            vis["carriage"],
            zero3,
            pybullet.JOINT_PRISMATIC,
            f0,
            s_small,
        )
        add(
            f"constraint_{k}",
            f"carriage_{k}",
            config.constraint_link_mass,
            vis["constraint"],
            zero3,
            pybullet.JOINT_PRISMATIC,
            n0,
            s_small,
        )
        add(
            f"slider_{k}",
            f"constraint_{k}",
            config.slider_mass,
            vis["slider_23"],
            zero3,
            pybullet.JOINT_PRISMATIC,
            g0,
            s_small,
        )

    n = len(names)
    inertial_pos = [[0.0, 0.0, 0.0]] * n
    inertial_pos[names.index("platform")] = [float(v) for v in -a_pts[0]]  # COM at the MP centre
    if peg is not None:
        inertial_pos[names.index("peg")] = [0.0, 0.0, -peg.length / 2]
    body = c.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=vis["base"],
        basePosition=[0.0, 0.0, 0.0],
        linkMasses=masses,
        linkCollisionShapeIndices=shapes,
        linkVisualShapeIndices=visuals,
        linkPositions=positions,
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
        linkInertialFramePositions=inertial_pos,
        linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
        linkParentIndices=parents,
        linkJointTypes=types,
        linkJointAxis=axes,
    )
    links = {name: i for i, name in enumerate(names)}
    for i in range(n):  # the indices above are PyBullet's only if the list is in depth-first order
        if c.getJointInfo(body, i)[16] != parents[i] - 1:
            raise RuntimeError("PyBullet reordered the links: list them depth first")
    c.changeDynamics(body, -1, activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING)
    for j in range(-1, n):
        c.changeDynamics(body, j, linearDamping=0.0, angularDamping=0.0)
        if names[j] != "peg" or j < 0:
            c.setCollisionFilterGroupMask(body, j, 0, 0)
    if peg is not None:
        c.enableJointForceTorqueSensor(body, links["peg"], True)
        c.changeDynamics(body, links["peg"], lateralFriction=peg.friction)

    loops = {}
    for k in (2, 3):
        cid = c.createConstraint(
            body,
            links[f"slider_{k}"],
            body,
            links["platform"],
            pybullet.JOINT_POINT2POINT,
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [float(v) for v in a_pts[k - 1]],
        )
        loops[k] = int(cid)

    mech = Mechanism(
        body=int(body),
        links=links,
        loop_constraints=loops,
        platform_points=a_pts,
        driver=[links[f"driver_{k}"] for k in LIMBS],
        active=[links[f"carriage_{k}"] for k in LIMBS],
        constraint=[links[f"constraint_{k}"] for k in LIMBS],
        passive=[links[f"slider_{k}"] for k in LIMBS],
        shape=[links["arm_2"], links["arm_3"]],
    )
    lo, hi = config.actuator_range
    for j in mech.driver:
        c.changeDynamics(body, j, jointLowerLimit=lo, jointUpperLimit=hi)
    if np.isfinite(design.passive_stroke):
        for j in mech.passive:
            c.changeDynamics(body, j, jointLowerLimit=-design.passive_stroke, jointUpperLimit=design.passive_stroke)
    return mech

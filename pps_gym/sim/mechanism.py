"""Build the 3-PPS multibodies from a core Design, so the simulated geometry cannot drift from the model.

Three multibodies, each on a fixed base at the base centroid::

  the main body, limb 1 and the MP: base -P(f_1 at B_1)-> carriage_1 -P(n_1)-> constraint_1 -P(g_1)-> slider_1
                    -S-> platform (-fixed-> peg)
  limb k in {2, 3}: base -R(z at B_k)-> arm_k -P(f)-> carriage_k -P(n)-> constraint_k -P(g)-> slider_k

The carriage joint's position is the actuator input l_i. Each actuator is a position servo in series with
the actuator spring k_a: the spring is that joint's PD force towards the servo's position and speed, a
spring to a moving anchor (:class:`~pps_gym.sim.pps_sim.PPSSim` moves the anchor), so the servo needs no
body of its own.
The loops of limbs 2 and 3 are closed by point-to-point constraints slider_k <-> platform at A_k
(spherical joints). Limbs 2 and 3 are multibodies of their own rather than branches of one tree: each row
of a constraint then involves only the two bodies it joins, which made a physics step at rest about a
quarter cheaper (``benchmarks/bench_physics.py``) with the same motion.
The shape actuator R turns arm_2 to -delta and arm_3 to +delta; the axes of limbs 2 and 3 are those of
delta = 0 in the arm frame, which R rotates into f_k, n_k, g_k of the current delta.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pybullet

from ..core import Design, limb_axes, triangle_points
from .config import SimConfig, ToolSpec
from .scenery import mechanism_visuals

__all__ = ["Joints", "Link", "Mechanism", "body_parts", "build_mechanism", "create_bodies", "link_table"]

LIMBS = (1, 2, 3)
#: the links of limbs 2 and 3, each its own multibody
LIMB_LINKS = ("arm", "carriage", "constraint", "slider")


class Joints:
    """Joints of several multibodies, given as (body, joint index) in a fixed order: read and commanded
    with one PyBullet call per body."""

    def __init__(self, refs: Sequence[tuple[int, int]]) -> None:
        self.refs = list(refs)
        by_body: dict[int, list[int]] = {}
        for position, (body, _) in enumerate(self.refs):
            by_body.setdefault(body, []).append(position)
        self._groups = [(body, [self.refs[p][1] for p in ps], ps) for body, ps in by_body.items()]

    def __len__(self) -> int:
        return len(self.refs)

    def __add__(self, other: Joints) -> Joints:
        return Joints(self.refs + other.refs)

    def states(self, client: Any) -> list[Any]:
        """PyBullet's joint states (position, velocity, reaction, applied force), in this order."""
        out: list[Any] = [None] * len(self.refs)
        for body, indices, positions in self._groups:
            for p, state in zip(positions, client.getJointStates(body, indices), strict=True):
                out[p] = state
        return out

    def control(self, client: Any, mode: int, **values: Sequence[float]) -> None:
        """``setJointMotorControlArray`` with ``mode`` and per-joint ``values`` (in this order)."""
        for body, indices, positions in self._groups:
            client.setJointMotorControlArray(
                body, indices, mode, **{key: [v[p] for p in positions] for key, v in values.items()}
            )


@dataclass
class Mechanism:
    """Handles of the built multibodies: the main body (base, limb 1, MP, peg), each link's body and
    index by name, the joint groups and the loop-closure constraint ids."""

    body: int
    links: dict[str, int]  # link index in its own body
    bodies: dict[str, int]  # body id of each link
    loop_constraints: dict[int, int]
    platform_points: np.ndarray  # a'_i (3, 3), MP frame (m)
    active: Joints = field(default_factory=lambda: Joints([]))
    constraint: Joints = field(default_factory=lambda: Joints([]))
    passive: Joints = field(default_factory=lambda: Joints([]))
    shape: Joints = field(default_factory=lambda: Joints([]))

    def ref(self, name: str) -> tuple[int, int]:
        """(body id, joint index) of the link ``name``."""
        return self.bodies[name], self.links[name]

    def joints(self, *names: str) -> Joints:
        return Joints([self.ref(name) for name in names])


@dataclass(frozen=True)
class Link:
    """One link of the multibody and the joint to its parent (None: the fixed base), in the parent's frame."""

    name: str
    parent: str | None
    mass: float
    visual: int  # visual shape id, -1 for none
    position: np.ndarray  # joint frame origin in the parent's frame, m
    joint: int  # PyBullet joint type
    axis: np.ndarray
    collision: int  # collision shape id: it gives the link its inertia
    inertial: tuple[float, float, float] = (0.0, 0.0, 0.0)  # COM in the link frame, m


def _collision_shapes(c: Any, design: Design, peg: ToolSpec | None) -> dict[str, int]:
    """Collision shapes by role; the mechanism's own collisions are filtered out, only the peg collides."""
    a_pts = triangle_points(design.a)
    shapes = {
        "small": int(c.createCollisionShape(pybullet.GEOM_SPHERE, radius=0.02)),
        "arm": int(c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[0.03, 0.03, 0.01])),
        "platform": int(
            c.createCollisionShape(
                pybullet.GEOM_CYLINDER,
                radius=design.a / np.sqrt(3.0),
                height=0.01,
                collisionFramePosition=list(-a_pts[0]),
            )
        ),
    }
    if peg is not None:
        half = [peg.width / 2, peg.width / 2, peg.length / 2]
        shapes["peg"] = int(
            c.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half, collisionFramePosition=[0, 0, -peg.length / 2])
        )
    return shapes


def _limb(
    k: int,
    parent: str | None,
    origin: np.ndarray,
    axes: tuple[np.ndarray, ...],
    config: SimConfig,
    vis: dict[str, int],
    shape: int,
) -> list[Link]:
    """carriage_k -P(f)-> constraint_k -P(n)-> slider_k -P(g), the carriage's joint at ``origin`` in
    ``parent``'s frame (the base for limb 1, arm_k for limbs 2 and 3)."""
    f, g, n = axes
    zero3 = np.zeros(3)
    prismatic = pybullet.JOINT_PRISMATIC
    slider = vis["slider_1"] if k == 1 else vis["slider_23"]
    return [
        Link(f"carriage_{k}", parent, config.carriage_mass, vis["carriage"], origin, prismatic, f, shape),
        Link(
            f"constraint_{k}",
            f"carriage_{k}",
            config.constraint_link_mass,
            vis["constraint"],
            zero3,
            prismatic,
            n,
            shape,
        ),
        Link(f"slider_{k}", f"constraint_{k}", config.slider_mass, slider, zero3, prismatic, g, shape),
    ]


def link_table(
    design: Design, config: SimConfig, peg: ToolSpec | None, vis: dict[str, int], shapes: dict[str, int]
) -> list[Link]:
    """The links in PyBullet's depth-first order (see the module docstring for the tree)."""
    a_pts, b_pts = triangle_points(design.a), triangle_points(design.b)
    f1, g1, n1 = (v[0] for v in limb_axes(design.delta, design.gamma))
    f0, g0, n0 = (v[1] for v in limb_axes(0.0, design.gamma))  # limbs 2 and 3 in their arm frames
    zero3, z_axis = np.zeros(3), np.array([0.0, 0.0, 1.0])
    small = shapes["small"]
    links = _limb(1, None, b_pts[0], (f1, g1, n1), config, vis, small)
    x, y, z = (float(v) for v in -a_pts[0])
    centre = (x, y, z)  # the MP's COM, at its centre
    links.append(
        Link("platform", "slider_1", config.mp_mass, vis["platform"], zero3, pybullet.JOINT_SPHERICAL, z_axis,
             shapes["platform"], centre)
    )  # fmt: skip
    if peg is not None:  # listed right after its parent: PyBullet stores links depth first
        links.append(
            Link("peg", "platform", peg.mass, vis["peg"], -a_pts[0], pybullet.JOINT_FIXED, z_axis, shapes["peg"],
                 (0.0, 0.0, -peg.length / 2))
        )  # fmt: skip
    for k in (2, 3):
        links.append(
            Link(f"arm_{k}", None, config.arm_mass, vis["arm"], b_pts[k - 1], pybullet.JOINT_REVOLUTE, z_axis,
                 shapes["arm"])
        )  # fmt: skip
        links += _limb(k, f"arm_{k}", zero3, (f0, g0, n0), config, vis, small)
    return links


def _create_body(c: Any, links: list[Link], base_visual: int) -> int:
    """The multibody of ``links`` on a fixed, massless base; checks that PyBullet kept their order."""
    names = [link.name for link in links]
    parents = [0 if link.parent is None else names.index(link.parent) + 1 for link in links]
    n = len(links)
    body = c.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=base_visual,
        basePosition=[0.0, 0.0, 0.0],
        linkMasses=[link.mass for link in links],
        linkCollisionShapeIndices=[link.collision for link in links],
        linkVisualShapeIndices=[link.visual for link in links],
        linkPositions=[[float(v) for v in link.position] for link in links],
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
        linkInertialFramePositions=[list(link.inertial) for link in links],
        linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
        linkParentIndices=parents,
        linkJointTypes=[link.joint for link in links],
        linkJointAxis=[[float(v) for v in link.axis] for link in links],
    )
    for i in range(n):  # the indices above are PyBullet's only if the list is in depth-first order
        if c.getJointInfo(body, i)[16] != parents[i] - 1:
            raise RuntimeError("PyBullet reordered the links: list them depth first")
    return int(body)


def _configure_dynamics(c: Any, body: int, names: list[str], peg: ToolSpec | None) -> None:
    """No sleeping, no damping, no self-collision (only the peg collides), the F/T sensor on the peg."""
    c.changeDynamics(body, -1, activationState=pybullet.ACTIVATION_STATE_DISABLE_SLEEPING)
    for j in range(-1, len(names)):
        c.changeDynamics(body, j, linearDamping=0.0, angularDamping=0.0)
        if names[j] != "peg" or j < 0:
            c.setCollisionFilterGroupMask(body, j, 0, 0)
    if peg is not None:
        c.enableJointForceTorqueSensor(body, names.index("peg"), True)
        c.changeDynamics(body, names.index("peg"), lateralFriction=peg.friction)


def _close_loops(c: Any, ref: Callable[[str], tuple[int, int]], a_pts: np.ndarray) -> dict[int, int]:
    """Point-to-point constraints slider_k <-> platform at A_k for limbs 2 and 3 (spherical joints)."""
    loops = {}
    for k in (2, 3):
        cid = c.createConstraint(
            *ref(f"slider_{k}"),
            *ref("platform"),
            pybullet.JOINT_POINT2POINT,
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [float(v) for v in a_pts[k - 1]],
        )
        loops[k] = int(cid)
    return loops


def body_parts(table: list[Link]) -> list[list[Link]]:
    """``table`` split into the multibodies: the main body (limb 1, MP, peg), then limbs 2 and 3."""
    limbs = [{f"{part}_{k}" for part in LIMB_LINKS} for k in (2, 3)]
    main = [link for link in table if not any(link.name in names for names in limbs)]
    return [main, *([link for link in table if link.name in names] for names in limbs)]


def create_bodies(
    c: Any, parts: list[list[Link]], base_visual: int, peg: ToolSpec | None, a_pts: np.ndarray
) -> Mechanism:
    """One multibody per part (the first carries the base's visual and the peg), the loops closed."""
    links: dict[str, int] = {}
    bodies: dict[str, int] = {}
    for i, part in enumerate(parts):
        body = _create_body(c, part, base_visual if i == 0 else -1)
        names = [link.name for link in part]
        _configure_dynamics(c, body, names, peg if i == 0 else None)
        links.update({name: j for j, name in enumerate(names)})
        bodies.update(dict.fromkeys(names, body))
    mech = Mechanism(body=bodies["platform"], links=links, bodies=bodies, loop_constraints={}, platform_points=a_pts)
    mech.loop_constraints = _close_loops(c, mech.ref, a_pts)
    return mech


def build_mechanism(
    client: Any, design: Design, config: SimConfig, peg: ToolSpec | None = None, scenery: bool = True
) -> Mechanism:
    """Create the multibodies in ``client`` (a BulletClient) and return their handles.

    ``scenery`` adds the visual-only rails, rods and shape motors (:mod:`~pps_gym.sim.scenery`).

    With ``peg``, a link ``peg`` is fixed under the MP (joint frame at the MP centre, MP axes) with a
    force/torque sensor on its joint; its collision box is the only collidable part of the mechanism.
    """
    c = client
    a_pts = triangle_points(design.a)
    vis = mechanism_visuals(c, design, peg, scenery)
    table = link_table(design, config, peg, vis, _collision_shapes(c, design, peg))
    mech = create_bodies(c, body_parts(table), vis["base"], peg, a_pts)
    mech.active = mech.joints(*(f"carriage_{k}" for k in LIMBS))
    mech.constraint = mech.joints(*(f"constraint_{k}" for k in LIMBS))
    mech.passive = mech.joints(*(f"slider_{k}" for k in LIMBS))
    mech.shape = mech.joints("arm_2", "arm_3")
    for body, j in mech.passive.refs:  # explicit -c dq like a PD force, without the PD plugin's cost
        c.changeDynamics(body, j, jointDamping=config.passive_damping)
    if np.isfinite(design.passive_stroke):
        stroke = design.passive_stroke
        for body, j in mech.passive.refs:
            c.changeDynamics(body, j, jointLowerLimit=-stroke, jointUpperLimit=stroke)
    return mech

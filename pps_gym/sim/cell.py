"""The work cell: PPSSim with a tool on an F/T sensor under the MP, and the static fixtures a task adds
(a hole of compound boxes, a plate, ...)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pybullet
from numpy.typing import NDArray

from ..core import Design
from ..core.checks import check_range
from .config import Camera, SimConfig, ToolSpec
from .pps_sim import PPSSim
from .scenery import FLOOR_Z, add_floor, pedestal_visual

__all__ = ["Contact", "FixtureSpec", "HoleSpec", "CellSim"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Contact:
    """One contact point between the peg (and the mechanism) and a fixture, after the last physics step.

    ``position``: on the fixture and ``peg_position`` on the peg (or another link of the mechanism), world
    frame (m) (3,); ``normal``: unit, from the fixture to the peg, world frame (3,): the direction of the
    normal force on the peg; ``normal_force`` (N); ``distance``: signed separation along ``normal`` (m),
    negative for penetration. A point Bullet keeps from earlier steps may have drifted: its two positions
    are then apart across the normal too, by up to ``SimConfig.contact_breaking_threshold``.
    """

    position: Array
    peg_position: Array
    normal: Array
    normal_force: float
    distance: float


@dataclass(frozen=True)
class HoleSpec:
    """Square hole in a block, with a 45 deg funnel chamfer above its rim (m).

    ``clearance`` is diametral (hole side = peg side + clearance), ``depth`` the hole depth,
    ``chamfer`` the funnel height (and its widening per side), ``outer`` the block side.
    """

    clearance: float = 5e-4
    depth: float = 0.025
    chamfer: float = 0.003
    outer: float = 0.06
    friction: float = 0.3

    def __post_init__(self) -> None:
        check_range("clearance", self.clearance, 1e-4, 5e-3)
        check_range("depth", self.depth, 0.02, 0.2)
        check_range("chamfer", self.chamfer, 0.0, 0.02, low_open=True)
        check_range("outer", self.outer, 0.02, 1.0)
        check_range("friction", self.friction, 0.0, 10.0)


def _triple(values: Any) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def _quaternion(values: Any) -> tuple[float, float, float, float]:
    x, y, z, w = (float(v) for v in values)
    return (x, y, z, w)


def _hole_shapes(peg_width: float, spec: HoleSpec) -> tuple[list[Any], ...]:
    """Boxes (half extents, positions, orientations) of the fixture in its frame: top at z = 0."""
    w = peg_width + spec.clearance
    o, d, c, t = spec.outer, spec.depth, spec.chamfer, 0.002
    wall = (o - w) / 2
    half, pos, orn = [], [], []
    for sx in (1, -1):  # walls at +-x span the whole block in y
        half.append([wall / 2, o / 2, d / 2])
        pos.append([sx * (w / 2 + wall / 2), 0.0, -d / 2])
        orn.append([0.0, 0.0, 0.0, 1.0])
    for sy in (1, -1):
        half.append([w / 2, wall / 2, d / 2])
        pos.append([0.0, sy * (w / 2 + wall / 2), -d / 2])
        orn.append([0.0, 0.0, 0.0, 1.0])
    half.append([o / 2, o / 2, 0.0025])  # floor
    pos.append([0.0, 0.0, -d - 0.0025])
    orn.append([0.0, 0.0, 0.0, 1.0])
    s2 = math.sqrt(0.5)
    for k in range(4):  # funnel plates: inner faces from the rim (z = 0) up and out at 45 deg
        yaw = k * math.pi / 2
        mid = np.array([w / 2 + c / 2, 0.0, c / 2]) + t / 2 * np.array([s2, 0.0, -s2])
        rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
        half.append([c * s2, w / 2 + c, t / 2])
        pos.append(list(rz @ mid))
        orn.append(list(pybullet.getQuaternionFromEuler([0.0, -math.pi / 4, yaw])))
    return half, pos, orn


@dataclass(frozen=True)
class FixtureSpec:
    """A static scene object of boxes, in its own frame (m): what a task adds to the simulation.

    ``half_extents``, ``positions`` (x, y, z) and ``orientations`` (quaternions x, y, z, w) of the
    boxes, one row per box; ``colour`` RGBA; ``friction`` its lateral friction coefficient;
    ``pedestal_top`` the z (fixture frame) from which, with scenery, a visual pedestal of half width
    ``pedestal_half_width`` reaches down to the floor (None: no pedestal).
    """

    half_extents: tuple[tuple[float, float, float], ...]
    positions: tuple[tuple[float, float, float], ...]
    orientations: tuple[tuple[float, float, float, float], ...]
    colour: tuple[float, float, float, float] = (0.45, 0.55, 0.6, 1.0)
    friction: float = 0.3
    pedestal_top: float | None = None
    pedestal_half_width: float = 0.02

    def __post_init__(self) -> None:
        n = len(self.half_extents)
        if n == 0 or len(self.positions) != n or len(self.orientations) != n:
            raise ValueError(
                f"half_extents, positions and orientations must have one row per box (>= 1), got "
                f"{n}, {len(self.positions)} and {len(self.orientations)}"
            )
        for row in self.half_extents:
            if len(row) != 3 or not all(0.0 < float(v) <= 1.0 for v in row):
                raise ValueError(f"half_extents rows must be 3 lengths in (0, 1] m, got {row!r}")
        check_range("friction", self.friction, 0.0, 10.0)

    @classmethod
    def of_hole(cls, peg_width: float, spec: HoleSpec) -> FixtureSpec:
        """The chamfered square hole ``spec`` for a peg of side ``peg_width`` (m): top centre at z = 0."""
        half, pos, orn = _hole_shapes(peg_width, spec)
        return cls(
            tuple(_triple(r) for r in half),
            tuple(_triple(r) for r in pos),
            tuple(_quaternion(r) for r in orn),
            friction=spec.friction,
            pedestal_top=-spec.depth - 0.005,
            pedestal_half_width=spec.outer / 3,
        )


class CellSim(PPSSim):
    """PPSSim plus a tool (:class:`~pps_gym.sim.ToolSpec`) on a six-axis F/T sensor and the static fixtures
    a task adds: the shared simulation of every task.

    A task builds its scene objects with :meth:`add_fixture`, each saved into the state that
    :meth:`~pps_gym.sim.PPSSim.reset` restores, and places them per episode with :meth:`place_fixture`. All
    quantities are in the world frame, metres, newtons and radians.
    """

    def __init__(
        self,
        design: Design,
        config: SimConfig | None = None,
        gui: bool = False,
        home: tuple[float, float, float] = (0.3, 0.0, 0.0),
        tool: ToolSpec | None = None,
        settle_steps: int = 1000,
        scenery: bool = True,
    ) -> None:
        self.fixtures: dict[str, int] = {}  # name -> body id, in the order added
        super().__init__(design, config, gui, home, tool or ToolSpec(), settle_steps, scenery)

    @property
    def tool_spec(self) -> ToolSpec:
        """The tool under the MP (a cell always has one)."""
        assert self.tool is not None
        return self.tool

    # ------------------------------------------------------------- fixtures
    def add_fixture(self, name: str, spec: FixtureSpec) -> int:
        """Build the static fixture ``spec`` (a task's scene object) under ``name`` and save it into the
        state that :meth:`~pps_gym.sim.PPSSim.reset` restores; it waits 1 m below the origin until placed.
        Returns its body id."""
        if name in self.fixtures:
            raise RuntimeError(f"this simulation has its {name} fixture already")
        if self._starts:  # PyBullet restores a state only into a world of the same bodies
            raise RuntimeError("add fixtures before start shapes (add_start_shape): a saved state holds every body")
        body = self._build_fixture(name, spec)
        self._pb.save()
        return body

    def _build_fixture(self, name: str, spec: FixtureSpec) -> int:
        c = self._pb.client
        half, pos, orn = ([list(r) for r in rows] for rows in (spec.half_extents, spec.positions, spec.orientations))
        col = c.createCollisionShapeArray(
            [pybullet.GEOM_BOX] * len(half),
            halfExtents=half,
            collisionFramePositions=pos,
            collisionFrameOrientations=orn,
        )
        colours = [list(spec.colour)] * len(half)
        vis_half, vis_pos, vis_orn = list(half), list(pos), list(orn)
        if self.scenery and spec.pedestal_top is not None:  # a pedestal down to the floor, and the floor
            height = float(self.home_pose[2]) - self.tool_spec.length + spec.pedestal_top - FLOOR_Z
            box_half, box_pos = pedestal_visual(spec.pedestal_top, max(height, 0.0), spec.pedestal_half_width)
            vis_half.append(box_half)
            vis_pos.append(box_pos)
            vis_orn.append([0.0, 0.0, 0.0, 1.0])
            colours = [*colours, [0.55, 0.55, 0.58, 1.0]]
            if "floor" not in self._pb.bodies:
                self._pb.bodies["floor"] = add_floor(c)
        vis = c.createVisualShapeArray(
            [pybullet.GEOM_BOX] * len(vis_half),
            halfExtents=vis_half,
            visualFramePositions=vis_pos,
            visualFrameOrientations=vis_orn,
            rgbaColors=colours,
        )
        body = c.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis, basePosition=[0.0, 0.0, -1.0]
        )
        c.changeDynamics(body, -1, lateralFriction=spec.friction)
        self._pb.bodies[name] = int(body)
        self.fixtures[name] = int(body)
        return int(body)

    def place_fixture(self, name: str, position: Array, tilt: tuple[float, float] = (0.0, 0.0)) -> None:
        """Put fixture ``name``'s frame origin at ``position`` with its z axis tilted by (about x, about y) rad."""
        quat = self._pb.client.getQuaternionFromEuler([float(tilt[0]), float(tilt[1]), 0.0])
        self._pb.client.resetBasePositionAndOrientation(self.fixtures[name], [float(v) for v in position], quat)

    def fixture_frame(self, name: str) -> tuple[Array, Array]:
        """World position of fixture ``name``'s frame origin and its rotation matrix (z axis = third column)."""
        pos, quat = self._pb.client.getBasePositionAndOrientation(self.fixtures[name])
        return np.array(pos), np.array(self._pb.client.getMatrixFromQuaternion(quat)).reshape(3, 3)

    def contact_wrench(self, name: str) -> Array:
        """Total contact force on the tool from fixture ``name`` (3,), N (normal plus friction)."""
        total = np.zeros(3)
        for pt in self._pb.client.getContactPoints(bodyA=self.mech.body, bodyB=self.fixtures[name]):
            # normal on B points from B to A: the force on the peg (A) is +normal
            total += pt[9] * np.array(pt[7]) + pt[10] * np.array(pt[11]) + pt[12] * np.array(pt[13])
        return total

    def contacts(self, name: str) -> list[Contact]:
        """The contact points between the mechanism and fixture ``name`` (see :class:`Contact`)."""
        return [
            Contact(np.array(pt[6]), np.array(pt[5]), np.array(pt[7]), float(pt[9]), float(pt[8]))
            for pt in self._pb.client.getContactPoints(bodyA=self.mech.body, bodyB=self.fixtures[name])
        ]

    def set_friction(self, mu: float, name: str) -> None:
        """Lateral friction coefficient of the tool and fixture ``name``."""
        c = self._pb.client
        c.changeDynamics(self.mech.body, self.mech.links["peg"], lateralFriction=float(mu))
        c.changeDynamics(self.fixtures[name], -1, lateralFriction=float(mu))

    def refresh_contacts(self) -> None:
        """Recompute contacts for the current poses (after a reset or a moved fixture)."""
        self._pb.client.performCollisionDetection()

    def tool_tip(self) -> tuple[Array, Array]:
        """World position of the tool tip and the unit tool axis (pointing from the tip up)."""
        centre, rot = self._platform_frame()
        axis = rot[:, 2]
        return centre - self.tool_spec.length * axis, axis

    def ft_raw(self) -> Array:
        """Raw reaction of the peg joint (Fx, Fy, Fz, Mx, My, Mz), N and N m, in the MP frame.

        It includes the peg's weight and inertia; the environment removes the bias.
        """
        return np.array(self._pb.client.getJointState(self.mech.body, self.mech.links["peg"])[2])

    def render(self, width: int, height: int, camera: Camera) -> NDArray[np.uint8]:
        """RGB image (height, width, 3) seen by ``camera``: TinyRenderer headless, OpenGL in the GUI."""
        c = self._pb.client
        view = c.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=list(camera.target),
            distance=camera.distance,
            yaw=camera.yaw,
            pitch=camera.pitch,
            roll=camera.roll,
            upAxisIndex=2,
        )
        proj = c.computeProjectionMatrixFOV(fov=45.0, aspect=width / height, nearVal=0.01, farVal=5.0)
        renderer = pybullet.ER_BULLET_HARDWARE_OPENGL if self._pb.gui else pybullet.ER_TINY_RENDERER
        img = c.getCameraImage(width, height, view, proj, renderer=renderer)
        rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))
        return rgba[..., :3].copy()

    def show_camera(self, camera: Camera) -> None:
        """Point the GUI's camera (human mode) like ``camera``."""
        self._pb.client.resetDebugVisualizerCamera(camera.distance, camera.yaw, camera.pitch, list(camera.target))

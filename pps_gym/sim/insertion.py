"""The peg-in-hole scene: PPSSim with a peg on an F/T sensor and a chamfered hole of compound boxes."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pybullet
from numpy.typing import NDArray

from ..core import Design
from ..core.checks import check_range
from .config import Camera, PegSpec, SimConfig
from .pps_sim import PPSSim
from .scenery import FLOOR_Z, add_floor, pedestal_visual

__all__ = ["HoleSpec", "InsertionSim"]

Array = NDArray[np.float64]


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


class InsertionSim(PPSSim):
    """PPSSim plus a peg on a six-axis F/T sensor and a hole fixture placed per episode.

    All quantities are in the world frame, metres, newtons and radians.
    """

    def __init__(
        self,
        design: Design,
        config: SimConfig | None = None,
        gui: bool = False,
        home: tuple[float, float, float] = (0.3, 0.0, 0.0),
        peg: PegSpec | None = None,
        hole: HoleSpec | None = None,
        settle_steps: int = 1000,
        scenery: bool = True,
    ) -> None:
        self.hole_spec = hole
        super().__init__(design, config, gui, home, peg or PegSpec(), settle_steps, scenery)

    def _build_extras(self) -> None:
        if self.hole_spec is not None:  # a hole given to the constructor is there while the mechanism settles
            self._build_hole(self.hole_spec)

    def add_hole(self, spec: HoleSpec) -> int:
        """Build the hole fixture ``spec`` (a task's scene object) and save it into the state that
        :meth:`reset` restores; returns its body id. One hole per simulation."""
        if "hole" in self._pb.bodies:
            raise RuntimeError("this simulation has its hole fixture already")
        self.hole_spec = spec
        body = self._build_hole(spec)
        self._pb.save()
        return body

    def _build_hole(self, spec: HoleSpec) -> int:
        c = self._pb.client
        assert self.peg is not None
        half, pos, orn = _hole_shapes(self.peg.width, spec)
        col = c.createCollisionShapeArray(
            [pybullet.GEOM_BOX] * len(half),
            halfExtents=half,
            collisionFramePositions=pos,
            collisionFrameOrientations=orn,
        )
        colours = [[0.45, 0.55, 0.6, 1.0]] * len(half)
        vis_half, vis_pos, vis_orn = list(half), list(pos), list(orn)
        if self.scenery:  # a pedestal from under the fixture down to the floor, and the floor
            height = float(self.home_pose[2]) - self.peg.length - spec.depth - 0.005 - FLOOR_Z
            box_half, box_pos = pedestal_visual(-spec.depth - 0.005, max(height, 0.0), spec.outer / 3)
            vis_half.append(box_half)
            vis_pos.append(box_pos)
            vis_orn.append([0.0, 0.0, 0.0, 1.0])
            colours = [*colours, [0.55, 0.55, 0.58, 1.0]]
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
        self._pb.bodies["hole"] = int(body)
        return int(body)

    @property
    def hole_body(self) -> int:
        return self._pb.bodies["hole"]

    def place_hole(self, position: Array, tilt: tuple[float, float] = (0.0, 0.0)) -> None:
        """Put the hole's top centre at ``position`` with its axis tilted by (about x, about y) rad."""
        quat = self._pb.client.getQuaternionFromEuler([float(tilt[0]), float(tilt[1]), 0.0])
        self._pb.client.resetBasePositionAndOrientation(self.hole_body, [float(v) for v in position], quat)

    def refresh_contacts(self) -> None:
        """Recompute contacts for the current poses (after a reset or a moved fixture)."""
        self._pb.client.performCollisionDetection()

    def hole_frame(self) -> tuple[Array, Array]:
        """World position of the hole's top centre and its rotation matrix (axis = third column)."""
        pos, quat = self._pb.client.getBasePositionAndOrientation(self.hole_body)
        return np.array(pos), np.array(self._pb.client.getMatrixFromQuaternion(quat)).reshape(3, 3)

    def set_friction(self, mu: float) -> None:
        """Lateral friction coefficient of the peg and the hole."""
        c = self._pb.client
        c.changeDynamics(self.mech.body, self.mech.links["peg"], lateralFriction=float(mu))
        c.changeDynamics(self.hole_body, -1, lateralFriction=float(mu))

    def peg_tip(self) -> tuple[Array, Array]:
        """World position of the peg tip and the unit peg axis (pointing from the tip up)."""
        centre, rot = self._platform_frame()
        assert self.peg is not None
        axis = rot[:, 2]
        return centre - self.peg.length * axis, axis

    def ft_raw(self) -> Array:
        """Raw reaction of the peg joint (Fx, Fy, Fz, Mx, My, Mz), N and N m, in the MP frame.

        It includes the peg's weight and inertia; the environment removes the bias.
        """
        return np.array(self._pb.client.getJointState(self.mech.body, self.mech.links["peg"])[2])

    def contact_wrench(self) -> Array:
        """Total contact force on the peg from the hole (3,), N (normal plus friction)."""
        total = np.zeros(3)
        for pt in self._pb.client.getContactPoints(bodyA=self.mech.body, bodyB=self.hole_body):
            # normal on B points from B to A: the force on the peg (A) is +normal
            total += pt[9] * np.array(pt[7]) + pt[10] * np.array(pt[11]) + pt[12] * np.array(pt[13])
        return total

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

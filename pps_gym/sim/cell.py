"""The work cell: PPSSim with a tool on an F/T sensor under the MP, and the static fixtures a task adds
(a hole of compound boxes, a plate, ...)."""

from __future__ import annotations

import numpy as np
import pybullet
from numpy.typing import NDArray

from ..core import Design
from .config import Camera, SimConfig, ToolSpec
from .engine import WorkCell
from .fixtures import Contact, FixtureSpec
from .pps_sim import PPSSim
from .scenery import FLOOR_Z, add_floor, pedestal_visual

__all__ = ["CellSim"]

Array = NDArray[np.float64]


class CellSim(PPSSim, WorkCell):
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

    @classmethod
    def bare(cls, design: Design, config: SimConfig | None, home: tuple[float, float, float]) -> PPSSim:
        return PPSSim(design, config, home=home)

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

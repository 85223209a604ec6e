"""MuJoCoCell: the work cell of :mod:`pps_gym.sim.engine` in MuJoCo, driven like the PyBullet one."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import mujoco.viewer
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...core import Design, complete_pose, joint_coordinates, pose_delta0
from ...core.checks import check_range
from ...core.rotations import euler_from_matrix, euler_zyx
from ..config import Camera, SimConfig, ToolSpec
from ..engine import PhysicsHealth, StartState, WorkCell, checked_targets, guard, held_wrench
from ..fixtures import Contact, FixtureSpec
from ..servo import Servo
from .model import ModelIndex, fixture_body, mechanism

__all__ = ["MuJoCoCell"]

Array = NDArray[np.float64]

_POINT_UPDATE = 10  # physics steps between updates of an external force's application point (as PyBullet's)
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION
_PARKED = np.array([0.0, 0.0, -1.0])  # m: where a fixture waits until it is placed
_NAMES = ModelIndex()


class MuJoCoCell(WorkCell):
    """The 3-PPS work cell in MuJoCo (:mod:`pps_gym.sim.mujoco.model`): the same servos, springs, shape actuator,
    tool, F/T sensor and fixtures as :class:`~pps_gym.sim.CellSim`, in the same units and frames.

    Parameters are :class:`~pps_gym.sim.CellSim`'s; ``gui`` opens MuJoCo's passive viewer (needs a display);
    ``with_tool=False`` builds the bare mechanism, as :class:`~pps_gym.sim.PPSSim` is (the validation's).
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
        with_tool: bool = True,
    ) -> None:
        self.design = design
        self.config = cfg = config or SimConfig()
        self.tool = tool or ToolSpec()
        self.scenery = scenery
        self.fixtures: dict[str, list[int]] = {}  # name -> its geoms' ids, in the order added
        self._fixture_friction: dict[str, float] = {}
        self._tool_friction = self.tool.friction
        self._spec = mechanism(design, cfg, self.tool if with_tool else None)
        self._with_tool = with_tool
        self.model = self._spec.compile()
        self.data = mujoco.MjData(self.model)
        self._index()
        if design.delta == 0.0:
            self.home_pose = np.asarray(pose_delta0(design, *home), dtype=float)
        else:
            self.home_pose = np.asarray(complete_pose(design, *home), dtype=float)
        self._servo = Servo(cfg.actuator_speed_limit, cfg.dt)
        self._wrench: tuple[Array, Array, Array] | None = None
        self._viewer: Any = None
        self._stale = True  # the derived quantities (positions, contacts, sensors) lag the state
        self._stepped = False  # the positions are those of the state or of the step before it
        self.home_inputs = self._write_joint_state(self.home_pose, design.delta)
        self._settle_steps = settle_steps
        self._settle_at(self.home_inputs, design.delta)
        self._home = self._save()
        self._starts: list[tuple[Array, StartState]] = []
        if gui:
            self._viewer = mujoco.viewer.launch_passive(self.model, self.data)
        self.reset()

    @classmethod
    def bare(cls, design: Design, config: SimConfig | None, home: tuple[float, float, float]) -> MuJoCoCell:
        return cls(design, config, home=home, settle_steps=0, with_tool=False)

    # ------------------------------------------------------------- the model's handles
    def _index(self) -> None:
        m = self.model
        joints = [*_NAMES.actuated, *_NAMES.constraint, *_NAMES.passive, *_NAMES.shape]
        self._qadr = [int(m.joint(j).qposadr[0]) for j in joints]
        self._dadr = [int(m.joint(j).dofadr[0]) for j in joints]
        self._mp_qadr = int(m.joint("mp").qposadr[0])
        self._centre = m.site("centre").id
        self._pushed = m.body("tool" if self._with_tool else "platform").id  # where an external wrench acts
        self._tool_geom = m.geom("tool").id if self._with_tool else -1
        self._holds = [m.equality(e).id for e in _NAMES.shape_holds]
        self._loops = [m.equality(e).id for e in _NAMES.loops]
        rows = [3 if m.eq_type[e] == mujoco.mjtEq.mjEQ_CONNECT else 1 for e in range(m.neq)]  # connect: 3, joint: 1
        self._loop_rows = [sum(rows[:e]) for e in self._loops]  # each loop's first row among the constraints
        self._equality_rows = sum(rows)
        self._loop_sites = [(m.site(f"slider_{k}").id, m.site(f"platform_a_{k}").id) for k in (2, 3)]
        self._ft = (m.sensor("ft_force").adr[0], m.sensor("ft_torque").adr[0]) if self._with_tool else (0, 0)
        self._actuators = [m.actuator(f"spring_{k}").id for k in (1, 2, 3)]
        self._mocap = {name: int(m.body_mocapid[m.body(name).id]) for name in self.fixtures}

    def _save(self) -> Array:
        state = np.empty(mujoco.mj_stateSize(self.model, _STATE))
        mujoco.mj_getState(self.model, self.data, state, _STATE)
        return state

    def _restore(self, state: Array) -> None:
        mujoco.mj_setState(self.model, self.data, state, _STATE)
        self._stale, self._stepped = True, False

    def _fresh(self) -> mujoco.MjData:
        """The data with its positions, contacts, constraint forces and sensors of the current state."""
        if self._stale:
            mujoco.mj_forward(self.model, self.data)
            self._stale = False
            self._stepped = True  # the positions are the state's
        return self.data

    # ------------------------------------------------------------- set-up and commands
    def _write_joint_state(self, pose: Array, delta: float) -> Array:
        """Put every joint where ``pose`` at shape ``delta`` has it; returns the actuator inputs l (m)."""
        d = self.data
        l, slide = joint_coordinates(self.design.with_shape(delta=delta), pose)
        values = [*l, 0.0, 0.0, 0.0, *slide, -delta, delta]
        for adr, v in zip(self._qadr, values, strict=True):
            d.qpos[adr] = float(v)
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, euler_zyx(*(float(v) for v in pose[3:6])).ravel())
        d.qpos[self._mp_qadr : self._mp_qadr + 4] = quat
        d.qvel[:] = 0.0
        self._servo.reset(l)
        self._shape_cmd = delta
        self._send()
        self._stale, self._stepped = True, False
        return np.asarray(l, dtype=float)

    def _send(self) -> None:
        """The actuator springs' anchors (the servos) and the shape holds' targets, for the next physics step."""
        ratio = self.config.actuator_damping / self.config.k_actuator
        for i, (s, v) in enumerate(zip(self._servo.positions, self._servo.speeds, strict=True)):
            self.data.ctrl[self._actuators[i]] = s + ratio * v
        self.model.eq_data[self._holds[0], 0] = -self._shape_cmd
        self.model.eq_data[self._holds[1], 0] = self._shape_cmd

    def _settle_at(self, inputs: Array, delta: float) -> None:
        self._l_target, self._delta_target, self._wrench = inputs.copy(), delta, None
        self.step(self._settle_steps)

    def add_start_shape(self, delta: float) -> StartState:
        delta = check_range("delta", delta, 0.0, math.pi / 2, low_open=True)
        pose = np.asarray(complete_pose(self.design.with_shape(delta=delta), *self.home_pose[2:5]), dtype=float)
        inputs = self._write_joint_state(pose, delta)
        self._settle_at(inputs, delta)
        start = StartState(len(self._starts), delta, inputs)
        self._starts.append((self._save(), start))
        return start

    def reset(self, start: int | None = None) -> None:
        if start is None:
            self._restore(self._home)
            self._l_target, self._delta_target = self.home_inputs.copy(), self.design.delta
        else:
            state, saved = self._starts[start]
            self._restore(state)
            self._l_target, self._delta_target = saved.inputs.copy(), saved.delta
        self._wrench = None
        self.data.xfrc_applied[:] = 0.0
        self._servo.reset(self._l_target)
        self._shape_cmd = self._delta_target
        self._send()

    def set_actuator_targets(self, l: ArrayLike) -> None:
        self._l_target = checked_targets(l, self.config.actuator_range)
        self._servo.set_targets(self._l_target.tolist())

    def set_shape(self, delta: float) -> None:
        self._delta_target = check_range("delta", delta, 0.0, math.pi / 2)

    def apply_external_wrench(
        self, force: ArrayLike, torque: ArrayLike = (0.0, 0.0, 0.0), point: ArrayLike | None = None
    ) -> None:
        self._wrench = held_wrench(force, torque, point, *self._platform_frame())

    def clear_external_wrench(self) -> None:
        self._wrench = None
        self.data.xfrc_applied[self._pushed] = 0.0

    # ------------------------------------------------------------- stepping
    def step(self, n: int = 1) -> None:
        if not isinstance(n, int | np.integer) or n < 0:
            raise ValueError(f"n must be a non-negative integer number of physics steps, got {n!r}")
        m, d, servo = self.model, self.data, self._servo
        shape_step = self.config.shape_speed_limit * self.config.dt
        for k in range(n):
            if self._wrench is not None and k % _POINT_UPDATE == 0:
                self._push()
            if self._shape_cmd != self._delta_target:
                gap = self._delta_target - self._shape_cmd
                step = math.copysign(min(abs(gap), shape_step), gap)
                self._shape_cmd = self._delta_target if abs(gap) <= shape_step else self._shape_cmd + step
                self._send()
            mujoco.mj_step(m, d)
            self._stale = self._stepped = True
            if servo.moving:
                servo.advance()
                self._send()
        if self._viewer is not None and n:
            self._viewer.sync()

    def _push(self) -> None:
        """The held external wrench on the tool, about its centre of mass, with the point where it is now: from
        the positions of the step before (micrometres away), or of the state itself right after it was set."""
        force, torque, local = self._wrench  # type: ignore[misc]
        d = self.data if self._stepped else self._fresh()
        centre, rot, com = d.site_xpos[self._centre], d.site_xmat[self._centre].reshape(3, 3), d.xipos[self._pushed]
        ax, ay, az = (centre + rot @ local - com).tolist()
        fx, fy, fz = force.tolist()
        moment = [ay * fz - az * fy, az * fx - ax * fz, ax * fy - ay * fx]  # arm x force, without np.cross's cost
        d.xfrc_applied[self._pushed, :3] = force
        d.xfrc_applied[self._pushed, 3:] = torque + moment

    @property
    def control_dt(self) -> float:
        return self.config.dt * self.config.substeps

    def control_step(self) -> None:
        self.step(self.config.substeps)

    # ------------------------------------------------------------- sensing
    def _platform_frame(self) -> tuple[Array, Array]:
        d = self._fresh()
        return d.site_xpos[self._centre].copy(), d.site_xmat[self._centre].reshape(3, 3).copy()

    def platform_pose(self) -> Array:
        centre, rot = self._platform_frame()
        return np.concatenate([centre, euler_from_matrix(rot)])

    def actuator_state(self) -> tuple[Array, Array]:
        d = self.data
        return d.qpos[self._qadr[:3]].copy(), d.qvel[self._dadr[:3]].copy()

    def servo_positions(self) -> Array:
        return np.array(self._servo.positions)

    def shape_angle(self) -> float:
        q2, q3 = self.data.qpos[self._qadr[9]], self.data.qpos[self._qadr[10]]
        return float(0.5 * (q3 - q2))

    def health(self) -> PhysicsHealth:
        d = self._fresh()
        q = d.qpos[self._qadr].tolist()
        qd = d.qvel[self._dadr].tolist()
        closure = max(math.dist(d.site_xpos[a].tolist(), d.site_xpos[b].tolist()) for a, b in self._loop_sites)
        forces = d.efc_force[: self._equality_rows].tolist()  # MuJoCo lists the equality rows first, by id
        loop_force = max(math.sqrt(sum(v * v for v in forces[r : r + 3])) for r in self._loop_rows)
        centre = tuple(d.site_xpos[self._centre].tolist())
        rot = tuple(d.site_xmat[self._centre].tolist())
        return guard(self.config, self.design, self._servo.positions, q, qd, centre, rot, closure, loop_force)

    # ------------------------------------------------------------- the cell
    @property
    def tool_spec(self) -> ToolSpec:
        return self.tool

    def add_fixture(self, name: str, spec: FixtureSpec) -> int:
        if name in self.fixtures:
            raise RuntimeError(f"this simulation has its {name} fixture already")
        if self._starts:
            raise RuntimeError("add fixtures before start shapes (add_start_shape): a saved state holds every body")
        boxes = list(zip(spec.half_extents, spec.positions, spec.orientations, strict=True))
        fixture_body(self._spec, name, boxes, spec.colour)
        self.model, self.data = self._spec.recompile(self.model, self.data)
        self.fixtures[name] = [self.model.geom(f"{name}_{i}").id for i in range(len(boxes))]
        self._fixture_friction[name] = spec.friction
        self._index()
        self._mix_friction()
        self._send()
        self._stale, self._stepped = True, False
        self._home = self._save()
        return int(self.model.body(name).id)

    def _mix_friction(self) -> None:
        """Each fixture's geoms take the pair's friction, the product of the tool's and the fixture's, as Bullet
        combines them (the fixture's geoms have priority over the tool's: MuJoCo uses theirs)."""
        for name, geoms in self.fixtures.items():
            self.model.geom_friction[geoms, 0] = self._tool_friction * self._fixture_friction[name]

    def place_fixture(self, name: str, position: Array, tilt: tuple[float, float] = (0.0, 0.0)) -> None:
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, euler_zyx(float(tilt[0]), float(tilt[1]), 0.0).ravel())
        self.data.mocap_pos[self._mocap[name]] = np.asarray(position, dtype=float)
        self.data.mocap_quat[self._mocap[name]] = quat
        self._stale = True

    def fixture_frame(self, name: str) -> tuple[Array, Array]:
        i = self._mocap[name]
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self.data.mocap_quat[i])
        return self.data.mocap_pos[i].copy(), rot.reshape(3, 3)

    def _touching(self, name: str) -> list[tuple[int, float]]:
        """The contacts of the tool with fixture ``name``: (contact index, +1 when the tool is geom2 else -1)."""
        d, geoms = self._fresh(), set(self.fixtures[name])
        out = []
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            if g1 == self._tool_geom and g2 in geoms:
                out.append((i, -1.0))
            elif g2 == self._tool_geom and g1 in geoms:
                out.append((i, 1.0))
        return out

    def contact_wrench(self, name: str) -> Array:
        total, f6 = np.zeros(3), np.empty(6)
        for i, sign in self._touching(name):  # MuJoCo's force is the one on geom2, in the contact frame
            mujoco.mj_contactForce(self.model, self.data, i, f6)
            total += sign * (self.data.contact.frame[i].reshape(3, 3).T @ f6[:3])
        return total

    def contacts(self, name: str) -> list[Contact]:
        out, f6 = [], np.empty(6)
        for i, sign in self._touching(name):
            c = self.data.contact[i]
            mujoco.mj_contactForce(self.model, self.data, i, f6)
            normal = sign * c.frame[:3].copy()  # from the fixture to the tool
            half = 0.5 * float(c.dist) * normal
            out.append(Contact(c.pos - half, c.pos + half, normal, float(f6[0]), float(c.dist)))
        return out

    def set_friction(self, mu: float, name: str) -> None:
        self._tool_friction = self._fixture_friction[name] = float(mu)
        self._mix_friction()

    def refresh_contacts(self) -> None:
        self._stale = True
        self._fresh()

    def tool_tip(self) -> tuple[Array, Array]:
        centre, rot = self._platform_frame()
        axis = rot[:, 2]
        return centre - self.tool.length * axis, axis

    def ft_raw(self) -> Array:
        d = self._fresh()
        f, t = self._ft
        return np.concatenate([d.sensordata[f : f + 3], d.sensordata[t : t + 3]])

    def render(self, width: int, height: int, camera: Camera) -> NDArray[np.uint8]:
        renderer = self._renderer(width, height)
        renderer.update_scene(self._fresh(), camera=_free_camera(camera))
        return renderer.render().copy()

    def _renderer(self, width: int, height: int) -> Any:
        current = getattr(self, "_render", None)
        if current is None or (current.width, current.height) != (width, height):
            self.model.vis.global_.offwidth = max(width, self.model.vis.global_.offwidth)
            self.model.vis.global_.offheight = max(height, self.model.vis.global_.offheight)
            self._render = mujoco.Renderer(self.model, height, width)
        return self._render

    def show_camera(self, camera: Camera) -> None:
        if self._viewer is not None:
            cam = _free_camera(camera)
            self._viewer.cam.lookat[:], self._viewer.cam.distance = cam.lookat, cam.distance
            self._viewer.cam.azimuth, self._viewer.cam.elevation = cam.azimuth, cam.elevation

    def close(self) -> None:
        for name in ("_viewer", "_render"):
            handle = getattr(self, name, None)
            if handle is not None:
                handle.close()
                setattr(self, name, None)


def _free_camera(camera: Camera) -> mujoco.MjvCamera:
    """MuJoCo's free camera looking like ``camera`` (PyBullet's yaw 0 looks along +y, MuJoCo's azimuth 90)."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = camera.target
    cam.distance = camera.distance
    cam.azimuth = camera.yaw + 90.0
    cam.elevation = camera.pitch
    return cam

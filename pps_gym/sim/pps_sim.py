"""PPSSim: the PyBullet model of the reconfigurable 3-PPS, driven in the core's conventions."""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np
import pybullet
from numpy.typing import ArrayLike, NDArray

from ..core import Design, complete_pose, joint_coordinates, pose_delta0
from ..core.checks import check_range
from ..core.rotations import euler_from_matrix
from .client import PyBullet
from .config import SimConfig, ToolSpec
from .engine import PhysicsHealth, StartState, checked_targets, guard, held_wrench
from .mechanism import Joints, Mechanism, build_mechanism
from .servo import Servo

__all__ = ["PPSSim", "PhysicsHealth", "StartState"]

_POINT_UPDATE = 10  # physics steps between updates of an external force's world application point
_UNCAPPED = 1e7  # N: the force cap of the constraint springs, far above any force they reach

Array = NDArray[np.float64]
_Sim = TypeVar("_Sim", bound="PPSSim")


class PPSSim:
    """The 3-PPS in its own PyBullet client.

    Each actuator is a position servo (speed limit ``config.actuator_speed_limit``) driving the
    target of :meth:`set_actuator_targets`, in series with the actuator spring ``config.k_actuator``;
    the limb-plane constraint compliance is a spring ``config.k_constraint`` along each n_i. The
    springs are explicit PD forces: PyBullet's PD plugin (``PD_CONTROL``) computes k (q* - q) +
    c (dq* - dq) from the state at the start of every physics step and applies it as the joint force.
    The passive sliders' dampers ``config.passive_damping`` are Bullet's joint damping, the same
    explicit force -c dq: each joint in the PD plugin costs the plugin a state request per step.
    The actuator spring acts on the actuator's own joint (its position is the input l) towards the
    servo's position and speed: the servo is a moving anchor, advanced here after every physics step
    while it moves and sent to the plugin directly (``PyBullet.update_pd`` in ``pps_gym.sim.client``). The
    shape actuator R is position controlled, moving at most ``config.shape_speed_limit`` rad/s towards the target of
    :meth:`set_shape`.

    Parameters
    ----------
    design : the core :class:`~pps_gym.core.Design`; the geometry is generated from it.
    config : physical and numerical settings.
    gui : open the PyBullet GUI instead of the headless DIRECT client.
    home : (z, psi, theta) of the initial pose in metres and radians (at delta = 0: (x, z, theta)).
    tool : optional tool fixed under the MP on the F/T sensor (see :class:`~pps_gym.sim.CellSim`).
    settle_steps : physics steps run at the home targets before the initial state is saved (0: the
        saved state is the exact model pose with unloaded springs).
    """

    def __init__(
        self,
        design: Design,
        config: SimConfig | None = None,
        gui: bool = False,
        home: tuple[float, float, float] = (0.3, 0.0, 0.0),
        tool: ToolSpec | None = None,
        settle_steps: int = 0,
        scenery: bool = True,
    ) -> None:
        self.design = design
        self.scenery = scenery
        self.config = config or SimConfig()
        self.tool = tool
        cfg = self.config
        self._pb = PyBullet(
            cfg.dt,
            cfg.substeps,
            gui,
            cfg.solver_iterations,
            cfg.erp,
            cfg.solver_residual_threshold,
            cfg.contact_breaking_threshold,
        )
        c = self._pb.client
        c.setGravity(0.0, 0.0, self.config.gravity)
        self.mech: Mechanism = build_mechanism(c, design, self.config, tool, scenery)
        for k, body in ((1, self.mech.body), (2, self.mech.bodies["arm_2"]), (3, self.mech.bodies["arm_3"])):
            self._pb.bodies[f"pps_limb_{k}"] = body
        if design.delta == 0.0:
            self.home_pose = np.asarray(pose_delta0(design, *home), dtype=float)
        else:
            self.home_pose = np.asarray(complete_pose(design, *home), dtype=float)
        self._servo = Servo(self.config.actuator_speed_limit, self.config.dt)
        #: what has been read of the current physics state (joint states, the MP frame), cleared whenever
        #: the state changes: the env's sensing, guard and task read the same state several times a step
        self._readings: dict[str, object] = {}
        self._loop_points = [tuple(p) for p in self.mech.platform_points[1:3].tolist()]  # a'_2, a'_3, MP frame
        self.home_inputs = self._write_joint_state(self.home_pose, design.delta)
        self._joints = self.mech.active + self.mech.constraint + self.mech.passive + self.mech.shape
        self._build_extras()
        self._wrench: tuple[Array, Array, Array] | None = None
        self._settle_steps = settle_steps
        self._settle_at(self.home_inputs, design.delta)
        self._pb.save()
        self._starts: list[tuple[int, StartState]] = []  # (PyBullet state id, start state)
        self.reset()

    # ----------------------------------------------------------------- set-up
    def _build_extras(self) -> None:
        """Hook for subclasses: add bodies before the initial state is saved."""

    def _write_joint_state(self, pose: Array, delta: float) -> Array:
        """Put every joint where ``pose`` at shape ``delta`` has it; returns the actuator inputs l (m)."""
        c, m = self._pb.client, self.mech
        self._readings.clear()
        l, d = joint_coordinates(self.design.with_shape(delta=delta), pose)
        for i in range(3):
            c.resetJointState(*m.active.refs[i], float(l[i]))
            c.resetJointState(*m.constraint.refs[i], 0.0)
            c.resetJointState(*m.passive.refs[i], float(d[i]))
        c.resetJointState(*m.shape.refs[0], -delta)
        c.resetJointState(*m.shape.refs[1], delta)
        quat = c.getQuaternionFromEuler([float(pose[3]), float(pose[4]), float(pose[5])])
        c.resetJointStateMultiDof(m.body, m.links["platform"], targetValue=list(quat))
        self._servo.reset(l)
        return l

    def _send_commands(self) -> None:
        """(Re)send every motor command: they are not part of a saved state."""
        c, m, cfg = self._pb.client, self.mech, self.config
        self._joints.control(c, pybullet.VELOCITY_CONTROL, forces=[0.0] * len(self._joints))
        c.setJointMotorControlMultiDof(
            m.body,
            m.links["platform"],
            pybullet.POSITION_CONTROL,
            targetPosition=[0, 0, 0, 1],
            positionGain=0.0,
            velocityGain=0.0,
            force=[0.0, 0.0, 0.0],
        )
        m.constraint.control(  # the actuator springs' anchors move: _send_actuator_springs
            c,
            pybullet.PD_CONTROL,
            targetPositions=[0.0] * 3,
            targetVelocities=[0.0] * 3,
            positionGains=[cfg.k_constraint] * 3,
            velocityGains=[cfg.constraint_damping] * 3,
            forces=[_UNCAPPED] * 3,
        )
        self._send_actuator_springs()
        self._send_shape()

    def _send_actuator_springs(self) -> None:
        """Put the actuator springs under ``PD_CONTROL`` with the servos as anchors (after every reset)."""
        cfg = self.config
        self.mech.active.control(
            self._pb.client,
            pybullet.PD_CONTROL,
            targetPositions=self._servo.positions,
            targetVelocities=self._servo.speeds,
            positionGains=[cfg.k_actuator] * 3,
            velocityGains=[cfg.actuator_damping] * 3,
            forces=[cfg.actuator_max_force] * 3,
        )

    def _move_actuator_springs(self) -> None:
        """Send the servos' new positions and speeds to the actuator springs."""
        cfg = self.config
        self._pb.update_pd(
            self.mech.active.refs,
            self._servo.positions,
            self._servo.speeds,
            cfg.k_actuator,
            cfg.actuator_damping,
            cfg.actuator_max_force,
        )

    def _position_motor(
        self, joints: Joints, targets: list[float], speed: float, force: float, kp: float, kd: float
    ) -> None:
        """Position-controlled joints (PyBullet motor constraints) with a speed and force limit."""
        c = self._pb.client
        for (body, joint), target in zip(joints.refs, targets, strict=True):
            c.setJointMotorControl2(
                body,
                joint,
                pybullet.POSITION_CONTROL,
                targetPosition=target,
                targetVelocity=0.0,
                positionGain=kp,
                velocityGain=kd,
                maxVelocity=speed,
                force=force,
            )

    def _send_shape(self) -> None:
        cfg = self.config
        self._position_motor(
            self.mech.shape,
            [-self._delta_target, self._delta_target],
            cfg.shape_speed_limit,
            cfg.shape_max_torque,
            cfg.shape_position_gain,
            cfg.shape_velocity_gain,
        )

    # ------------------------------------------------------------- commands
    def _settle_at(self, inputs: Array, delta: float) -> None:
        """Command the actuator ``inputs`` (m) and shape ``delta`` (rad), no external wrench, and run the
        settle steps: how home and every start state come to rest before they are saved."""
        self._l_target, self._delta_target, self._wrench = inputs.copy(), delta, None
        self._send_commands()  # the servos stand at ``inputs``: _write_joint_state put them there
        self.step(self._settle_steps)

    def add_start_shape(self, delta: float) -> StartState:
        """Save a further start state: the home (z, psi, theta) at shape ``delta`` (rad, (0, pi/2]), its
        joints written exactly and settled for the same physics steps as home, at its own targets.
        Add every other body first (PyBullet restores a state only into a world of the same bodies); it
        leaves the sim in the new state: :meth:`reset` returns home."""
        delta = check_range("delta", delta, 0.0, math.pi / 2, low_open=True)
        pose = np.asarray(complete_pose(self.design.with_shape(delta=delta), *self.home_pose[2:5]), dtype=float)
        inputs = self._write_joint_state(pose, delta)
        self._settle_at(inputs, delta)
        start = StartState(len(self._starts), delta, inputs)
        self._starts.append((self._pb.save_another(), start))
        return start

    def reset(self, start: int | None = None) -> None:
        """Return to the home pose and shape, or to the start state ``start`` (an index from
        :meth:`add_start_shape`): restores the saved state and resends the commands."""
        self._readings.clear()
        if start is None:
            self._pb.restore()
            self._l_target, self._delta_target = self.home_inputs.copy(), self.design.delta
        else:
            state, saved = self._starts[start]
            self._pb.restore(state)
            self._l_target, self._delta_target = saved.inputs.copy(), saved.delta
        self._wrench = None
        self._servo.reset(self._l_target)  # the saved states are settled: the servos stand at their targets
        self._send_commands()

    def set_actuator_targets(self, l: ArrayLike) -> None:
        """Targets of the three actuators in metres, along f_i from B_i (the core's ``inverse_position``)."""
        self._l_target = checked_targets(l, self.config.actuator_range)
        self._servo.set_targets(self._l_target.tolist())

    def set_shape(self, delta: float) -> None:
        """Target of the shape actuator R: limbs 2 and 3 turn to -delta and +delta (radians, [0, pi/2])."""
        self._delta_target = check_range("delta", delta, 0.0, math.pi / 2)
        self._send_shape()

    def apply_external_wrench(
        self, force: ArrayLike, torque: ArrayLike = (0.0, 0.0, 0.0), point: ArrayLike | None = None
    ) -> None:
        """Hold a world-frame force (N) at ``point`` (world, m; default the MP centre) and a torque (N m)
        until :meth:`clear_external_wrench`. The point is fixed to the MP. The wrench acts on the peg
        link when there is a peg (so that the F/T sensor feels it), else on the MP."""
        self._wrench = held_wrench(force, torque, point, *self._platform_frame())

    def clear_external_wrench(self) -> None:
        """Stop applying the external wrench."""
        self._wrench = None

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps of ``config.dt`` seconds."""
        if not isinstance(n, int | np.integer) or n < 0:
            raise ValueError(f"n must be a non-negative integer number of physics steps, got {n!r}")
        if n == 0:
            return
        try:
            if self._wrench is None:
                self._run(n)
            else:
                self._run_with_wrench(n, *self._wrench)
        finally:
            self._readings.clear()

    def _run(self, n: int) -> None:
        step = self._pb.client.stepSimulation  # bound once: BulletClient builds a partial per attribute access
        servo = self._servo
        for _ in range(n):
            step()
            if servo.moving:
                servo.advance()
                self._move_actuator_springs()

    def _run_with_wrench(self, n: int, force: Array, torque: Array, local: Array) -> None:
        c, body = self._pb.client, self.mech.body
        mp = self.mech.links["peg" if self.tool is not None else "platform"]
        step, servo = c.stepSimulation, self._servo
        flist, tlist, with_torque = force.tolist(), torque.tolist(), bool(np.any(torque))
        point: list[float] = []
        apply_force, apply_torque = c.applyExternalForce, c.applyExternalTorque
        for k in range(n):
            if k % _POINT_UPDATE == 0:  # the point moves with the MP; micrometres per update
                if k:
                    self._readings.clear()  # the state has moved on since the step began
                centre, rot = self._platform_frame()
                point = (centre + rot @ local).tolist()
            apply_force(body, mp, flist, point, pybullet.WORLD_FRAME)
            if with_torque:
                apply_torque(body, mp, tlist, pybullet.WORLD_FRAME)
            step()
            if servo.moving:
                servo.advance()
                self._move_actuator_springs()

    @property
    def control_dt(self) -> float:
        """Duration of one :meth:`control_step`, s (``dt * substeps``)."""
        return self.config.dt * self.config.substeps

    def control_step(self) -> None:
        """Advance one control period: ``config.substeps`` physics steps."""
        self.step(self._pb.substeps)

    # ------------------------------------------------------------ sensing
    def _platform_floats(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The MP centre (x, y, z), m, and rotation (9 floats, row by row) in the world, as PyBullet gives
        them, read once per physics state."""
        frame = self._readings.get("platform_floats")
        if frame is None:
            c = self._pb.client
            state = c.getLinkState(self.mech.body, self.mech.links["platform"], computeForwardKinematics=1)
            frame = self._readings["platform_floats"] = (state[0], c.getMatrixFromQuaternion(state[1]))
        return frame  # type: ignore[return-value]

    def _platform_frame(self) -> tuple[Array, Array]:
        """The MP centre (3,), m, and rotation (3, 3) in the world, read once per physics state (read-only
        arrays, shared by every reader of this state)."""
        frame = self._readings.get("platform")
        if frame is None:
            centre_floats, rot_floats = self._platform_floats()
            centre, rot = np.array(centre_floats), np.array(rot_floats).reshape(3, 3)
            centre.flags.writeable = rot.flags.writeable = False
            frame = self._readings["platform"] = (centre, rot)
        return frame  # type: ignore[return-value]

    def platform_pose(self) -> Array:
        """Ground-truth MP pose [x, y, z, psi, theta, phi] (m, rad) in the core's convention."""
        centre, rot = self._platform_frame()
        return np.concatenate([centre, euler_from_matrix(rot)])

    def actuator_positions(self) -> Array:
        """Measured actuator inputs l_i (3,), metres: the actuator joints (servo position plus spring deflection)."""
        return self.actuator_state()[0]

    def servo_positions(self) -> Array:
        """Positions of the three position servos (3,), m: the actuator inputs with unloaded springs."""
        return np.array(self._servo.positions)

    def actuator_state(self) -> tuple[Array, Array]:
        """Measured actuator inputs (3,), m, and speeds (3,), m/s, from one joint-state query."""
        states = self._joint_states()[:3]
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def shape_angle(self) -> float:
        """Current base shape delta (rad): the mean of the two mirrored R joint angles."""
        s2, s3 = self._joint_states()[9:11]
        return 0.5 * (s3[0] - s2[0])

    def _joint_states(self) -> list[tuple[float, ...]]:
        """PyBullet's states of the actuator, constraint, passive and shape joints (in that order), read
        once per physics state."""
        states = self._readings.get("joints")
        if states is None:
            states = self._readings["joints"] = self._joints.states(self._pb.client)
        return states  # type: ignore[return-value]

    def health(self) -> PhysicsHealth:
        """Guard for the latest step: loop closure, forces, speeds, limits, finiteness."""
        c, m, cfg = self._pb.client, self.mech, self.config
        # plain floats: a dozen small NumPy calls cost more than the physics queries here
        states = self._joint_states()
        q = [s[0] for s in states]
        qd = [s[1] for s in states]
        centre, rot = self._platform_floats()
        closure = 0.0
        for ref, (ax, ay, az) in zip(m.passive.refs[1:], self._loop_points, strict=True):
            slider = c.getLinkState(*ref, computeForwardKinematics=1)[0]
            gap = [
                slider[i] - (centre[i] + rot[3 * i] * ax + rot[3 * i + 1] * ay + rot[3 * i + 2] * az) for i in range(3)
            ]
            closure = max(closure, math.sqrt(gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2]))
        loop_force = max(
            math.sqrt(sum(v * v for v in c.getConstraintState(cid))) for cid in m.loop_constraints.values()
        )
        return guard(cfg, self.design, self._servo.positions, q, qd, centre, rot, closure, loop_force)

    def close(self) -> None:
        """Disconnect the client; idempotent."""
        self._pb.close()

    def __enter__(self: _Sim) -> _Sim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

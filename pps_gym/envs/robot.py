"""The robot side of every 3-PPS task: actuation (actions to targets) and sensing (what a real cell measures).

The observation's MP pose comes from the core's forward kinematics of the measured actuator positions
and shape, and the stiffness measure from the core's 6x6 compliance: never from simulator ground truth.
Both come from :class:`~pps_gym.core.tracking.PoseTracker`, the core's one-pose path for control loops.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..core import Design, InfeasiblePoseError, inverse_position, sensed_shape
from ..core.tracking import PoseTracker
from ..sim import SimConfig, StartState, ToolSpec, make_cell
from .layout import ObsEntry

__all__ = [
    "ACTUATOR_SPEED",
    "HEAD_ENTRIES",
    "TAIL_ENTRIES",
    "CONTROL_PERIOD",
    "POSE_STEP",
    "SHAPE_RANGE",
    "SHAPE_ACTION",
    "SHAPE_ACTIONS",
    "SHAPE_SPEED",
    "Health",
    "Measurement",
    "PPSRobot",
]

Array = NDArray[np.float64]
#: s per env step (the env's ``dt``); the physics steps per env step are CONTROL_PERIOD / sim_config.dt
CONTROL_PERIOD = 0.04
#: m/s of an actuator at action +-1 (actuator mode)
ACTUATOR_SPEED = 0.02
#: rad/s of the shape at action +-1, also the shape actuator's speed limit
SHAPE_SPEED = 2.0
#: rad: the shapes the shape action reaches
SHAPE_RANGE = (math.radians(2.0), math.radians(90.0))
#: what action 3 means: "rate" moves the shape target by up to SHAPE_SPEED; "target" names the shape to
#: reach (-1 -> SHAPE_RANGE[0], +1 -> SHAPE_RANGE[1]), approached at up to SHAPE_SPEED
SHAPE_ACTIONS = ("rate", "target")
#: Index of the shape action in an action (entries 0-2 move the actuators or the pose)
SHAPE_ACTION = 3
#: m/s, rad/s, rad/s of (z, psi, theta) at action +-1 (pose mode)
POSE_STEP = np.array([0.02, 0.1, 0.1])
FT_FILTER = 0.5  # first-order low-pass weight of the newest F/T sample per control step
FT_CLIP = np.array([100.0, 100.0, 100.0, 10.0, 10.0, 10.0])  # N, N m
FK_TOL = 1e-8  # relative tolerance of the forward kinematics: a few nanometres
#: m: in free space (tip 2 mm above the hole top, no contact) the estimated peg tip (forward kinematics
#: of the measured inputs) stays within about 2.7 mm of the simulated one under the scripted, trained and
#: random policies; beyond this the springs hold the mechanism away from the rigid model (a jam the fuzz
#: found at delta = 2 deg). Not checked lower: a peg in the hole stays deflected between contacts.
ESTIMATE_TOLERANCE = 0.005


#: the robot's observation entries that open every task's layout
HEAD_ENTRIES = (
    ObsEntry("actuator_position", 3, 0.0, 0.8, "m"),
    ObsEntry("actuator_velocity", 3, -1.0, 1.0, "m/s"),
    ObsEntry("delta", 1, 0.0, math.pi / 2, "rad"),
    ObsEntry("force", 3, -100.0, 100.0, "N, reaction on the sensor (on the tool: minus it), MP frame, tared, filtered"),
    ObsEntry("torque", 3, -10.0, 10.0, "N m, the reaction on the sensor, MP frame, tared, filtered"),
    ObsEntry("mp_position_estimate", 3, -1.0, 1.0, "m, forward kinematics of measured inputs"),
    ObsEntry("mp_orientation_estimate", 3, -math.pi / 2, math.pi / 2, "rad, psi, theta, phi"),
)
#: the robot's observation entries that close every task's layout
TAIL_ENTRIES = (
    ObsEntry("log10_compliance", 2, -12.0, 4.0, "log10 m/N (tip lateral x), log10 rad/(N m) (about y)"),
    ObsEntry("previous_action", 4, -1.0, 1.0, "-"),
)


def control_config(physics: SimConfig | None = None) -> SimConfig:
    """The simulation settings of the robot: ``physics`` (default ``SimConfig()``) with as many physics
    steps per control step as make ``CONTROL_PERIOD``, and the shape actuator's speed limit."""
    physics = physics or SimConfig()
    substeps = round(CONTROL_PERIOD / physics.dt)
    if substeps < 1 or abs(substeps * physics.dt - CONTROL_PERIOD) > 1e-9:
        raise ValueError(
            f"sim_config.dt must divide the control period {CONTROL_PERIOD:g} s (e.g. 1e-3, 2e-3, 4e-3 s), "
            f"got {physics.dt!r}"
        )
    return dataclasses.replace(physics, substeps=substeps, shape_speed_limit=SHAPE_SPEED)


@dataclass(frozen=True)
class Measurement:
    """What the robot measures after a control step (SI units; estimates from the core's model).

    ``l``, ``l_dot``: actuator positions (m) and speeds (m/s) (3,); ``delta``: shape (rad); ``ft``:
    tared, filtered force/torque at the peg in the MP frame (N, N m) (6,), the reaction on the sensor: the
    force on the tool is its negative, turned into the world frame by the MP orientation; ``pose_estimate``: MP pose
    [x, y, z, psi, theta, phi] (m, rad) from the forward kinematics of ``l`` and ``delta``;
    ``tip_estimate``: the peg tip of that pose (m) (3,); ``compliance_x`` (m/N) and ``compliance_ry``
    (rad/(N m)): the core's compliance at the estimated tip, lateral x and about y.
    """

    l: Array
    l_dot: Array
    delta: float
    ft: Array
    pose_estimate: Array
    tip_estimate: Array
    compliance_x: float
    compliance_ry: float


@dataclass(frozen=True)
class Health:
    """The physics guard's verdict for the latest step: ``ok``, and what was wrong (``reason``, '' if ok)."""

    ok: bool
    reason: str = ""


class PPSRobot:
    """Turns actions into actuator and shape targets and measurements into observations' raw parts."""

    def __init__(
        self,
        design: Design,
        control_mode: str,
        fixed_shape: float | None,
        gui: bool = False,
        physics: SimConfig | None = None,
        scenery: bool = True,
        tool: ToolSpec | None = None,
        shape_action: str = "rate",
        engine: str = "pybullet",
    ) -> None:
        self.design = design
        self.control_mode = control_mode
        self.fixed_shape = fixed_shape
        self.shape_action = shape_action
        self.tool = tool or ToolSpec()  # the tool under the MP, on the F/T sensor
        start = design if fixed_shape is None else design.with_shape(delta=fixed_shape)
        self.config = control_config(physics)
        self.sim = make_cell(engine, start, self.config, gui, tool=self.tool, scenery=scenery)
        self.tool_offset = np.array([0.0, 0.0, -self.tool.length])  # the tip in the MP frame, m
        self.dt = self.sim.control_dt
        # The saved state is the settled home state, whose sensor reading is the bias; read it now:
        # after restoreState the sensor keeps the last computed value until the next step.
        self.home_ft_bias = self.ft_bias = self.sim.ft_raw()
        self._starts: list[tuple[StartState, Array]] = []  # (start state, its F/T bias)
        self.tracker = PoseTracker(
            self.sim.design, self.sim.home_pose, self.config.k_actuator, self.config.k_constraint, self.tool_offset
        )
        self._reset_state()

    def health(self, free_space: bool) -> Health:
        """The simulation's physics guard (:meth:`~pps_gym.sim.PPSSim.health`), plus the pose estimate
        of the last :meth:`sense`: a fault too when no rigid pose fits the measured inputs (the estimate
        is stale), or when, in free space, the estimated peg tip is more than ``ESTIMATE_TOLERANCE``
        from the simulated one (the springs hold the mechanism away from the rigid model: jammed)."""
        guard = self.sim.health()
        if not guard.ok:
            return Health(False, guard.reason)
        if not self.estimate_ok:
            return Health(False, "no rigid pose fits the measured inputs (stale pose estimate)")
        if not free_space:
            return Health(True)
        error = math.dist(self.tracker.tool_point().tolist(), self.sim.tool_tip()[0].tolist())
        if error > ESTIMATE_TOLERANCE:
            return Health(
                False, f"estimated peg tip {error * 1e3:.1f} mm from the simulated one in free space (jammed)"
            )
        return Health(True)

    def _reset_state(self, start: StartState | None = None, ft_bias: Array | None = None) -> None:
        """The commands, estimates and filters of the home state, or of the start state ``start``."""
        self.estimate_ok = True
        self.previous_action = np.zeros(4)
        self.l_cmd = (self.sim.home_inputs if start is None else start.inputs).copy()
        self.q_cmd = self.sim.home_pose[2:5].copy()
        self.delta_cmd = self.sim.design.delta if start is None else start.delta
        self.tracker.set_shape(self.delta_cmd)
        self.tracker.reset(self.sim.home_pose)  # only its (z, psi, theta): the same at every start shape
        self.ft_bias = self.home_ft_bias if ft_bias is None else ft_bias
        self.ft = np.zeros(6)

    def add_start_shapes(self, shapes: tuple[float, ...]) -> None:
        """Let episodes start at these shapes (rad) too: each is settled and saved once
        (:meth:`~pps_gym.sim.PPSSim.add_start_shape`), after the task has built its scene, with its F/T bias."""
        for delta in shapes:
            self._starts.append((self.sim.add_start_shape(delta), self.sim.ft_raw()))
        self.sim.reset()

    def reset(self, rng: np.random.Generator | None = None) -> None:
        """Back to the settled home state or, after :meth:`add_start_shapes`, to the settled state of one of
        those shapes drawn uniformly with ``rng`` (the env's ``np_random``; nothing is drawn without them)."""
        if not self._starts:
            self.sim.reset()
            self._reset_state()
            return
        if rng is None:
            raise ValueError("reset needs rng when there are start shapes")
        start, bias = self._starts[int(rng.integers(len(self._starts)))]
        self.sim.reset(start.index)
        self._reset_state(start, bias)

    def shape_design(self, delta: float) -> Design:
        """The robot's design at the sensed shape ``delta`` (rad; floored as the core's models take it)."""
        return self.sim.design.with_shape(delta=sensed_shape(delta))

    def apply(self, action: Array) -> None:
        """Set targets from an action in [-1, 1]^4 (already checked: :meth:`check_action`)."""
        self.previous_action = np.array(action, dtype=float)
        delta_now = self.sim.shape_angle()
        if self.control_mode == "pose":
            q = self.q_cmd + action[:3] * POSE_STEP * self.dt
            try:
                l = np.asarray(inverse_position(self.shape_design(delta_now), *q))
                self.q_cmd, self.l_cmd = q, l
            except InfeasiblePoseError:
                pass  # out of reach: hold
        else:
            self.l_cmd = self.l_cmd + action[:3] * ACTUATOR_SPEED * self.dt
        lo, hi = self.config.actuator_range
        self.l_cmd = np.clip(self.l_cmd, lo + 0.01, hi - 0.01)
        self.sim.set_actuator_targets(self.l_cmd)
        if self.fixed_shape is None:
            self.delta_cmd = self._shape_command(float(action[SHAPE_ACTION]))
            self.sim.set_shape(self.delta_cmd)

    def _shape_command(self, a: float) -> float:
        """The next commanded shape (rad) for the shape action ``a`` in [-1, 1] (see ``SHAPE_ACTIONS``)."""
        step = SHAPE_SPEED * self.dt
        lo, hi = SHAPE_RANGE
        if self.shape_action == "rate":
            return min(max(self.delta_cmd + a * step, lo), hi)
        target = lo + 0.5 * (a + 1.0) * (hi - lo)
        return min(max(self.delta_cmd + min(max(target - self.delta_cmd, -step), step), lo), hi)

    def sense(self, rng: np.random.Generator, ft_noise: tuple[float, float], stepped: bool = True) -> Measurement:
        """Measurements after a control step (the F/T filter advances by one sample).

        ``stepped=False`` right after a reset: the sensor still holds the value of the last step before
        the state was restored, so the tared reading of the home state (zero) is used instead.
        """
        sim = self.sim
        l, l_dot = sim.actuator_state()
        delta = sim.shape_angle()
        tracker = self.tracker
        try:
            tracker.update(l, sensed_shape(delta), tol=FK_TOL)
            self.estimate_ok = True
        except InfeasiblePoseError:
            self.estimate_ok = False  # the estimate is the last one; health() reports the fault
        force_noise, torque_noise = ft_noise
        noise = rng.normal(0.0, (force_noise,) * 3 + (torque_noise,) * 3)  # the draws of two 3-vectors, in one call
        raw = sim.ft_raw() if stepped else self.ft_bias
        self.ft = (1 - FT_FILTER) * self.ft + FT_FILTER * (raw - self.ft_bias + noise)
        self.ft = np.minimum(np.maximum(self.ft, -FT_CLIP), FT_CLIP)  # np.clip, without its Python overhead
        comp = tracker.tool_compliance()
        return Measurement(
            l=l,
            l_dot=l_dot,
            delta=delta,
            ft=self.ft.copy(),
            pose_estimate=tracker.pose,  # a fresh array
            tip_estimate=tracker.tool_point(),
            compliance_x=float(comp[0, 0]),
            compliance_ry=float(comp[4, 4]),
        )

    def observation(self, m: Measurement) -> dict[str, Array]:
        """The robot's entries of the observation (``HEAD_ENTRIES`` and ``TAIL_ENTRIES``), by name."""
        log_compliance = [math.log10(max(m.compliance_x, 1e-12)), math.log10(max(m.compliance_ry, 1e-12))]
        return {
            "actuator_position": m.l,
            "actuator_velocity": m.l_dot,
            "delta": np.array([m.delta]),
            "force": m.ft[:3],
            "torque": m.ft[3:],
            "mp_position_estimate": m.pose_estimate[:3],
            "mp_orientation_estimate": m.pose_estimate[3:],
            "log10_compliance": np.array(log_compliance),
            "previous_action": self.previous_action,
        }

    def check_action(self, action: object) -> Array:
        """``action`` as a float array clipped to [-1, 1]; a wrong shape, NaN or inf raise ValueError."""
        a = np.asarray(action, dtype=float)
        if a.shape != (4,):
            raise ValueError(f"action must have shape (4,), got {a.shape}")
        values = a.tolist()  # four floats: plain Python is faster here than NumPy's small-array calls
        if not all(map(math.isfinite, values)):
            raise ValueError(f"action must be finite, got {a}")
        return np.array([min(max(v, -1.0), 1.0) for v in values])

    def commanded_tool_points(self, l_meas: Array) -> tuple[Array, Array]:
        """Tip and top of the tool where the rigid model puts them for the commanded inputs.

        One Newton step from the current estimate (the commanded and measured inputs differ by the
        spring deflections, micrometres to a millimetre, so the step's error is negligible).
        """
        try:
            pose = self.tracker.pose_after(self.l_cmd - l_meas)
        except np.linalg.LinAlgError:
            pose = self.tracker.pose
        return self.tracker.tool_point(pose), pose[:3]

    def close(self) -> None:
        """Disconnect the simulation."""
        self.sim.close()

"""PPS-Track-v0: the tool follows a pose path while side loads push it (stiffness wins).

:class:`TrackTask` owns the path (waypoints drawn per episode), the load schedule, the task's part of
the observation, the reward, the ends and the episode's bookkeeping. The target of every step is a
pose q* = (z, psi, theta) of the MP; the tool's target is where the core's kinematics put the tool for
q* (its tip and its base, the MP centre). The error is the larger of the two point errors, so it sees
both the tool's position and its axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ...core import Design, complete_pose
from ...core.checks import check_range
from ...core.rotations import euler_zyx
from ...sim import WorkCell
from ..config import check_weights, from_mapping, pair, scenario_vector, setting
from ..core import ROBOT_INFO_KEYS, EpisodeMetric, StepResult, Task, reward_info_keys
from ..layout import ObsEntry
from ..pps_env import PPSTaskEnv
from ..robot import Measurement, PPSRobot

__all__ = [
    "PATH_STEPS",
    "TRACK_INFO_KEYS",
    "TRACK_OBS_LAYOUT",
    "TRACK_REWARD_TERMS",
    "PPSTrackEnv",
    "TrackPath",
    "TrackRandomisation",
    "TrackRewardWeights",
    "TrackScenario",
    "TrackTask",
]

Array = NDArray[np.float64]
WAYPOINTS = 3  # per episode, after the start pose
SEGMENT_STEPS = 40  # control steps from one waypoint to the next (1.6 s)
HOLD_STEPS = 20  # control steps holding the last waypoint (0.8 s)
#: 140 steps = 5.6 s: the path's end ends the episode
PATH_STEPS = WAYPOINTS * SEGMENT_STEPS + HOLD_STEPS


@dataclass(frozen=True)
class TrackRandomisation:
    """Per-episode randomisation of PPS-Track-v0, drawn from the env's ``np_random`` only.

    - feed_depth : (min, max) depth of each waypoint below the start height, m.
    - tilt : half range of each waypoint's psi and theta, rad.
    - load_force : largest side load on the tool, N: horizontal, its direction and size redrawn every
      ``load_period`` s (a process force such as a cutting or cable force).
    - load_point : where the load acts along the tool, as a fraction of its length above the tip (0: at
      the tip, 1: at the MP).
    - ft_noise_force, ft_noise_torque : white noise of the F/T sensor, N and N m.
    """

    feed_depth: tuple[float, float] = (0.008, 0.016)
    tilt: float = math.radians(1.5)
    load_force: float = 6.0
    load_period: float = 0.4
    load_point: float = 0.5
    ft_noise_force: float = 0.2
    ft_noise_torque: float = 0.01

    def __post_init__(self) -> None:
        pair("feed_depth", self.feed_depth, 0.0, 0.03)
        check_range("tilt", self.tilt, 0.0, math.radians(5))
        check_range("load_force", self.load_force, 0.0, 50.0)
        check_range("load_period", self.load_period, 0.04, 100.0)
        check_range("load_point", self.load_point, 0.0, 1.0)
        check_range("ft_noise_force", self.ft_noise_force, 0.0, 10.0)
        check_range("ft_noise_torque", self.ft_noise_torque, 0.0, 1.0)


@dataclass(frozen=True)
class TrackRewardWeights:
    """The reward is the sum of these terms (each reported in ``info["reward_terms"]``)."""

    tracking: float = setting(
        1.0, "per step, tracking * (1 - tanh(e / error_scale)) for the tool pose error e: 1 on the path"
    )
    error_scale: float = setting(1e-3, "m: the error over which the tracking term falls off")
    lost_error: float = setting(0.02, "m: a tool pose error above it is a lost tool, a failure that ends the episode")
    failure: float = setting(10.0, "once, subtracted on a lost tool or a physics fault")
    action: float = setting(0.01, "per step, minus the squared norm of the action")

    def __post_init__(self) -> None:
        check_weights(self)
        check_range("error_scale", self.error_scale, 1e-5, 0.1)
        check_range("lost_error", self.lost_error, 1e-3, 0.1)


@dataclass(frozen=True)
class TrackScenario:
    """One episode's path: ``waypoints`` (WAYPOINTS, 3) of (dz m, dpsi rad, dtheta rad), the change of
    the MP pose from the start pose (level, at the home height; dz negative: down)."""

    waypoints: Array

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> TrackScenario:
        """Explicit scenario for ``reset(options={"scenario": {"waypoints": [[dz, psi, theta], ...]}})``."""
        unknown = sorted(set(d) - {"waypoints"})
        if unknown:
            raise ValueError(f"scenario has unknown keys {unknown}; allowed: ['waypoints']")
        w = scenario_vector(d, "waypoints", 3 * WAYPOINTS).reshape(WAYPOINTS, 3)
        if np.any(np.abs(w[:, 0]) > 0.03) or np.any(np.abs(w[:, 1:]) > math.radians(5)):
            raise ValueError("scenario waypoints must have |dz| <= 0.03 m and |psi|, |theta| <= 5 deg")
        return cls(w)


def _smoothstep(u: float) -> tuple[float, float]:
    """Minimum-jerk blend s(u) = 10u^3 - 15u^4 + 6u^5 and ds/du, for u in [0, 1]."""
    u = min(max(u, 0.0), 1.0)
    return u**3 * (10 - 15 * u + 6 * u * u), 30 * u * u * (1 - u) ** 2


class TrackPath:
    """The target pose q*(step) = (z m, psi rad, theta rad) through the waypoints, and its rate."""

    def __init__(self, start: Array, waypoints: Array, dt: float) -> None:
        self.points = np.vstack([start, start + waypoints])
        self.dt = dt

    def at(self, step: int) -> tuple[Array, Array]:
        """Target pose and its rate (m/s, rad/s) after ``step`` control steps."""
        seg = min(step // SEGMENT_STEPS, WAYPOINTS)
        if seg >= WAYPOINTS:
            return self.points[-1].copy(), np.zeros(3)
        s, ds = _smoothstep((step - seg * SEGMENT_STEPS) / SEGMENT_STEPS)
        a, b = self.points[seg], self.points[seg + 1]
        return a + s * (b - a), ds * (b - a) / (SEGMENT_STEPS * self.dt)


#: reward term names, in the order of ``info["reward_terms"]``; each also appears flat as ``reward_<term>``
TRACK_REWARD_TERMS = ("tracking", "failure", "action")

#: info key -> meaning and unit: every step's info and the reset info (which adds ``scenario``)
TRACK_INFO_KEYS: dict[str, str] = {
    "is_success": "bool: the path is complete, the tool was never lost (error above lost_error) and the RMS "
    "tool pose error is at most success_error",
    "tracking_error": "m: tool pose error after this step (the larger of the tip's and the MP centre's "
    "distance from their targets)",
    "tip_error": "m: the tip's distance from its target",
    "rms_tracking_error": "m: root mean square of tracking_error over the episode's steps so far",
    "max_tracking_error": "m: largest tracking_error so far in the episode",
    "load_force": "N: size of the side load on the tool during this step",
    "path_phase": "-: fraction of the path done (1 at its end)",
    **ROBOT_INFO_KEYS,
    **reward_info_keys(TRACK_REWARD_TERMS),
}


class TrackTask(Task):
    """Pose tracking under side loads on the :class:`~pps_gym.sim.WorkCell` shared with the robot."""

    entries = (
        ObsEntry("target_pose", 3, -1.0, 1.0, "m, rad: the path's MP pose now (z, psi, theta)"),
        ObsEntry("target_pose_rate", 3, -1.0, 1.0, "m/s, rad/s: its rate of change"),
        ObsEntry("pose_error_estimate", 3, -0.1, 0.1, "m, rad: target minus estimated (z, psi, theta)"),
        ObsEntry("path_phase", 1, 0.0, 1.0, "-: fraction of the path done"),
    )
    reward_terms = TRACK_REWARD_TERMS
    info_keys = TRACK_INFO_KEYS
    episode_metrics = (
        EpisodeMetric("rms_tracking_error", "RMS tool pose error (mm)", 1e3),
        EpisodeMetric("max_tracking_error", "max tool pose error (mm)", 1e3),
    )

    def __init__(
        self,
        sim: WorkCell,
        design: Design,
        rand: TrackRandomisation,
        weights: TrackRewardWeights,
        success_error: float,
    ) -> None:
        super().__init__(sim)
        self.success_error = success_error
        self.design = design  # the target tool pose is the core's kinematics of the target MP pose
        self.rand = rand
        self.w = weights
        self.tool_offset = np.array([0.0, 0.0, -sim.tool_spec.length])  # the tip in the MP frame, m
        self.start = np.asarray(sim.home_pose[2:5], dtype=float)
        self.scenario: TrackScenario | None = None
        # the episode's state, set again by reset and after every control step
        self.path = TrackPath(self.start, np.zeros((WAYPOINTS, 3)), sim.control_dt)
        self.steps, self._next_load = 0, 0  # control steps since the reset; the step of the next load draw
        self._load = np.zeros(3)  # N
        self._sq_sum, self.max_error = 0.0, 0.0  # m^2, m
        self._tip, self._axis = np.zeros(3), np.array([0.0, 0.0, 1.0])
        self.tip_error, self.error = 0.0, 0.0  # m

    @property
    def ft_noise(self) -> tuple[float, float]:
        """White noise of the F/T sensor (N, N m) that the robot's sensing adds."""
        return (self.rand.ft_noise_force, self.rand.ft_noise_torque)

    def sample(self, rng: np.random.Generator) -> TrackScenario:
        """An episode\'s scenario drawn from ``rng`` under the task\'s randomisation."""
        r = self.rand
        dz = -rng.uniform(*r.feed_depth, size=WAYPOINTS)
        tilt = rng.uniform(-r.tilt, r.tilt, size=(WAYPOINTS, 2))
        return TrackScenario(np.c_[dz, tilt])

    def reset(self, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        if options and "scenario" in options:
            self.scenario = TrackScenario.from_dict(options["scenario"])
        else:
            self.scenario = self.sample(rng)
        self.path = TrackPath(self.start, self.scenario.waypoints, self.sim.control_dt)
        self.steps = 0
        self._load = np.zeros(3)
        self._next_load = 0
        self._sq_sum = 0.0
        self.max_error = 0.0
        self._measure()

    # ------------------------------------------------------------------ step
    def target_points(self, step: int) -> tuple[Array, Array]:
        """World targets of the tool tip and the MP centre after ``step`` control steps, m."""
        q, _ = self.path.at(step)
        pose = np.asarray(complete_pose(self.design, *q))
        return pose[:3] + euler_zyx(*pose[3:]) @ self.tool_offset, pose[:3]

    def _measure(self) -> None:
        tip, axis = self.sim.tool_tip()
        self._tip, self._axis = tip, axis
        tip_t, base_t = self.target_points(self.steps)
        self.tip_error = float(np.linalg.norm(tip - tip_t))
        self.error = max(self.tip_error, float(np.linalg.norm(tip - self.tool_offset[2] * axis - base_t)))

    def before_physics(self, rng: np.random.Generator) -> None:
        """Hold the side load, a new one every ``load_period``, at its point along the tool."""
        if self.rand.load_force <= 0:
            self.sim.clear_external_wrench()
            return
        if self.steps >= self._next_load:
            angle, size = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.0, self.rand.load_force)
            self._load = np.array([size * math.cos(angle), size * math.sin(angle), 0.0])
            self._next_load = self.steps + max(1, round(self.rand.load_period / self.sim.control_dt))
        point = self._tip + self.rand.load_point * self.sim.tool_spec.length * self._axis
        self.sim.apply_external_wrench(self._load, point=point)

    def after_physics(self) -> None:
        self.steps += 1
        self._measure()
        self._sq_sum += self.error**2
        self.max_error = max(self.max_error, self.error)

    def evaluate(self, robot: PPSRobot, m: Measurement, action: Array) -> StepResult:
        health = robot.health(free_space=True)  # nothing touches the tool: it is always in free space
        lost = self.error > self.w.lost_error
        failure = (not health.ok) or lost
        done = self.steps >= PATH_STEPS  # the path's end ends the episode, a success or not
        success = done and not failure and self.rms_error <= self.success_error
        terms = {
            "tracking": self.w.tracking * (1.0 - math.tanh(self.error / self.w.error_scale)),
            "failure": -self.w.failure if failure else 0.0,
            "action": -self.w.action * float(np.dot(action, action)),
        }
        info = self.info(m, health, success, terms)
        return StepResult(float(sum(terms.values())), bool(done or failure), info)

    # ------------------------------------------------------------ observation
    def observation(self, m: Measurement) -> dict[str, Array]:
        q, rate = self.path.at(self.steps)
        est = np.array([m.pose_estimate[2], m.pose_estimate[3], m.pose_estimate[4]])
        return {
            "target_pose": q,
            "target_pose_rate": rate,
            "pose_error_estimate": q - est,
            "path_phase": np.array([min(self.steps / PATH_STEPS, 1.0)]),
        }

    @property
    def rms_error(self) -> float:
        """Root mean square of the tool pose error over the episode's steps so far, m."""
        return math.sqrt(self._sq_sum / self.steps) if self.steps else self.error

    def task_info(self) -> dict[str, Any]:
        return {
            "tracking_error": self.error,
            "tip_error": self.tip_error,
            "rms_tracking_error": self.rms_error,
            "max_tracking_error": self.max_error,
            "load_force": float(np.linalg.norm(self._load)),
            "path_phase": min(self.steps / PATH_STEPS, 1.0),
        }


#: name -> entry; the observation is their concatenation, in this order
TRACK_OBS_LAYOUT = TrackTask.layout()


class PPSTrackEnv(PPSTaskEnv):
    """Pose tracking under process loads with a reconfigurable 3-PPS manipulator: stiffness wins.

    Description
    -----------
    The tool (the 94 mm, 10 mm square tool of PPS-Insert-v0, tip at the remote centre of compliance)
    follows a 5.6 s path through three waypoints: each lowers the MP by 8-16 mm from the start and tilts
    it by up to 1.5 deg about x and y, reached with minimum-jerk blends of 1.6 s; the last is held for
    0.8 s.
    A horizontal side load of up to 6 N (a process force) pushes the tool's middle; its direction and
    size change every 0.4 s. The star shape (delta = 60 deg) holds the tool on its path; near the
    singular shape the same loads turn the tool about the remote centre of compliance, so its axis
    strays: the error counts the tool's tip and its base (the MP centre), so a tilted tool is an error.

    @action_space@

    @observation_space@

    @rewards@

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``). The waypoints are drawn
    from ``np_random``; ``reset(options={"scenario": {"waypoints": [[dz, dpsi, dtheta], ...]}})`` sets
    them (three rows, m and rad, relative to the start pose).

    Episode End
    -----------
    Terminated at the path's end (140 steps, 5.6 s: a success when the RMS tool pose error is at most
    ``success_error``, default 7 mm, which holding still never meets), when the tool pose error exceeds
    ``lost_error`` (20 mm) or on a physics fault (failures). The registered time limit (160 steps) is a
    backstop.

    @info_and_arguments@

    @rendering@

    Version History
    ---------------
    v0: initial release.
    """

    def __init__(
        self,
        randomisation: TrackRandomisation | dict[str, Any] | None = None,
        reward_weights: TrackRewardWeights | dict[str, Any] | None = None,
        success_error: float = 0.007,
        **shared: Any,
    ) -> None:
        self.randomisation = from_mapping(TrackRandomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(TrackRewardWeights, reward_weights, "reward_weights")
        self.success_error = check_range("success_error", success_error, 1e-4, 0.05)
        own = {"randomisation": randomisation, "reward_weights": reward_weights, "success_error": success_error}
        super().__init__(own, **shared)
        weights = self.reward_weights
        self.start(TrackTask(self.robot.sim, self.design, self.randomisation, weights, self.success_error))

    task_class = TrackTask
    REWARD_WEIGHTS = TrackRewardWeights
    ARGUMENTS: ClassVar[dict[str, str]] = {
        "randomisation": "a TrackRandomisation, or a mapping of some of its fields: the path's waypoints and the side "
        "loads",
        "reward_weights": "a TrackRewardWeights, or a mapping of some of its fields",
        "success_error": "m in [1e-4, 0.05]: the largest RMS tool pose error over the path that is a success",
    }
    task: TrackTask

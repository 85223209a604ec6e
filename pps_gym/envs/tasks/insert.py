"""PPS-Insert-v0: peg-in-hole with a 3-PPS manipulator that chooses its own base shape.

The module holds the whole task: its settings (:class:`Randomisation`, :class:`RewardWeights`), the pure
rules (:class:`InsertRules`: scenario sampling, disturbance draws, reward, success, failure, on the
quantities it is handed), the task on the shared cell (:class:`InsertTask`: the hole fixture, the
episode's scenario and estimates, the disturbance schedule, the task's observation entries and
bookkeeping, each step's info) and the env (:class:`PPSInsertEnv`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...core.checks import check_range
from ...sim import CellSim, FixtureSpec, HoleSpec
from ..config import from_mapping, pair, scenario_vector, values_in_range
from ..core import ROBOT_INFO_KEYS, EpisodeMetric, StepResult, Task, reward_info_keys, robot_info
from ..layout import ObsEntry, ObsLayout
from ..pps_env import PPSTaskEnv
from ..robot import Health, Measurement, PPSRobot
from ..thresholds import COMPLIANT_SHAPE_DEG, CONTACT_FORCE, FREE_SPACE_HEIGHT, STAR_SHAPE_DEG

__all__ = [
    "CLEARANCE_RANGE",
    "CRITIC_ENTRIES",
    "CRITIC_OBS_LAYOUT",
    "INFO_KEYS",
    "OBS_LAYOUT",
    "REWARD_TERMS",
    "InsertRules",
    "InsertTask",
    "PPSInsertEnv",
    "Randomisation",
    "RewardWeights",
    "Scenario",
    "StepState",
]

#: m, diametral: the hole clearances PPS-Insert-v0 builds
CLEARANCE_RANGE = (1e-4, 2e-3)
MAX_CLEARANCES = 8  # hole bodies one env may build for clearance randomisation


@dataclass(frozen=True)
class Randomisation:
    """Per-episode randomisation, drawn from the environment's ``np_random`` only.

    - hole_offset_x, hole_offset_y : half range of the hole's lateral offset from the tip's start, m.
      x is the compliant direction (the peg reaches it by tilting about y, the axis of the free
      rotation at the near-singular shape).
    - hole_tilt : half range of the hole axis tilt about y, rad (about x: a fifth of it).
    - start_height : (min, max) height of the tip above the hole top at the start, m.
    - friction : (min, max) friction coefficient of peg and hole.
    - hole_noise_position, hole_noise_angle : standard deviation of the hole pose estimate, m and rad
      (one estimate per episode, clipped at 3 sigma).
    - ft_noise_force, ft_noise_torque : white noise of the F/T sensor, N and N m.
    - disturbance_force : largest lateral force on the peg (at its middle) in free space, N; its
      direction and size are redrawn every ``disturbance_period`` s.
    - clearances : diametral hole clearances, m, one drawn uniformly per episode (each a hole body built
      once with the env); empty (the default): every episode has the env's ``clearance``.
    """

    hole_offset_x: float = 0.004
    hole_offset_y: float = 0.0005
    hole_tilt: float = math.radians(2.5)
    start_height: tuple[float, float] = (0.010, 0.016)
    friction: tuple[float, float] = (0.2, 0.4)
    hole_noise_position: float = 1e-3
    hole_noise_angle: float = math.radians(0.5)
    ft_noise_force: float = 0.2
    ft_noise_torque: float = 0.01
    disturbance_force: float = 3.0
    disturbance_period: float = 0.4
    clearances: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        check_range("hole_offset_x", self.hole_offset_x, 0.0, 0.02)
        check_range("hole_offset_y", self.hole_offset_y, 0.0, 0.02)
        check_range("hole_tilt", self.hole_tilt, 0.0, math.radians(10))
        pair("start_height", self.start_height, 0.0, 0.1)
        pair("friction", self.friction, 0.0, 2.0)
        check_range("hole_noise_position", self.hole_noise_position, 0.0, 0.01)
        check_range("hole_noise_angle", self.hole_noise_angle, 0.0, math.radians(5))
        check_range("ft_noise_force", self.ft_noise_force, 0.0, 10.0)
        check_range("ft_noise_torque", self.ft_noise_torque, 0.0, 1.0)
        check_range("disturbance_force", self.disturbance_force, 0.0, 50.0)
        check_range("disturbance_period", self.disturbance_period, 0.01, 100.0)
        clearances = values_in_range("clearances", self.clearances, (0, MAX_CLEARANCES), *CLEARANCE_RANGE, "m")
        object.__setattr__(self, "clearances", clearances)

    def scaled(self, difficulty: float) -> Randomisation:
        """This randomisation with its uncertainties scaled by ``difficulty`` in [0, 1] (a curriculum's
        stage): the hole's offsets and tilt, the estimate noise and the disturbance force; 1 is itself.
        Start heights, friction, the F/T noise, the disturbance period and the clearances stay."""
        d = check_range("difficulty", difficulty, 0.0, 1.0)
        return dataclasses.replace(
            self,
            hole_offset_x=d * self.hole_offset_x,
            hole_offset_y=d * self.hole_offset_y,
            hole_tilt=d * self.hole_tilt,
            hole_noise_position=d * self.hole_noise_position,
            hole_noise_angle=d * self.hole_noise_angle,
            disturbance_force=d * self.disturbance_force,
        )


@dataclass(frozen=True)
class RewardWeights:
    """Weights of the reward terms (each term is reported in ``info["reward_terms"]``).

    - positioning : per step in free space, the decrease of the tip's lateral error e to the hole axis
      (capped at 10 mm) per millimetre; a decrease is credited in proportion to how stiff the shape
      is (0 at delta <= 20 deg, 1 at >= 60 deg), an increase always costs.
    - free_shape : per step in free space, minus how far the shape is from the star shape: 1 minus the
      positioning term's stiffness credit (0 at delta >= 60 deg, 1 at <= 20 deg), so that turning
      compliant costs for every step before the touch it is for (0, the default: off).
    - force : per step, minus (contact force - force_free) / 10 N when above ``force_free`` N.
    - peak : per step, minus the rise of the episode's peak contact force above ``force_free`` N, / 10 N:
      over an episode it sums to minus (peak - force_free) / 10 N, the evaluation's peak-force metric,
      paid when the peak is reached (0, the default: off).
    - insertion : per step, the depth gained (counted from 30 mm above the hole top to the success
      depth) divided by the success depth (15 mm): a potential difference.
    - success : once, on success. failure : once, subtracted on damage or a physics fault.
    - action : per step, minus the squared norm of the action.
    """

    positioning: float = 0.25
    free_shape: float = 0.0
    force: float = 0.2
    force_free: float = 5.0
    peak: float = 0.0
    insertion: float = 1.0
    success: float = 10.0
    failure: float = 5.0
    action: float = 0.01

    def __post_init__(self) -> None:
        for f in fields(self):
            check_range(f.name, getattr(self, f.name), 0.0, 1e6)


Array = NDArray[np.float64]
SUCCESS_DEPTH = 0.015  # m below the hole top along its axis
EASY_SUCCESS_DEPTH = 0.002  # m: the success depth of a curriculum's first stage (difficulty 0)
APPROACH_DEPTH = 0.03  # m above the hole top where the depth potential starts
LATERAL_CAP = 0.01  # m: lateral errors beyond it earn no positioning potential


@dataclass(frozen=True)
class Scenario:
    """One episode's hidden truth and its estimates (world frame, m and rad)."""

    hole_offset: Array  # lateral (x, y) of the hole axis from the start tip
    start_height: float  # tip above the hole top at the start
    hole_tilt: Array  # (about x, about y)
    friction: float
    position_error: Array  # estimate minus truth, (3,)
    angle_error: Array  # estimate minus truth, (2,)
    clearance: float | None = None  # diametral, m; None: the env's

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> Scenario:
        """Explicit scenario for ``reset(options={"scenario": {...}})``; missing keys are zero (a missing
        ``clearance``: the env's)."""
        allowed = {"hole_offset", "start_height", "hole_tilt", "friction", "position_error", "angle_error", "clearance"}
        unknown = sorted(set(d) - allowed)
        if unknown:
            raise ValueError(f"scenario has unknown keys {unknown}; allowed: {sorted(allowed)}")

        height = float(d.get("start_height", 0.012))  # type: ignore[arg-type]
        friction = float(d.get("friction", 0.3))  # type: ignore[arg-type]
        if not (0.0 <= height <= 0.1 and 0.0 <= friction <= 2.0):
            raise ValueError("scenario start_height must be in [0, 0.1] m and friction in [0, 2]")
        return cls(
            scenario_vector(d, "hole_offset", 2),
            height,
            scenario_vector(d, "hole_tilt", 2),
            friction,
            scenario_vector(d, "position_error", 3),
            scenario_vector(d, "angle_error", 2),
            _scenario_clearance(d.get("clearance")),
        )


def _scenario_clearance(value: object) -> float | None:
    """An explicit scenario's clearance (m, in ``CLEARANCE_RANGE``), or None for the env's."""
    if value is None:
        return None
    if not isinstance(value, int | float):
        raise ValueError(f"scenario clearance must be a number of metres, got {value!r}")
    return check_range("scenario clearance", value, *CLEARANCE_RANGE)


@dataclass
class StepState:
    """What the task needs after each control step (true values unless said)."""

    tip_lateral: float  # m, tip distance from the hole axis (in the hole frame)
    depth: float  # m, tip below the hole top along the axis (negative above)
    contact_force: float  # N
    delta: float  # rad, current shape
    action: Array
    physics_ok: bool


class InsertRules:
    """Scenario sampling, disturbance draws, reward, success and failure for peg-in-hole with shape
    switching; knows nothing of the simulator."""

    def __init__(
        self, randomisation: Randomisation, weights: RewardWeights, clearance: float, damage_force: float
    ) -> None:
        self.rand = randomisation
        self.w = weights
        self.clearance = clearance
        self.damage_force = damage_force
        self.success_depth = SUCCESS_DEPTH
        self._prev_depth = 0.0
        self._prev_lateral = 0.0
        self._prev_peak = 0.0

    def sample(self, rng: np.random.Generator) -> Scenario:
        """Draw a scenario from ``rng`` (the environment's ``np_random``)."""
        r = self.rand
        offset = rng.uniform([-r.hole_offset_x, -r.hole_offset_y], [r.hole_offset_x, r.hole_offset_y])
        tilt = rng.uniform(-r.hole_tilt, r.hole_tilt) * np.array([0.2 * rng.uniform(-1, 1), 1.0])
        pos_err = np.clip(
            rng.normal(0.0, r.hole_noise_position, 3), -3 * r.hole_noise_position, 3 * r.hole_noise_position
        )
        ang_err = np.clip(rng.normal(0.0, r.hole_noise_angle, 2), -3 * r.hole_noise_angle, 3 * r.hole_noise_angle)
        height, friction = float(rng.uniform(*r.start_height)), float(rng.uniform(*r.friction))
        clearance = r.clearances[int(rng.integers(len(r.clearances)))] if r.clearances else None  # drawn last
        return Scenario(offset, height, tilt, friction, pos_err, ang_err, clearance)

    def disturbance(self, rng: np.random.Generator) -> Array:
        """A new lateral disturbance force (3,), N."""
        angle = rng.uniform(0.0, 2 * math.pi)
        size = rng.uniform(0.0, self.rand.disturbance_force)
        return np.array([size * math.cos(angle), size * math.sin(angle), 0.0])

    def start(self, depth: float, lateral: float) -> None:
        """Begin an episode from the tip's depth and lateral error (m)."""
        self._prev_depth = depth
        self._prev_lateral = lateral
        self._prev_peak = 0.0

    def is_success(self, s: StepState) -> bool:
        """Whether the step state ``s`` is an insertion: deep enough and within the clearance of the axis."""
        # within the clearance: half of it geometrically, the rest absorbs the contact margin
        return s.depth >= self.success_depth and s.tip_lateral <= self.clearance

    def is_failure(self, s: StepState) -> bool:
        """Whether ``s`` ends the episode as a failure: a physics fault, or a contact force above damage_force."""
        return (not s.physics_ok) or s.contact_force > self.damage_force

    def reward(self, s: StepState, success: bool, failure: bool) -> tuple[float, dict[str, float]]:
        """Reward and its parts (see :class:`~pps_gym.envs.RewardWeights`)."""
        w = self.w
        free = s.contact_force < CONTACT_FORCE and s.depth < 0.0
        # lateral potential -e / 1 mm (capped at 10 mm): getting closer is credited in proportion to the
        # shape's stiffness, drifting away always costs, so compliant wandering cannot farm it
        gain = min(self._prev_lateral, LATERAL_CAP) - min(s.tip_lateral, LATERAL_CAP)
        span = STAR_SHAPE_DEG - COMPLIANT_SHAPE_DEG
        credit = min(1.0, max(0.0, (math.degrees(s.delta) - COMPLIANT_SHAPE_DEG) / span))
        positioning = w.positioning * (gain * credit if gain > 0 else gain) / 1e-3 if free else 0.0
        # depth potential from APPROACH_DEPTH above the hole top down to the success depth
        depth_now = min(max(s.depth, -APPROACH_DEPTH), SUCCESS_DEPTH)
        depth_before = min(max(self._prev_depth, -APPROACH_DEPTH), SUCCESS_DEPTH)
        peak = max(self._prev_peak, s.contact_force)
        terms = {
            "positioning": positioning,
            "free_shape": -w.free_shape * (1.0 - credit) if free else 0.0,
            "force": -w.force * max(0.0, s.contact_force - w.force_free) / 10.0,
            "peak": -w.peak * (max(0.0, peak - w.force_free) - max(0.0, self._prev_peak - w.force_free)) / 10.0,
            "insertion": w.insertion * (depth_now - depth_before) / SUCCESS_DEPTH,
            "success": w.success if success else 0.0,
            "failure": -w.failure if failure else 0.0,
            "action": -w.action * float(np.dot(s.action, s.action)),
        }
        self._prev_depth = s.depth
        self._prev_lateral = s.tip_lateral
        self._prev_peak = peak
        return float(sum(terms.values())), terms


#: reward term names, in the order of ``info["reward_terms"]``; each also appears flat as ``reward_<term>``
REWARD_TERMS = ("positioning", "free_shape", "force", "peak", "insertion", "success", "failure", "action")

#: info key -> meaning and unit; every step's info and the reset info carry exactly these keys (reset adds
#: ``scenario``); values are floats, bools or str, so ``Monitor(info_keywords=...)`` can log any of them
INFO_KEYS: dict[str, str] = {
    "is_success": "bool: the peg is inserted (tip 15 mm below the hole top, on the axis within the clearance)",
    "contact_force": "N: magnitude of the peg's contact force with the fixture after this step",
    "peak_contact_force": "N: largest contact force so far in the episode",
    "positioning_error": "m: free-space tracking error of the peg (tip or top against the commanded ones), "
    "last value before the first contact",
    "tip_lateral_error": "m: true distance of the peg tip from the hole axis",
    "depth": "m: true depth of the peg tip below the hole top along the hole axis (negative above)",
    **ROBOT_INFO_KEYS,
    **reward_info_keys(REWARD_TERMS),
}

#: the observation entries of the task, between the robot's (``OBS_LAYOUT``)
ENTRIES = (
    ObsEntry("hole_position_estimate", 3, -1.0, 1.0, "m, top centre, with estimation noise"),
    ObsEntry("hole_tilt_estimate", 2, -0.5, 0.5, "rad, about x and y"),
    ObsEntry("tip_to_hole_estimate", 3, -0.1, 0.1, "m, hole top minus estimated tip"),
)
#: with ``critic_observation=True``: simulator state after ``OBS_LAYOUT``'s entries, for an asymmetric critic
#: (the policy reads ``OBS_LAYOUT`` only), see ``InsertTask.critic_entries``
CRITIC_ENTRIES = (
    ObsEntry("critic_tip_offset", 3, -0.02, 0.02, "m, true tip offset from the hole axis, world frame"),
    ObsEntry("critic_tip_depth", 1, -0.05, 0.05, "m, true tip depth below the hole top, negative above"),
    ObsEntry("critic_hole_position_error", 3, -0.005, 0.005, "m, hole position estimate minus truth"),
    ObsEntry("critic_hole_tilt_error", 2, -0.02, 0.02, "rad, hole tilt estimate minus truth"),
    ObsEntry("critic_friction", 1, 0.0, 2.0, "-, peg-hole friction coefficient"),
    ObsEntry("critic_clearance", 1, *CLEARANCE_RANGE, "m, this episode's diametral clearance"),
    ObsEntry("critic_contact_force", 1, 0.0, 60.0, "N, true contact force at the hole"),
    ObsEntry("critic_peak_contact_force", 1, 0.0, 60.0, "N, the episode's peak contact force so far"),
    ObsEntry("critic_disturbance", 3, -50.0, 50.0, "N, the free-space push on the peg, world frame"),
    ObsEntry("critic_elapsed_time", 1, 0.0, 10.0, "s since the reset"),
)


class InsertTask(Task):
    """The peg-in-hole task on the :class:`~pps_gym.sim.CellSim` shared with the robot.

    ``reset`` draws (or takes) the scenario and places the fixture; ``before_physics`` applies the
    free-space disturbance; ``after_physics`` reads the true tip and contact force; ``evaluate`` scores
    the step.
    """

    entries = ENTRIES
    reward_terms = REWARD_TERMS
    info_keys = INFO_KEYS
    episode_metrics = (
        EpisodeMetric("peak_contact_force", "peak contact force (N)"),
        EpisodeMetric("positioning_error", "free-space positioning error (mm)", 1e3),
    )

    def __init__(
        self,
        sim: CellSim,
        rand: Randomisation,
        weights: RewardWeights,
        clearance: float,
        damage_force: float,
        critic_observation: bool = False,
    ) -> None:
        super().__init__(sim)
        self.critic_observation = critic_observation  # observe the critic's entries too
        self.clearance = clearance  # the env's
        self.holes: dict[float, str] = {}  # fixture name by clearance; the others wait 1 m below the origin
        for c in (clearance, *rand.clearances):
            if c not in self.holes:
                self.holes[c] = "hole" if not self.holes else f"hole_{len(self.holes)}"
                sim.add_fixture(self.holes[c], FixtureSpec.of_hole(sim.tool_spec.width, HoleSpec(clearance=c)))
        self._hole = "hole"  # this episode's
        self.rand = self.full_rand = rand
        self.difficulty = 1.0
        self.rules = InsertRules(rand, weights, clearance, damage_force)
        self.scenario: Scenario | None = None

    def set_difficulty(self, difficulty: float) -> None:
        """From the next reset on, scale the episodes' uncertainties (:meth:`Randomisation.scaled`) and
        the success depth, from ``EASY_SUCCESS_DEPTH`` (2 mm into the hole) at 0 to 15 mm at 1. The
        reward's depth potential still runs to 15 mm."""
        self.rand = self.full_rand.scaled(difficulty)
        self.rules.rand = self.rand
        d = float(difficulty)
        span = SUCCESS_DEPTH - EASY_SUCCESS_DEPTH
        self.rules.success_depth = SUCCESS_DEPTH if d == 1.0 else EASY_SUCCESS_DEPTH + d * span
        self.difficulty = d

    @property
    def observation_layout(self) -> ObsLayout:
        return CRITIC_OBS_LAYOUT if self.critic_observation else OBS_LAYOUT

    @property
    def ft_noise(self) -> tuple[float, float]:
        """White noise of the F/T sensor (N, N m) that the robot's sensing adds."""
        return (self.rand.ft_noise_force, self.rand.ft_noise_torque)

    # ------------------------------------------------------------------ episode
    def reset(self, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        """Draw the scenario from ``rng`` (or take ``options["scenario"]``) and place the fixture, relative
        to the tip where the robot starts (at home, or at the start shape the robot's reset drew)."""
        if options and "scenario" in options:
            scenario = Scenario.from_dict(options["scenario"])
        else:
            scenario = self.rules.sample(rng)
        self.scenario = scenario
        self._use_hole(self.clearance if scenario.clearance is None else scenario.clearance)
        sim, hole = self.sim, self._hole
        top = sim.tool_tip()[0] + np.array([scenario.hole_offset[0], scenario.hole_offset[1], -scenario.start_height])
        sim.place_fixture(hole, top, (float(scenario.hole_tilt[0]), float(scenario.hole_tilt[1])))
        sim.set_friction(scenario.friction, hole)
        sim.refresh_contacts()
        self._hole_pos, hole_rot = sim.fixture_frame(hole)  # the fixture does not move during an episode
        self._hole_axis = hole_rot[:, 2]
        self._hole_est_pos = top + scenario.position_error
        self._hole_est_tilt = scenario.hole_tilt + scenario.angle_error
        self._disturbance = np.zeros(3)
        self._next_disturbance = 0
        self.steps = 0
        self.peak_force = 0.0
        self.positioning_error = 0.0
        self._touched = False
        self._tip, self._peg_axis = sim.tool_tip()
        self.lateral, self.depth = self.hole_state(self._tip)
        self.force = 0.0
        self.rules.start(self.depth, self.lateral)

    def _use_hole(self, clearance: float) -> None:
        """This episode's hole: the one of ``clearance`` (the state just restored has parked the others)."""
        if clearance not in self.holes:
            built = ", ".join(f"{c:g}" for c in self.holes)
            raise ValueError(f"scenario clearance must be one this env built ({built} m), got {clearance:g}")
        self._hole = self.holes[clearance]
        self.rules.clearance = clearance

    @property
    def hole_spec(self) -> HoleSpec:
        """The geometry of this episode's hole."""
        return HoleSpec(clearance=self.rules.clearance)

    @property
    def hole_fixture(self) -> str:
        """The sim fixture name of this episode's hole (one per clearance the env built)."""
        return self._hole

    @property
    def hole_axis(self) -> Array:
        """The true hole axis (3,), a unit vector in the world frame pointing out of the hole (up)."""
        return self._hole_axis.copy()

    def axis_offset(self, tip: Array) -> tuple[Array, float]:
        """True (offset (3,) of ``tip`` from the hole axis, perpendicular to it; depth below the hole top
        along the axis), m, in the world frame."""
        v = tip - self._hole_pos
        along = float(v @ self._hole_axis)
        return v - along * self._hole_axis, -along

    def hole_state(self, tip: Array) -> tuple[float, float]:
        """True (tip lateral distance to the hole axis, depth below the hole top along the axis), m."""
        offset, depth = self.axis_offset(tip)
        return float(np.linalg.norm(offset)), depth

    @property
    def in_free_space(self) -> bool:
        """The tip ``FREE_SPACE_HEIGHT`` above the hole top and out of contact, after the last step."""
        return self.depth < -FREE_SPACE_HEIGHT and self.force < CONTACT_FORCE

    # --------------------------------------------------------------------- step
    def before_physics(self, rng: np.random.Generator) -> None:
        """In free space, push the peg's middle with the current disturbance (a new one every period)."""
        sim = self.sim
        if self.in_free_space and self.rand.disturbance_force > 0:
            if self.steps >= self._next_disturbance:
                self._disturbance = self.rules.disturbance(rng)
                self._next_disturbance = self.steps + max(1, round(self.rand.disturbance_period / sim.control_dt))
            # the peg's mid point from the last step (the point is fixed to the peg)
            sim.apply_external_wrench(self._disturbance, point=self._tip + 0.5 * sim.tool_spec.length * self._peg_axis)
        else:
            sim.clear_external_wrench()

    def after_physics(self) -> None:
        """Read the true contact force and tip after the control step."""
        self.steps += 1
        self.force = float(np.linalg.norm(self.sim.contact_wrench(self._hole)))
        self.peak_force = max(self.peak_force, self.force)
        self._tip, self._peg_axis = self.sim.tool_tip()
        self.lateral, self.depth = self.hole_state(self._tip)
        self._touched |= self.force >= CONTACT_FORCE

    def evaluate(self, robot: PPSRobot, m: Measurement, action: Array) -> StepResult:
        """Score the step from the robot's health and measurement ``m`` and the applied ``action``."""
        health = robot.health(free_space=self.in_free_space)  # after sensing: it checks the pose estimate
        if not self._touched and self.depth < -FREE_SPACE_HEIGHT:
            tip_cmd, top_cmd = robot.commanded_tool_points(m.l)
            top = self._tip + robot.tool.length * self._peg_axis
            self.positioning_error = max(
                math.dist(self._tip.tolist(), tip_cmd.tolist()), math.dist(top.tolist(), top_cmd.tolist())
            )
        state = StepState(self.lateral, self.depth, self.force, m.delta, action, health.ok)
        success = self.rules.is_success(state)
        failure = self.rules.is_failure(state)
        reward, terms = self.rules.reward(state, success, failure)
        info = self.info(state, m, health, success, terms)
        return StepResult(reward, bool(success or failure), info)

    # ------------------------------------------------------------ observation
    def observation(self, m: Measurement) -> dict[str, Array]:
        """The task's entries of the observation layout: the hole pose estimate and the tip-to-hole vector;
        with ``critic_observation`` also :meth:`critic_entries`."""
        entries = {
            "hole_position_estimate": self._hole_est_pos,
            "hole_tilt_estimate": self._hole_est_tilt,
            "tip_to_hole_estimate": self._hole_est_pos - m.tip_estimate,
        }
        return {**entries, **self.critic_entries()} if self.critic_observation else entries

    def critic_entries(self) -> dict[str, Array]:
        """The simulator's state that the policy cannot observe, for an asymmetric critic (Factory, IndustReal):
        the true tip offset from the hole axis and depth (m), the hole estimate's errors (m, rad), friction,
        the episode's clearance (m), the true and peak contact force (N; the peak prices the reward's
        ``peak`` term), the free-space disturbance (N) and the time since the reset (s)."""
        scenario = self.scenario
        assert scenario is not None, "critic_entries needs a scenario: call reset() first"
        offset, depth = self.axis_offset(self._tip)
        return {
            "critic_tip_offset": offset,
            "critic_tip_depth": np.array([depth]),
            "critic_hole_position_error": scenario.position_error,
            "critic_hole_tilt_error": scenario.angle_error,
            "critic_friction": np.array([scenario.friction]),
            "critic_clearance": np.array([self.rules.clearance]),
            "critic_contact_force": np.array([self.force]),
            "critic_peak_contact_force": np.array([self.peak_force]),
            "critic_disturbance": self._disturbance if self.in_free_space else np.zeros(3),
            "critic_elapsed_time": np.array([self.steps * self.sim.control_dt]),
        }

    def info(
        self, state: StepState, m: Measurement, health: Health, success: bool, terms: dict[str, float] | None
    ) -> dict[str, Any]:
        """The step info (``INFO_KEYS``); ``terms`` None (at reset) gives zero reward terms."""
        terms = dict(terms) if terms is not None else dict.fromkeys(REWARD_TERMS, 0.0)
        return {
            "is_success": bool(success),
            "contact_force": state.contact_force,
            "peak_contact_force": self.peak_force,
            "positioning_error": self.positioning_error,
            "tip_lateral_error": state.tip_lateral,
            "depth": state.depth,
            **robot_info(m, health, terms),
        }

    def reset_info(self, m: Measurement, health: Health) -> dict[str, Any]:
        """The reset info: the step info's keys at the start state, and ``scenario``."""
        state = StepState(self.lateral, self.depth, 0.0, m.delta, np.zeros(4), True)
        return {**self.info(state, m, health, False, None), "scenario": self.scenario}


#: name -> entry; the observation is their concatenation, in this order
OBS_LAYOUT = InsertTask.layout()
#: ``OBS_LAYOUT`` followed by ``CRITIC_ENTRIES``: the observation with ``critic_observation=True``
CRITIC_OBS_LAYOUT = OBS_LAYOUT.then(CRITIC_ENTRIES)


class PPSInsertEnv(PPSTaskEnv):
    """Peg-in-hole insertion with a reconfigurable 3-PPS parallel manipulator.

    Description
    -----------
    A square peg (10 mm, 94 mm long) is fixed under the moving platform through a six-axis force/torque
    sensor; a chamfered square hole (default diametral clearance 0.5 mm, depth 25 mm) waits below,
    offset mostly along x. The manipulator has three actuated coordinates (z, psi, theta): it reaches a
    lateral offset by tilting. The agent also drives the base shape delta through the shape actuator R.
    A star shape (delta = 60 deg) is stiff: the peg follows its commands precisely despite disturbance
    forces. Near delta = 0 the mechanism becomes compliant about an axis through the remote centre of
    compliance G, placed at the peg tip by the choice gamma = 60 deg, so the peg can straighten in the
    hole with little force. A good policy positions stiffly and inserts compliantly.

    Action Space
    ------------
    ``Box(-1, 1, (4,), float32)``. ``control_mode="actuator"`` (default): actions 0-2 move the three
    actuator targets by up to ``ACTUATOR_SPEED`` = 0.02 m/s; ``control_mode="pose"``: they move the
    commanded (z, psi, theta) by up to 0.02 m/s, 0.1 rad/s, 0.1 rad/s through the core's inverse
    kinematics. Action 3 drives the shape within [2, 90] deg at up to 2 rad/s (ignored with
    ``fixed_shape``): ``shape_action="rate"`` (default) moves the shape target by up to 2 rad/s;
    ``shape_action="target"`` names the shape to reach (-1 -> 2 deg, +1 -> 90 deg), as variable-impedance
    policies output their gains (VICES): a change of the policy's mean shows in the shape within a few
    steps instead of being integrated. Values outside [-1, 1] are clipped; NaN, inf or a wrong shape raise
    ValueError.

    Observation Space
    -----------------
    ``Box(float32, (33,))`` with finite bounds; entries are clipped to them. See ``OBS_LAYOUT``:
    actuator positions and velocities, delta, tared and filtered F/T at the peg (MP frame), the MP pose
    estimated by the core's forward kinematics from the measured inputs and delta, the hole pose as
    estimated with noise (default 1 mm, 0.5 deg), the estimated tip-to-hole vector, log10 of the core's
    compliance at the estimated tip (lateral x and rotation about y), and the previous action. With
    ``critic_observation=True`` the observation is ``Box(float32, (50,))``: ``CRITIC_OBS_LAYOUT``, the 33
    entries followed by ``CRITIC_ENTRIES``, simulator state for an asymmetric critic (true tip offset and
    depth, the estimate's errors, friction, clearance, true and peak contact force, disturbance, time);
    a policy must read the first 33 only (``pps_agents.ppo.asymmetric``).

    Rewards
    -------
    The sum of the terms in ``info["reward_terms"]`` (see :class:`~pps_gym.envs.RewardWeights`):
    positioning (in free space, the decrease of the tip's lateral error to the hole axis, credited in
    proportion to the shape's stiffness), the shape's distance from the star shape in free space (off
    by default), contact force above 5 N, the rise of the episode's peak force (off by default),
    insertion progress (the depth gained, from 30 mm above the hole top to the success depth), a
    success bonus, a failure penalty and a small action cost. Positioning and insertion are potential
    differences: hovering earns nothing, so the only lasting reward is inserting.

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``); with ``start_shapes``
    (a training device for exploring the shape; evaluations leave it out) the episode starts instead at
    one of those shapes, drawn uniformly from ``np_random``: the home (z, psi, theta) at that shape,
    settled and saved when the env is built. The hole is placed
    10-16 mm below the tip, offset by up to 4 mm in x and 0.5 mm in y, tilted by up to 2.5 deg about y;
    friction 0.2-0.4. All drawn from ``np_random``; ``reset(options={"scenario": {...}})`` sets them
    explicitly (keys of :class:`~pps_gym.envs.tasks.insert.Scenario`).

    Episode End
    -----------
    Terminated on success (tip 15 mm below the hole top, on the axis within the clearance), on damage
    (contact force above ``damage_force``, default 50 N) or on a physics fault reported by the guard.
    Truncated by the registered time limit (200 steps of 40 ms = 8 s).

    Info
    ----
    Every step's info and the reset info hold the keys of ``INFO_KEYS`` (the reset info adds
    ``scenario``, the :class:`~pps_gym.envs.tasks.insert.Scenario` of the episode):
    ``is_success`` (bool), ``contact_force`` (N, after this step), ``peak_contact_force`` (N, the
    episode's largest so far), ``positioning_error`` (m, free-space tracking error of the peg before the
    first contact), ``tip_lateral_error`` (m, true tip distance from the hole axis), ``depth`` (m, true
    tip depth below the hole top, negative above), ``delta`` (rad, measured shape), ``stiffness``
    (N m/rad, rotational stiffness about y at the estimated tip), ``physics_ok`` (bool) and
    ``physics_reason`` (str, '' when ok) from the physics guard, ``reward_terms`` (dict of the reward's
    parts) and the same parts flat as ``reward_positioning``, ``reward_free_shape``, ``reward_force``,
    ``reward_peak``, ``reward_insertion``,
    ``reward_success``, ``reward_failure`` and ``reward_action`` (zero at reset).

    Arguments
    ---------
    design (Design, or a mapping of some of its fields over the default design's, m and rad), clearance (m,
    [1e-4, 2e-3]), randomisation (Randomisation or mapping), reward_weights (RewardWeights or mapping),
    control_mode ("actuator" | "pose"), shape_action ("rate" | "target"), fixed_shape (rad in [2, 90] deg, or
    None), start_shapes (1 to 32 shapes, rad in [2, 90] deg, or None: the shapes an episode may start at;
    needs ``fixed_shape`` None), damage_force (N, > 0),
    critic_observation (bool, default False: append ``CRITIC_ENTRIES``), tool_length (m in [0.03, 0.3], or
    None: the 94 mm peg; e.g. the tip at another design's centre of compliance),
    render_mode (None | "rgb_array" | "human"),
    render_width, render_height (pixels, 16-2048), sim_config (:class:`~pps_gym.sim.SimConfig` or a
    mapping of its fields: the physics, default 2 ms steps; its ``substeps`` and shape speed limit are
    set by the env, and ``dt`` must divide the 40 ms control period), render_target_position (x, y, z
    in m), render_distance (m), render_yaw, render_pitch, render_roll (deg): the camera of
    ``rgb_array`` frames and of the GUI (:class:`~pps_gym.sim.Camera`; the default shows the whole
    robot), scenery (bool, default True: draw the visual-only rails, sliders, shape motors, floor and
    pedestal; no effect on the dynamics).

    Rendering
    ---------
    ``render_mode="rgb_array"``: ``render()`` returns the frame (headless, PyBullet's TinyRenderer).
    ``render_mode="human"``: PyBullet's GUI, paced to ``render_fps`` = 25 (one frame per 40 ms step, real
    time); it needs a display (a ``RuntimeError`` names what is missing, before PyBullet is touched).

    Version History
    ---------------
    v0: initial release (``shape_action`` added later; its default keeps the original action).
    """

    def __init__(
        self,
        clearance: float = 5e-4,
        randomisation: Randomisation | dict[str, Any] | None = None,
        reward_weights: RewardWeights | dict[str, Any] | None = None,
        damage_force: float = 50.0,
        critic_observation: bool = False,
        **shared: Any,
    ) -> None:
        self.clearance = check_range("clearance", clearance, *CLEARANCE_RANGE)
        self.randomisation = from_mapping(Randomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(RewardWeights, reward_weights, "reward_weights")
        self.damage_force = check_range("damage_force", damage_force, 0.0, 1e4, low_open=True)
        if not isinstance(critic_observation, bool):
            raise ValueError(f"critic_observation must be True or False, got {critic_observation!r}")
        self.critic_observation = critic_observation
        self._build(locals(), shared)

    def set_difficulty(self, difficulty: float) -> None:
        """A curriculum's stage, in [0, 1]: the hole offsets, tilt, estimate noise and disturbances of
        the following episodes are ``difficulty`` times the ``randomisation``'s, and the success depth
        goes from 2 mm (at 0) to 15 mm (1, the default, is the task itself). Training uses it through
        ``VecEnv.env_method``; evaluations keep 1."""
        self.task.set_difficulty(difficulty)

    @property
    def difficulty(self) -> float:
        """The task's curriculum difficulty, in [0, 1] (1: the full randomisation)."""
        return self.task.difficulty

    task_class = InsertTask
    POLICY_INTERFACE = (*PPSTaskEnv.POLICY_INTERFACE, "critic_observation")
    PRIVILEGED = ("critic_observation",)
    task: InsertTask

    def make_task(self, sim: CellSim) -> InsertTask:
        return InsertTask(
            sim, self.randomisation, self.reward_weights, self.clearance, self.damage_force, self.critic_observation
        )

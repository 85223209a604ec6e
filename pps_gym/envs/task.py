"""The task of PPS-Insert-v0: its scene, scenarios, disturbances, observation entries, reward and ends.

:class:`InsertRules` is the pure logic (scenario sampling, disturbance draws, reward, success, failure) on
the quantities it is handed. :class:`InsertTask` owns the scene in the shared simulation (the hole
fixture: where it stands, its friction), the episode's scenario and estimates, the disturbance schedule,
the task's part of the observation and the episode's bookkeeping (peak force, positioning error), and
builds each step's info.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..core.checks import check_range
from ..sim import FixtureSpec, HoleSpec, InsertionSim
from .config import CLEARANCE_RANGE, Randomisation, RewardWeights, scenario_vector
from .thresholds import COMPLIANT_SHAPE_DEG, CONTACT_FORCE, FREE_SPACE_HEIGHT, STAR_SHAPE_DEG

__all__ = [
    "CONTACT_FORCE",
    "FREE_SPACE_HEIGHT",
    "INFO_KEYS",
    "REWARD_TERMS",
    "InsertRules",
    "InsertTask",
    "Scenario",
    "StepResult",
    "StepState",
    "robot_info",
]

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
        # within the clearance: half of it geometrically, the rest absorbs the contact margin
        return s.depth >= self.success_depth and s.tip_lateral <= self.clearance

    def is_failure(self, s: StepState) -> bool:
        return (not s.physics_ok) or s.contact_force > self.damage_force

    def reward(self, s: StepState, success: bool, failure: bool) -> tuple[float, dict[str, float]]:
        """Reward and its parts (see :class:`~pps_gym.envs.config.RewardWeights`)."""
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
REWARD_TERMS = ("positioning", "force", "peak", "insertion", "success", "failure", "action")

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
    "delta": "rad: measured base shape angle",
    "stiffness": "N m/rad: rotational stiffness about y at the estimated tip (1 / the compliance observed)",
    "physics_ok": "bool: the physics guard found no fault (a fault ends the episode as a failure)",
    "physics_reason": "str: what the guard flagged, empty when physics_ok",
    "reward_terms": "dict term -> reward part; the reward is their sum",
    **{f"reward_{t}": f"float: the {t} part of the reward (as in reward_terms)" for t in REWARD_TERMS},
}


def robot_info(m: Any, health: Any, terms: dict[str, float]) -> dict[str, Any]:
    """The info entries every task shares: ``delta`` (rad), ``stiffness`` (N m/rad, about y at the
    estimated tip), ``physics_ok``, ``physics_reason``, ``reward_terms`` and each term as ``reward_<term>``."""
    return {
        "delta": float(m.delta),
        "stiffness": 1.0 / float(m.compliance_ry),
        "physics_ok": bool(health.ok),
        "physics_reason": str(health.reason),
        "reward_terms": terms,
        **{f"reward_{name}": float(value) for name, value in terms.items()},
    }


@dataclass(frozen=True)
class StepResult:
    """A step's outcome for the env: the reward, whether the episode ends, and the step's info."""

    reward: float
    terminated: bool
    info: dict[str, Any]


class InsertTask:
    """The peg-in-hole task on an :class:`~pps_gym.sim.InsertionSim` shared with the robot.

    ``reset`` draws (or takes) the scenario and places the fixture; ``before_step`` applies the free-space
    disturbance; ``after_physics`` reads the true tip and contact force; ``evaluate`` scores the step.
    """

    def __init__(
        self,
        sim: InsertionSim,
        rand: Randomisation,
        weights: RewardWeights,
        clearance: float,
        damage_force: float,
        critic_observation: bool = False,
    ) -> None:
        self.sim = sim
        self.critic_observation = critic_observation  # observe the critic's entries too
        self.clearance = clearance  # the env's
        self.hole = sim.add_hole(HoleSpec(clearance=clearance))  # the task's scene object
        self.holes = {clearance: "hole"}  # fixture name by clearance; the others wait 1 m below the origin
        for c in rand.clearances:
            if c not in self.holes:
                self.holes[c] = f"hole_{len(self.holes)}"
                sim.add_fixture(self.holes[c], FixtureSpec.of_hole(sim.peg.width, HoleSpec(clearance=c)))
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
        top = sim.peg_tip()[0] + np.array([scenario.hole_offset[0], scenario.hole_offset[1], -scenario.start_height])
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
        self._tip, self._peg_axis = sim.peg_tip()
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
    def before_step(self, rng: np.random.Generator, peg_length: float) -> None:
        """In free space, push the peg's middle with the current disturbance (a new one every period)."""
        sim = self.sim
        if self.in_free_space and self.rand.disturbance_force > 0:
            if self.steps >= self._next_disturbance:
                self._disturbance = self.rules.disturbance(rng)
                self._next_disturbance = self.steps + max(1, round(self.rand.disturbance_period / sim.control_dt))
            # the peg's mid point from the last step (the point is fixed to the peg)
            sim.apply_external_wrench(self._disturbance, point=self._tip + 0.5 * peg_length * self._peg_axis)
        else:
            sim.clear_external_wrench()

    def after_physics(self) -> None:
        """Read the true contact force and tip after the control step."""
        self.steps += 1
        self.force = float(np.linalg.norm(self.sim.contact_wrench(self._hole)))
        self.peak_force = max(self.peak_force, self.force)
        self._tip, self._peg_axis = self.sim.peg_tip()
        self.lateral, self.depth = self.hole_state(self._tip)
        self._touched |= self.force >= CONTACT_FORCE

    def evaluate(self, robot: Any, m: Any, action: Array) -> StepResult:
        """Score the step from the robot's health and measurement ``m`` and the applied ``action``."""
        health = robot.health(free_space=self.in_free_space)  # after sensing: it checks the pose estimate
        if not self._touched and self.depth < -FREE_SPACE_HEIGHT:
            tip_cmd, top_cmd = robot.commanded_peg_points(m.l)
            top = self._tip + robot.peg.length * self._peg_axis
            self.positioning_error = float(max(np.linalg.norm(self._tip - tip_cmd), np.linalg.norm(top - top_cmd)))
        state = StepState(self.lateral, self.depth, self.force, m.delta, action, health.ok)
        success = self.rules.is_success(state)
        failure = self.rules.is_failure(state)
        reward, terms = self.rules.reward(state, success, failure)
        info = self.info(state, m, health, success, terms)
        return StepResult(reward, bool(success or failure), info)

    # ------------------------------------------------------------ observation
    def observation(self, m: Any) -> dict[str, Array]:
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

    def info(self, state: StepState, m: Any, health: Any, success: bool, terms: dict[str, float] | None) -> dict:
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

    def reset_info(self, m: Any, health: Any) -> dict[str, Any]:
        """The reset info: the step info's keys at the start state, and ``scenario``."""
        state = StepState(self.lateral, self.depth, 0.0, m.delta, np.zeros(4), True)
        return {**self.info(state, m, health, False, None), "scenario": self.scenario}

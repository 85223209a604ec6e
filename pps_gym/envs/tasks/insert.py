"""PPS-Insert-v0: peg-in-hole with a 3-PPS manipulator that chooses its own base shape.

The task on the shared cell (:class:`InsertTask`: the hole fixture, the episode's scenario and estimates, the
disturbance schedule, the task's observation entries and bookkeeping, each step's info) and the env
(:class:`PPSInsertEnv`); its settings and pure rules are :mod:`pps_gym.envs.tasks.insert_rules` (re-exported
here).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ...core.checks import check_range
from ...sim import FixtureSpec, HoleSpec, WorkCell
from ..config import from_mapping
from ..core import ROBOT_INFO_KEYS, EpisodeMetric, StepResult, Task, reward_info_keys
from ..layout import ObsEntry, ObsLayout
from ..pps_env import PPSTaskEnv
from ..robot import Measurement, PPSRobot
from ..thresholds import CONTACT_FORCE, FREE_SPACE_HEIGHT
from .insert_rules import (  # noqa: F401  (__getattr__: Insert's old names, for one release)
    CLEARANCE_RANGE,
    DEPRECATED_NAMES,
    EASY_SUCCESS_DEPTH,
    SUCCESS_DEPTH,
    InsertRandomisation,
    InsertRewardWeights,
    InsertRules,
    InsertScenario,
    InsertStepState,
    __getattr__,
)

Array = NDArray[np.float64]

__all__ = [
    "CLEARANCE_RANGE",
    "CRITIC_ENTRIES",
    "CRITIC_OBS_LAYOUT",
    "DEPRECATED_NAMES",
    "INFO_KEYS",
    "OBS_LAYOUT",
    "REWARD_TERMS",
    "InsertRules",
    "InsertTask",
    "PPSInsertEnv",
    "InsertRandomisation",
    "InsertRewardWeights",
    "InsertScenario",
    "InsertStepState",
]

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
    """The peg-in-hole task on the :class:`~pps_gym.sim.WorkCell` shared with the robot.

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
        sim: WorkCell,
        rand: InsertRandomisation,
        weights: InsertRewardWeights,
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
        self.hole = "hole"  # this episode's fixture (one per clearance the env built)
        self.hole_clearance = clearance  # m
        self.rand = self.full_rand = rand
        self.difficulty = 1.0
        self.rules = InsertRules(rand, weights, damage_force)
        self.scenario: InsertScenario | None = None
        # the episode's state, set again by reset and after every control step
        self._hole_pos = np.zeros(3)  # the true hole top, world frame, m
        self.hole_axis = np.array([0.0, 0.0, 1.0])  # the true hole axis, world frame, pointing out of the hole
        self._hole_est_pos, self._hole_est_tilt = np.zeros(3), np.zeros(2)  # its estimate
        self._disturbance, self._next_disturbance = np.zeros(3), 0  # N, and the step of the next draw
        self._tip, self._peg_axis = np.zeros(3), np.array([0.0, 0.0, 1.0])
        self._touched = False
        self.steps = 0  # control steps since the reset
        self.peak_force = 0.0  # N
        self.positioning_error = 0.0  # m
        self.lateral, self.depth = 0.0, 0.0  # m: the tip from the hole axis, below the hole top
        self.force = 0.0  # N

    def set_difficulty(self, difficulty: float) -> None:
        """From the next reset on, scale the episodes' uncertainties (:meth:`InsertRandomisation.scaled`) and
        the success depth, from ``EASY_SUCCESS_DEPTH`` (2 mm into the hole) at 0 to 15 mm at 1. The
        reward's depth potential still runs to 15 mm."""
        self.rand = self.full_rand.scaled(difficulty)
        d = float(difficulty)
        span = SUCCESS_DEPTH - EASY_SUCCESS_DEPTH
        self.rules = self.rules.at_difficulty(self.rand, SUCCESS_DEPTH if d == 1.0 else EASY_SUCCESS_DEPTH + d * span)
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
            scenario = InsertScenario.from_dict(options["scenario"])
        else:
            scenario = self.rules.sample(rng)
        self.scenario = scenario
        self._use_hole(self.clearance if scenario.clearance is None else scenario.clearance)
        sim, hole = self.sim, self.hole
        top = sim.tool_tip()[0] + np.array([scenario.hole_offset[0], scenario.hole_offset[1], -scenario.start_height])
        sim.place_fixture(hole, top, (float(scenario.hole_tilt[0]), float(scenario.hole_tilt[1])))
        sim.set_friction(scenario.friction, hole)
        sim.refresh_contacts()
        self._hole_pos, hole_rot = sim.fixture_frame(hole)  # the fixture does not move during an episode
        self.hole_axis = hole_rot[:, 2].copy()
        self.hole_axis.flags.writeable = False  # read-only: the task's, not a caller's to change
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
        self.hole = self.holes[clearance]
        self.hole_clearance = clearance

    def axis_offset(self, tip: Array) -> tuple[Array, float]:
        """True (offset (3,) of ``tip`` from the hole axis, perpendicular to it; depth below the hole top
        along the axis), m, in the world frame."""
        v = tip - self._hole_pos
        along = float(v @ self.hole_axis)
        return v - along * self.hole_axis, -along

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
        self.force = float(np.linalg.norm(self.sim.contact_wrench(self.hole)))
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
        state = InsertStepState(self.lateral, self.depth, self.force, m.delta, action, health.ok, self.hole_clearance)
        success = self.rules.is_success(state)
        failure = self.rules.is_failure(state)
        reward, terms = self.rules.reward(state, success, failure)
        info = self.info(m, health, success, terms)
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
        """``CRITIC_ENTRIES``: the simulator's state that the policy cannot observe, for an asymmetric critic
        (Factory, IndustReal); the peak contact force prices the reward's ``peak`` term."""
        scenario = self.scenario
        assert scenario is not None, "critic_entries needs a scenario: call reset() first"
        offset, depth = self.axis_offset(self._tip)
        return {
            "critic_tip_offset": offset,
            "critic_tip_depth": np.array([depth]),
            "critic_hole_position_error": scenario.position_error,
            "critic_hole_tilt_error": scenario.angle_error,
            "critic_friction": np.array([scenario.friction]),
            "critic_clearance": np.array([self.hole_clearance]),
            "critic_contact_force": np.array([self.force]),
            "critic_peak_contact_force": np.array([self.peak_force]),
            "critic_disturbance": self._disturbance if self.in_free_space else np.zeros(3),
            "critic_elapsed_time": np.array([self.steps * self.sim.control_dt]),
        }

    def task_info(self) -> dict[str, Any]:
        return {
            "contact_force": self.force,
            "peak_contact_force": self.peak_force,
            "positioning_error": self.positioning_error,
            "tip_lateral_error": self.lateral,
            "depth": self.depth,
        }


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

    @action_space@

    @observation_space@

    With ``critic_observation=True`` the observation is ``CRITIC_OBS_LAYOUT``: these entries followed by
    ``CRITIC_ENTRIES``, simulator state for an asymmetric critic; a policy must read the first ones only
    (``pps_agents.ppo.asymmetric``).

    @rewards@

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``); with ``start_shapes``
    (a training device for exploring the shape; evaluations leave it out) the episode starts instead at
    one of those shapes, drawn uniformly from ``np_random``: the home (z, psi, theta) at that shape,
    settled and saved when the env is built. The hole is placed
    10-16 mm below the tip, offset by up to 4 mm in x and 0.5 mm in y, tilted by up to 2.5 deg about y;
    friction 0.2-0.4. All drawn from ``np_random``; ``reset(options={"scenario": {...}})`` sets them
    explicitly (keys of :class:`~pps_gym.envs.InsertScenario`).

    Episode End
    -----------
    Terminated on success (tip 15 mm below the hole top, on the axis within the clearance), on damage
    (contact force above ``damage_force``, default 50 N) or on a physics fault reported by the guard.
    Truncated by the registered time limit (200 steps of 40 ms = 8 s).

    @info_and_arguments@

    @rendering@

    Version History
    ---------------
    v0: initial release (``shape_action`` added later; its default keeps the original action).
    """

    def __init__(
        self,
        clearance: float = 5e-4,
        randomisation: InsertRandomisation | dict[str, Any] | None = None,
        reward_weights: InsertRewardWeights | dict[str, Any] | None = None,
        damage_force: float = 50.0,
        critic_observation: bool = False,
        **shared: Any,
    ) -> None:
        self.clearance = check_range("clearance", clearance, *CLEARANCE_RANGE)
        self.randomisation = from_mapping(InsertRandomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(InsertRewardWeights, reward_weights, "reward_weights")
        self.damage_force = check_range("damage_force", damage_force, 0.0, 1e4, low_open=True)
        if not isinstance(critic_observation, bool):
            raise ValueError(f"critic_observation must be True or False, got {critic_observation!r}")
        self.critic_observation = critic_observation
        own = dict(clearance=clearance, randomisation=randomisation, reward_weights=reward_weights)
        super().__init__(own | dict(damage_force=damage_force, critic_observation=critic_observation), **shared)
        settings = (self.randomisation, self.reward_weights, self.clearance, self.damage_force, critic_observation)
        self.start(InsertTask(self.robot.sim, *settings))

    def set_difficulty(self, difficulty: float) -> None:
        """A curriculum's stage, in [0, 1], from the next reset on (:meth:`InsertTask.set_difficulty`; 1, the
        default, is the task itself). Training sets it through ``VecEnv.env_method``; evaluations keep 1."""
        self.task.set_difficulty(difficulty)

    @property
    def difficulty(self) -> float:
        """The task's curriculum difficulty, in [0, 1] (1: the full randomisation)."""
        return self.task.difficulty

    task_class = InsertTask
    REWARD_WEIGHTS = InsertRewardWeights
    ARGUMENTS: ClassVar[dict[str, str]] = {
        "clearance": "m, diametral, in [1e-4, 2e-3]: the hole's clearance (an episode's when randomisation.clearances "
        "is empty)",
        "randomisation": "an InsertRandomisation, or a mapping of some of its fields: the episodes' uncertainties",
        "reward_weights": "an InsertRewardWeights, or a mapping of some of its fields",
        "damage_force": "N, > 0: a contact force above it ends the episode as a failure",
        "critic_observation": "append CRITIC_ENTRIES, simulator state for an asymmetric critic (the policy reads the "
        "first 33 entries)",
    }
    POLICY_INTERFACE = (*PPSTaskEnv.POLICY_INTERFACE, "critic_observation")
    PRIVILEGED = ("critic_observation",)
    task: InsertTask

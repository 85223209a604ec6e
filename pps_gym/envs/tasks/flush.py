"""PPS-Flush-v0: press the tool's flat end flush onto a plate of uncertain tilt (compliance wins).

:class:`FlushTask` owns the plate (a fixture it adds to the shared simulation), the episode's scenario
and estimates, the task's part of the observation, the reward, the ends and the bookkeeping. The plate
is tilted mostly about y, the axis of the free rotation near the singular shape; its tilt is known to
the agent only through a noisy estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ...core.checks import check_range
from ...core.rotations import euler_zyx
from ...sim import FixtureSpec, ToolSpec, WorkCell
from ..config import check_weights, from_mapping, pair, scenario_vector, setting
from ..core import ROBOT_INFO_KEYS, EpisodeMetric, StepResult, Task, reward_info_keys
from ..layout import ObsEntry
from ..pps_env import PPSTaskEnv
from ..robot import Measurement, PPSRobot
from ..thresholds import CONTACT_FORCE

__all__ = [
    "FLUSH_INFO_KEYS",
    "FLUSH_OBS_LAYOUT",
    "FLUSH_REWARD_TERMS",
    "FLUSH_TOOL",
    "PLATE",
    "FlushRandomisation",
    "FlushRewardWeights",
    "FlushScenario",
    "FlushTask",
    "PPSFlushEnv",
]

Array = NDArray[np.float64]
#: the plate: 120 mm square, 10 mm thick, its top face at z = 0 of its frame
PLATE = FixtureSpec(
    half_extents=((0.06, 0.06, 0.005),),
    positions=((0.0, 0.0, -0.005),),
    orientations=((0.0, 0.0, 0.0, 1.0),),
    colour=(0.5, 0.6, 0.55, 1.0),
    pedestal_top=-0.01,
)
GAP_CAP = 0.02  # m: gaps above it earn no approach potential
ALIGNMENT_CAP = math.radians(5.0)  # rad: misalignments beyond it earn no alignment potential


@dataclass(frozen=True)
class FlushRandomisation:
    """Per-episode randomisation of PPS-Flush-v0, drawn from the env's ``np_random`` only.

    - plate_tilt : half range of the plate's tilt about y, rad (about x: a fifth of it).
    - start_gap : (min, max) height of the tool tip above the plate at the start, m.
    - friction : (min, max) friction coefficient of tool and plate.
    - tilt_noise : the tolerance of the estimated tilt about y, the compliant direction, rad: its error
      is uniform within +- tilt_noise (one draw per episode); tilt_noise_x : that about x, in which
      every shape is stiff; gap_noise : the standard deviation of the estimated gap, m.
    - ft_noise_force, ft_noise_torque : white noise of the F/T sensor, N and N m.
    """

    plate_tilt: float = math.radians(3.0)
    start_gap: tuple[float, float] = (0.004, 0.008)
    friction: tuple[float, float] = (0.2, 0.4)
    tilt_noise: float = math.radians(1.5)
    tilt_noise_x: float = math.radians(0.02)
    gap_noise: float = 5e-4
    ft_noise_force: float = 0.2
    ft_noise_torque: float = 0.01

    def __post_init__(self) -> None:
        check_range("plate_tilt", self.plate_tilt, 0.0, math.radians(8))
        pair("start_gap", self.start_gap, 0.001, 0.05)
        pair("friction", self.friction, 0.0, 2.0)
        check_range("tilt_noise", self.tilt_noise, 0.0, math.radians(5))
        check_range("tilt_noise_x", self.tilt_noise_x, 0.0, math.radians(5))
        check_range("gap_noise", self.gap_noise, 0.0, 0.005)
        check_range("ft_noise_force", self.ft_noise_force, 0.0, 10.0)
        check_range("ft_noise_torque", self.ft_noise_torque, 0.0, 1.0)


@dataclass(frozen=True)
class FlushRewardWeights:
    """The reward's targets and weights; the reward is the sum of the weighted terms (each reported in
    ``info["reward_terms"]``), approach, force and alignment being potential differences: hovering earns
    nothing."""

    target_force: float = setting(10.0, "N: the normal force to press with")
    force_band: float = setting(
        3.0,
        "N: how far below target_force a seated tool may be (more is allowed up to the damage force, but the "
        "force potential pays for the excess)",
    )
    alignment_tolerance: float = setting(
        math.radians(0.3), "rad: the largest angle between the tool axis and the plate normal that counts as flush"
    )
    hold_steps: int = setting(10, "control steps seated (force in the band and flush) that make a success")
    approach: float = setting(1.0, "the decrease of the gap (tip above the plate, capped at 20 mm) per 10 mm")
    force: float = setting(2.0, "the decrease of |normal force - target| / target (capped at 1)")
    alignment: float = setting(0.5, "the decrease of the misalignment per degree (capped at 5 deg)")
    seated: float = setting(0.5, "per step seated")
    success: float = setting(10.0, "once, on success")
    failure: float = setting(5.0, "once, subtracted on damage or a physics fault")
    action: float = setting(0.01, "per step, minus the squared norm of the action")

    def __post_init__(self) -> None:
        check_weights(self)
        check_range("target_force", self.target_force, 1.0, 40.0)
        check_range("alignment_tolerance", self.alignment_tolerance, math.radians(0.05), math.radians(5))
        if not isinstance(self.hold_steps, int) or not 1 <= self.hold_steps <= 100:
            raise ValueError(f"hold_steps must be an integer in [1, 100], got {self.hold_steps!r}")


@dataclass(frozen=True)
class FlushScenario:
    """One episode's hidden truth and its estimates (m, rad)."""

    plate_tilt: Array  # (about x, about y)
    start_gap: float
    friction: float
    tilt_error: Array  # estimate minus truth, (2,)
    gap_error: float  # estimate minus truth

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> FlushScenario:
        """Explicit scenario for ``reset(options={"scenario": {...}})``; missing keys take defaults."""
        allowed = {"plate_tilt", "start_gap", "friction", "tilt_error", "gap_error"}
        unknown = sorted(set(d) - allowed)
        if unknown:
            raise ValueError(f"scenario has unknown keys {unknown}; allowed: {sorted(allowed)}")
        gap, friction = float(d.get("start_gap", 0.006)), float(d.get("friction", 0.3))  # type: ignore[arg-type]
        gap_error = float(d.get("gap_error", 0.0))  # type: ignore[arg-type]
        tilt = scenario_vector(d, "plate_tilt", 2)
        if not (0.001 <= gap <= 0.05 and 0.0 <= friction <= 2.0 and abs(gap_error) <= 0.005):
            raise ValueError(
                "scenario start_gap must be in [0.001, 0.05] m, friction in [0, 2], |gap_error| <= 0.005 m"
            )
        if np.any(np.abs(tilt) > math.radians(8)):
            raise ValueError(f"scenario plate_tilt must be within 8 deg about each axis, got {tilt!r}")
        return cls(tilt, gap, friction, scenario_vector(d, "tilt_error", 2), gap_error)


#: reward term names, in the order of ``info["reward_terms"]``; each also appears flat as ``reward_<term>``
FLUSH_REWARD_TERMS = ("approach", "force", "alignment", "seated", "success", "failure", "action")

#: info key -> meaning and unit: every step's info and the reset info (which adds ``scenario``)
FLUSH_INFO_KEYS: dict[str, str] = {
    "is_success": "bool: seated (flush, normal force at least target - band) for hold_steps steps in a row",
    "contact_force": "N: magnitude of the tool's contact force with the plate after this step",
    "peak_contact_force": "N: largest contact force so far in the episode",
    "normal_force": "N: the contact force along the plate normal",
    "force_error": "N: |normal_force - target_force| after this step (target_force before the first contact)",
    "rms_force_error": "N: root mean square of force_error over the steps since the first contact",
    "alignment_error": "rad: angle between the tool axis and the plate normal",
    "gap": "m: height of the tool tip above the plate (along its normal; negative: pressed in)",
    "seated_steps": "-: consecutive steps seated so far",
    **ROBOT_INFO_KEYS,
    **reward_info_keys(FLUSH_REWARD_TERMS),
}


#: the pressing tool: 94 mm long (its end face centre at the remote centre of compliance), an 80 mm square pad
FLUSH_TOOL = ToolSpec(length=0.094, width=0.080, mass=0.08)


class FlushTask(Task):
    """Flush pressing onto a plate of uncertain tilt on the :class:`~pps_gym.sim.WorkCell` shared with the robot."""

    tool = FLUSH_TOOL
    entries = (
        ObsEntry("plate_tilt_estimate", 2, -0.5, 0.5, "rad, about x and y, with estimation noise"),
        ObsEntry("gap_estimate", 1, -0.1, 0.1, "m, estimated tip above the plate along its estimated normal"),
    )
    reward_terms = FLUSH_REWARD_TERMS
    info_keys = FLUSH_INFO_KEYS
    episode_metrics = (
        EpisodeMetric("peak_contact_force", "peak contact force (N)"),
        EpisodeMetric("rms_force_error", "RMS normal-force error (N)"),
        EpisodeMetric("alignment_error", "final misalignment (deg)", 57.29577951308232),
    )

    def __init__(
        self, sim: WorkCell, rand: FlushRandomisation, weights: FlushRewardWeights, damage_force: float
    ) -> None:
        super().__init__(sim)
        sim.add_fixture("plate", PLATE)
        self.rand = rand
        self.w = weights
        self.damage_force = damage_force
        self.scenario: FlushScenario | None = None
        # the episode's state, set again by reset and after every control step
        self._plate_pos, self._normal = np.zeros(3), np.array([0.0, 0.0, 1.0])  # the true plate frame
        self._tilt_estimate = np.zeros(2)  # rad
        self.steps, self.seated_steps, self._contact_steps = 0, 0, 0
        self.peak_force, self._sq_sum = 0.0, 0.0  # N, N^2
        self._touched = False
        self.force_vec = np.zeros(3)  # N, the plate's force on the tool
        self.gap, self.alignment = 0.0, 0.0  # m, rad
        self.force, self.normal_force, self.force_error = 0.0, 0.0, 0.0  # N
        self._potentials = (0.0, 0.0, 0.0)

    @property
    def ft_noise(self) -> tuple[float, float]:
        """White noise of the F/T sensor (N, N m) that the robot's sensing adds."""
        return (self.rand.ft_noise_force, self.rand.ft_noise_torque)

    def sample(self, rng: np.random.Generator) -> FlushScenario:
        """An episode\'s scenario drawn from ``rng`` under the task\'s randomisation."""
        r = self.rand
        tilt = rng.uniform(-r.plate_tilt, r.plate_tilt) * np.array([0.2 * rng.uniform(-1, 1), 1.0])
        gap = float(rng.uniform(*r.start_gap))
        friction = float(rng.uniform(*r.friction))
        tilt_err = rng.uniform(-1.0, 1.0, 2) * np.array([r.tilt_noise_x, r.tilt_noise])
        gap_err = float(np.clip(rng.normal(0.0, r.gap_noise), -3 * r.gap_noise, 3 * r.gap_noise))
        return FlushScenario(tilt, gap, friction, tilt_err, gap_err)

    def reset(self, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        if options and "scenario" in options:
            self.scenario = FlushScenario.from_dict(options["scenario"])
        else:
            self.scenario = self.sample(rng)
        sc, sim = self.scenario, self.sim
        top = self.sim.tool_tip()[0] - np.array([0.0, 0.0, sc.start_gap])
        sim.place_fixture("plate", top, (float(sc.plate_tilt[0]), float(sc.plate_tilt[1])))
        sim.set_friction(sc.friction, "plate")
        sim.refresh_contacts()
        self._plate_pos, rot = sim.fixture_frame("plate")
        self._normal = rot[:, 2]
        self._tilt_estimate = sc.plate_tilt + sc.tilt_error
        self.steps = 0
        self.peak_force = 0.0
        self.seated_steps = 0
        self._touched = False
        self._sq_sum, self._contact_steps = 0.0, 0
        self.force_vec = np.zeros(3)
        self._read_tool()
        self._potentials = self._potential_values()

    # ------------------------------------------------------------------ step
    def _read_tool(self) -> None:
        tip, axis = self.sim.tool_tip()
        self.gap = float((tip - self._plate_pos) @ self._normal)
        self.alignment = math.acos(min(1.0, abs(float(axis @ self._normal))))
        self.force = float(np.linalg.norm(self.force_vec))
        self.normal_force = float(self.force_vec @ self._normal)
        self.force_error = abs(self.normal_force - self.w.target_force)

    def _potential_values(self) -> tuple[float, float, float]:
        w = self.w
        return (
            -min(max(self.gap, 0.0), GAP_CAP) / 0.01,
            -min(self.force_error / w.target_force, 1.0),
            -min(self.alignment, ALIGNMENT_CAP) / math.radians(1.0),
        )

    def after_physics(self) -> None:
        self.steps += 1
        self.force_vec = self.sim.contact_wrench("plate")
        self._read_tool()
        self.peak_force = max(self.peak_force, self.force)
        self._touched |= self.force >= CONTACT_FORCE
        if self._touched:
            self._sq_sum += self.force_error**2
            self._contact_steps += 1
        seated = self.normal_force >= self.w.target_force - self.w.force_band
        seated = seated and self.alignment <= self.w.alignment_tolerance
        self.seated_steps = self.seated_steps + 1 if seated else 0

    def evaluate(self, robot: PPSRobot, m: Measurement, action: Array) -> StepResult:
        health = robot.health(free_space=not self._touched and self.gap > 0.002)
        w = self.w
        success = self.seated_steps >= w.hold_steps
        failure = (not health.ok) or self.force > self.damage_force
        before, now = self._potentials, self._potential_values()
        self._potentials = now
        terms = {
            "approach": w.approach * (now[0] - before[0]),
            "force": w.force * (now[1] - before[1]),
            "alignment": w.alignment * (now[2] - before[2]),
            "seated": w.seated if self.seated_steps > 0 else 0.0,
            "success": w.success if success else 0.0,
            "failure": -w.failure if failure else 0.0,
            "action": -w.action * float(np.dot(action, action)),
        }
        info = self.info(m, health, success, terms)
        return StepResult(float(sum(terms.values())), bool(success or failure), info)

    # ------------------------------------------------------------ observation
    def observation(self, m: Measurement) -> dict[str, Array]:
        """The plate tilt estimate and the estimated gap under the estimated tip (along the estimated normal)."""
        sc = self.scenario
        assert sc is not None
        normal_est = euler_zyx(self._tilt_estimate[0], self._tilt_estimate[1], 0.0)[:, 2]
        gap_est = float((m.tip_estimate - self._plate_pos) @ normal_est) + sc.gap_error
        return {"plate_tilt_estimate": self._tilt_estimate, "gap_estimate": np.array([gap_est])}

    def task_info(self) -> dict[str, Any]:
        rms = math.sqrt(self._sq_sum / self._contact_steps) if self._contact_steps else 0.0
        return {
            "contact_force": self.force,
            "peak_contact_force": self.peak_force,
            "normal_force": self.normal_force,
            "force_error": self.force_error,
            "rms_force_error": rms,
            "alignment_error": self.alignment,
            "gap": self.gap,
            "seated_steps": float(self.seated_steps),
        }


#: name -> entry; the observation is their concatenation, in this order
FLUSH_OBS_LAYOUT = FlushTask.layout()


class PPSFlushEnv(PPSTaskEnv):
    """Flush pressing onto a plate of uncertain tilt with a reconfigurable 3-PPS manipulator: compliance wins.

    Description
    -----------
    A flat-ended square pad (80 mm, 94 mm long: its end face centre at the remote centre of compliance
    G) starts 4-8 mm above a 120 mm plate whose tilt about y (the compliant direction; about x a fifth
    of it) is up to 3 deg. The tilt about y is known only to within +- 1.5 deg (a uniform estimate
    error), that about x to 0.02 deg. The task is to seat the pad: flush within 0.3 deg with a normal
    force of at least 7 N (target 10 N) for 0.4 s. A stiff shape meets the plate on an edge and must be pressed hard
    (about 49 N per degree of misfit at 60 deg, at the pad's 40 mm half width) before it turns; near the singular
    shape the pad turns about G under a small moment and lies flat under the target force.

    @action_space@

    @observation_space@

    @rewards@

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``); the plate's tilt, gap,
    friction (0.2-0.4) and the estimates' errors are drawn from ``np_random``, or set with
    ``reset(options={"scenario": {...}})`` (keys of :class:`~pps_gym.envs.tasks.flush.FlushScenario`).

    Episode End
    -----------
    Terminated on success (seated for ``hold_steps`` = 10 steps in a row), on damage (contact force above
    ``damage_force``, default 100 N) or on a physics fault. Truncated by the registered time limit
    (150 steps of 40 ms = 6 s).

    @info_and_arguments@

    @rendering@

    Version History
    ---------------
    v0: initial release (before the first release, the tool, the tilt estimate's error model, the seating
    rule and the damage force were revised so that the task shows compliance winning).
    """

    task_class = FlushTask
    REWARD_WEIGHTS = FlushRewardWeights
    ARGUMENTS: ClassVar[dict[str, str]] = {
        "randomisation": "a FlushRandomisation, or a mapping of some of its fields: the plate's tilt, the gap, "
        "friction, the estimates' errors",
        "reward_weights": "a FlushRewardWeights, or a mapping of some of its fields: the targets and the weights",
        "damage_force": "N, > 0: a contact force above it ends the episode as a failure",
    }
    task: FlushTask

    def __init__(
        self,
        randomisation: FlushRandomisation | dict[str, Any] | None = None,
        reward_weights: FlushRewardWeights | dict[str, Any] | None = None,
        damage_force: float = 100.0,
        **shared: Any,
    ) -> None:
        self.randomisation = from_mapping(FlushRandomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(FlushRewardWeights, reward_weights, "reward_weights")
        self.damage_force = check_range("damage_force", damage_force, 0.0, 1e4, low_open=True)
        own = {"randomisation": randomisation, "reward_weights": reward_weights, "damage_force": damage_force}
        super().__init__(own, **shared)
        self.start(FlushTask(self.robot.sim, self.randomisation, self.reward_weights, self.damage_force))

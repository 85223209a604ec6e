"""PPS-Insert-v0's settings and pure rules: the randomisation and reward weights an env takes
(:class:`InsertRandomisation`, :class:`InsertRewardWeights`), an episode's scenario (:class:`InsertScenario`),
and the rules (:class:`InsertRules`: scenario sampling, disturbance draws, reward, success and failure, on the
quantities they are handed, :class:`InsertStepState`). Nothing here knows the simulator; the task on the
shared cell is :mod:`pps_gym.envs.tasks.insert`.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...core.checks import check_range
from ..config import check_weights, pair, scenario_vector, setting, values_in_range
from ..thresholds import COMPLIANT_SHAPE_DEG, CONTACT_FORCE, STAR_SHAPE_DEG

__all__ = [
    "APPROACH_DEPTH",
    "DEPRECATED_NAMES",
    "CLEARANCE_RANGE",
    "EASY_SUCCESS_DEPTH",
    "LATERAL_CAP",
    "MAX_CLEARANCES",
    "SUCCESS_DEPTH",
    "InsertRandomisation",
    "InsertRewardWeights",
    "InsertRules",
    "InsertScenario",
    "InsertStepState",
]

#: m, diametral: the hole clearances PPS-Insert-v0 builds
CLEARANCE_RANGE = (1e-4, 2e-3)
#: hole bodies one env may build for clearance randomisation
MAX_CLEARANCES = 8


@dataclass(frozen=True)
class InsertRandomisation:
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

    def scaled(self, difficulty: float) -> InsertRandomisation:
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
class InsertRewardWeights:
    """The reward is the sum of these terms (each reported in ``info["reward_terms"]``); positioning and insertion
    are potential differences, so hovering earns nothing and the only lasting reward is inserting."""

    positioning: float = setting(
        0.25,
        "per step in free space, the decrease of the tip's lateral error to the hole axis (capped at 10 mm) per "
        "mm; a decrease is credited in proportion to how stiff the shape is (0 at delta <= 20 deg, 1 at >= 60 "
        "deg), an increase always costs",
    )
    free_shape: float = setting(
        0.0,
        "per step in free space, minus how far the shape is from the star shape (1 minus the positioning term's "
        "stiffness credit), so that turning compliant costs for every step before the touch it is for (0: off)",
    )
    force: float = setting(0.2, "per step, minus (contact force - force_free) / 10 N when above force_free")
    force_free: float = setting(5.0, "N: the contact force that costs nothing")
    peak: float = setting(
        0.0,
        "per step, minus the rise of the episode's peak contact force above force_free, / 10 N: over an episode "
        "minus (peak - force_free) / 10 N, the evaluation's peak-force metric, paid when the peak is reached "
        "(0: off)",
    )
    insertion: float = setting(
        1.0, "per step, the depth gained (from 30 mm above the hole top to the success depth) / the success depth"
    )
    success: float = setting(10.0, "once, on success")
    failure: float = setting(5.0, "once, subtracted on damage or a physics fault")
    action: float = setting(0.01, "per step, minus the squared norm of the action")

    def __post_init__(self) -> None:
        check_weights(self)


Array = NDArray[np.float64]
#: m below the hole top along its axis
SUCCESS_DEPTH = 0.015
#: m: the success depth of a curriculum's first stage (difficulty 0)
EASY_SUCCESS_DEPTH = 0.002
#: m above the hole top where the depth potential starts
APPROACH_DEPTH = 0.03
#: m: lateral errors beyond it earn no positioning potential
LATERAL_CAP = 0.01


@dataclass(frozen=True)
class InsertScenario:
    """One episode's hidden truth and its estimates (world frame, m and rad)."""

    hole_offset: Array  # lateral (x, y) of the hole axis from the start tip
    start_height: float  # tip above the hole top at the start
    hole_tilt: Array  # (about x, about y)
    friction: float
    position_error: Array  # estimate minus truth, (3,)
    angle_error: Array  # estimate minus truth, (2,)
    clearance: float | None = None  # diametral, m; None: the env's

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> InsertScenario:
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
class InsertStepState:
    """What the task needs after each control step (true values unless said)."""

    tip_lateral: float  # m, tip distance from the hole axis (in the hole frame)
    depth: float  # m, tip below the hole top along the axis (negative above)
    contact_force: float  # N
    delta: float  # rad, current shape
    action: Array
    physics_ok: bool
    clearance: float = 5e-4  # m, diametral: the episode's hole


class InsertRules:
    """Scenario sampling, disturbance draws, reward, success and failure for peg-in-hole with shape
    switching, for one difficulty (``randomisation`` and ``success_depth``, m); knows nothing of the simulator.
    It keeps what the reward's potentials need of the episode's last step (:meth:`start` begins an episode)."""

    def __init__(
        self,
        randomisation: InsertRandomisation,
        weights: InsertRewardWeights,
        damage_force: float,
        success_depth: float = SUCCESS_DEPTH,
    ) -> None:
        self.rand = randomisation
        self.w = weights
        self.damage_force = damage_force
        self.success_depth = success_depth
        self._prev_depth = 0.0
        self._prev_lateral = 0.0
        self._prev_peak = 0.0

    def sample(self, rng: np.random.Generator) -> InsertScenario:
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
        return InsertScenario(offset, height, tilt, friction, pos_err, ang_err, clearance)

    def disturbance(self, rng: np.random.Generator) -> Array:
        """A new lateral disturbance force (3,), N."""
        angle = rng.uniform(0.0, 2 * math.pi)
        size = rng.uniform(0.0, self.rand.disturbance_force)
        return np.array([size * math.cos(angle), size * math.sin(angle), 0.0])

    def at_difficulty(self, randomisation: InsertRandomisation, success_depth: float) -> InsertRules:
        """These rules at another difficulty (its randomisation and success depth), the episode's potentials
        kept: a curriculum may raise the difficulty within an episode."""
        rules = InsertRules(randomisation, self.w, self.damage_force, success_depth)
        rules._prev_depth, rules._prev_lateral, rules._prev_peak = self._prev_depth, self._prev_lateral, self._prev_peak
        return rules

    def start(self, depth: float, lateral: float) -> None:
        """Begin an episode from the tip's depth and lateral error (m)."""
        self._prev_depth = depth
        self._prev_lateral = lateral
        self._prev_peak = 0.0

    def is_success(self, s: InsertStepState) -> bool:
        """Whether the step state ``s`` is an insertion: deep enough and within the clearance of the axis."""
        # within the clearance: half of it geometrically, the rest absorbs the contact margin
        return s.depth >= self.success_depth and s.tip_lateral <= s.clearance

    def is_failure(self, s: InsertStepState) -> bool:
        """Whether ``s`` ends the episode as a failure: a physics fault, or a contact force above damage_force."""
        return (not s.physics_ok) or s.contact_force > self.damage_force

    def reward(self, s: InsertStepState, success: bool, failure: bool) -> tuple[float, dict[str, float]]:
        """Reward and its parts (see :class:`~pps_gym.envs.InsertRewardWeights`)."""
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


#: the names this module's classes had before they were prefixed like the other tasks', kept for one release
DEPRECATED_NAMES = {
    "Randomisation": "InsertRandomisation",
    "RewardWeights": "InsertRewardWeights",
    "Scenario": "InsertScenario",
    "StepState": "InsertStepState",
}


def __getattr__(name: str) -> Any:
    if name in DEPRECATED_NAMES:
        new = DEPRECATED_NAMES[name]
        warnings.warn(f"{name} is now {new}; the old name goes in the next release", DeprecationWarning, stacklevel=2)
        return globals()[new]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

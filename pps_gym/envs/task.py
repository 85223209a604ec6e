"""Task logic of PPS-Insert-v0: scenario sampling, reward, success and termination.

Knows nothing of the simulator: it works on the measured and true quantities the environment hands it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .config import Randomisation, RewardWeights

__all__ = ["CONTACT_FORCE", "FREE_SPACE_HEIGHT", "InsertTask", "Scenario", "StepState"]

Array = NDArray[np.float64]
SUCCESS_DEPTH = 0.015  # m below the hole top along its axis
CONTACT_FORCE = 0.5  # N: above it the peg is in contact
FREE_SPACE_HEIGHT = 0.002  # m: a tip this far above the hole top, out of contact, is in free space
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

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> Scenario:
        """Explicit scenario for ``reset(options={"scenario": {...}})``; missing keys are zero."""
        allowed = {"hole_offset", "start_height", "hole_tilt", "friction", "position_error", "angle_error"}
        unknown = sorted(set(d) - allowed)
        if unknown:
            raise ValueError(f"scenario has unknown keys {unknown}; allowed: {sorted(allowed)}")

        def vec(key: str, n: int, default: float = 0.0) -> Array:
            v = np.asarray(d.get(key, [default] * n), dtype=float).reshape(-1)
            if v.shape != (n,) or not np.all(np.isfinite(v)):
                raise ValueError(f"scenario[{key!r}] must be {n} finite numbers, got {d.get(key)!r}")
            return v

        height = float(d.get("start_height", 0.012))  # type: ignore[arg-type]
        friction = float(d.get("friction", 0.3))  # type: ignore[arg-type]
        if not (0.0 <= height <= 0.1 and 0.0 <= friction <= 2.0):
            raise ValueError("scenario start_height must be in [0, 0.1] m and friction in [0, 2]")
        return cls(
            vec("hole_offset", 2),
            height,
            vec("hole_tilt", 2),
            friction,
            vec("position_error", 3),
            vec("angle_error", 2),
        )


@dataclass
class StepState:
    """What the task needs after each control step (true values unless said)."""

    tip_lateral: float  # m, tip distance from the hole axis (in the hole frame)
    depth: float  # m, tip below the hole top along the axis (negative above)
    contact_force: float  # N
    delta: float  # rad, current shape
    action: Array
    physics_ok: bool


class InsertTask:
    """Goal sampling, reward, success and failure for peg-in-hole with shape switching."""

    def __init__(
        self, randomisation: Randomisation, weights: RewardWeights, clearance: float, damage_force: float
    ) -> None:
        self.rand = randomisation
        self.w = weights
        self.clearance = clearance
        self.damage_force = damage_force
        self._prev_depth = 0.0
        self._prev_lateral = 0.0

    def sample(self, rng: np.random.Generator) -> Scenario:
        """Draw a scenario from ``rng`` (the environment's ``np_random``)."""
        r = self.rand
        offset = rng.uniform([-r.hole_offset_x, -r.hole_offset_y], [r.hole_offset_x, r.hole_offset_y])
        tilt = rng.uniform(-r.hole_tilt, r.hole_tilt) * np.array([0.2 * rng.uniform(-1, 1), 1.0])
        pos_err = np.clip(
            rng.normal(0.0, r.hole_noise_position, 3), -3 * r.hole_noise_position, 3 * r.hole_noise_position
        )
        ang_err = np.clip(rng.normal(0.0, r.hole_noise_angle, 2), -3 * r.hole_noise_angle, 3 * r.hole_noise_angle)
        return Scenario(
            offset, float(rng.uniform(*r.start_height)), tilt, float(rng.uniform(*r.friction)), pos_err, ang_err
        )

    def disturbance(self, rng: np.random.Generator) -> Array:
        """A new lateral disturbance force (3,), N."""
        angle = rng.uniform(0.0, 2 * math.pi)
        size = rng.uniform(0.0, self.rand.disturbance_force)
        return np.array([size * math.cos(angle), size * math.sin(angle), 0.0])

    def start(self, depth: float, lateral: float) -> None:
        """Begin an episode from the tip's depth and lateral error (m)."""
        self._prev_depth = depth
        self._prev_lateral = lateral

    def is_success(self, s: StepState) -> bool:
        # within the clearance: half of it geometrically, the rest absorbs the contact margin
        return s.depth >= SUCCESS_DEPTH and s.tip_lateral <= self.clearance

    def is_failure(self, s: StepState) -> bool:
        return (not s.physics_ok) or s.contact_force > self.damage_force

    def reward(self, s: StepState, success: bool, failure: bool) -> tuple[float, dict[str, float]]:
        """Reward and its parts (see :class:`~pps_gym.envs.config.RewardWeights`)."""
        w = self.w
        free = s.contact_force < CONTACT_FORCE and s.depth < 0.0
        # lateral potential -e / 1 mm (capped at 10 mm): getting closer is credited in proportion to the
        # shape's stiffness, drifting away always costs, so compliant wandering cannot farm it
        gain = min(self._prev_lateral, LATERAL_CAP) - min(s.tip_lateral, LATERAL_CAP)
        credit = min(1.0, max(0.0, (math.degrees(s.delta) - 20.0) / 40.0))
        positioning = w.positioning * (gain * credit if gain > 0 else gain) / 1e-3 if free else 0.0
        # depth potential from APPROACH_DEPTH above the hole top down to the success depth
        depth_now = min(max(s.depth, -APPROACH_DEPTH), SUCCESS_DEPTH)
        depth_before = min(max(self._prev_depth, -APPROACH_DEPTH), SUCCESS_DEPTH)
        terms = {
            "positioning": positioning,
            "force": -w.force * max(0.0, s.contact_force - w.force_free) / 10.0,
            "insertion": w.insertion * (depth_now - depth_before) / SUCCESS_DEPTH,
            "success": w.success if success else 0.0,
            "failure": -w.failure if failure else 0.0,
            "action": -w.action * float(np.dot(s.action, s.action)),
        }
        self._prev_depth = s.depth
        self._prev_lateral = s.tip_lateral
        return float(sum(terms.values())), terms

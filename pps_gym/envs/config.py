"""Settings of PPS-Insert-v0 (scene randomisation, reward weights) and the helpers every task's settings
use (SI units)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from ..core.checks import check_range

__all__ = ["CLEARANCE_RANGE", "Randomisation", "RewardWeights", "from_mapping", "pair", "scenario_vector"]

T = TypeVar("T")


def from_mapping(cls: type[T], value: T | dict[str, Any] | None, name: str) -> T:
    """Build ``cls`` from an instance, a mapping of its fields (unknown keys are an error) or None."""
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if not isinstance(value, dict):
        raise ValueError(f"{name} must be a {cls.__name__} or a mapping of its fields, got {type(value).__name__}")
    allowed = {f.name for f in fields(cls)}  # type: ignore[arg-type]
    unknown = sorted(set(value) - allowed)
    if unknown:
        raise ValueError(f"{name} has unknown keys {unknown}; allowed: {sorted(allowed)}")
    return cls(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in value.items()})


def scenario_vector(d: dict[str, object], key: str, n: int, default: float = 0.0) -> NDArray[np.float64]:
    """``d[key]`` as a flat float array of ``n`` finite numbers (all ``default`` when missing); anything
    else raises ``ValueError`` naming the scenario key."""
    v = np.asarray(d.get(key, [default] * n), dtype=float).reshape(-1)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ValueError(f"scenario[{key!r}] must be {n} finite numbers, got {d.get(key)!r}")
    return v


def pair(name: str, value: tuple[float, float], low: float, high: float) -> None:
    if len(value) != 2:
        raise ValueError(f"{name} must be a (min, max) pair, got {value!r}")
    lo, hi = (check_range(name, v, low, high) for v in value)
    if lo > hi:
        raise ValueError(f"{name} must have min <= max, got {value!r}")


def values_in_range(
    name: str, value: Any, count: tuple[int, int], low: float, high: float, unit: str
) -> tuple[float, ...]:
    """``value`` as a tuple of ``count[0]`` to ``count[1]`` numbers (``unit``), each in [low, high]; the
    errors name the parameter and the allowed count or range."""
    try:
        if isinstance(value, str | bytes):
            raise TypeError
        values = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of numbers ({unit}), got {value!r}") from None
    if not count[0] <= len(values) <= count[1]:
        raise ValueError(f"{name} must hold {count[0]} to {count[1]} values, got {len(values)}")
    return tuple(check_range(name, v, low, high) for v in values)


CLEARANCE_RANGE = (1e-4, 2e-3)  # m, diametral: the hole clearances PPS-Insert-v0 builds
MAX_CLEARANCES = 8  # hole bodies one env may build for clearance randomisation


@dataclass(frozen=True)
class Randomisation:
    """Per-episode randomisation, drawn from the environment's ``np_random`` only.

    hole_offset_x, hole_offset_y : half range of the hole's lateral offset from the tip's start, m.
        x is the compliant direction (the peg reaches it by tilting about y, the axis of the free
        rotation at the near-singular shape).
    hole_tilt : half range of the hole axis tilt about y, rad (about x: a fifth of it).
    start_height : (min, max) height of the tip above the hole top at the start, m.
    friction : (min, max) friction coefficient of peg and hole.
    hole_noise_position, hole_noise_angle : standard deviation of the hole pose estimate, m and rad
        (one estimate per episode, clipped at 3 sigma).
    ft_noise_force, ft_noise_torque : white noise of the F/T sensor, N and N m.
    disturbance_force : largest lateral force on the peg (at its middle) in free space, N; its
        direction and size are redrawn every ``disturbance_period`` s.
    clearances : diametral hole clearances, m, one drawn uniformly per episode (each a hole body built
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

    positioning : per step in free space, the decrease of the tip's lateral error e to the hole axis
        (capped at 10 mm) per millimetre; a decrease is credited in proportion to how stiff the shape
        is (0 at delta <= 20 deg, 1 at >= 60 deg), an increase always costs.
    force : per step, minus (contact force - force_free) / 10 N when above ``force_free`` N.
    peak : per step, minus the rise of the episode's peak contact force above ``force_free`` N, / 10 N:
        over an episode it sums to minus (peak - force_free) / 10 N, the evaluation's peak-force metric,
        paid when the peak is reached (0, the default: off).
    insertion : per step, the depth gained (counted from 30 mm above the hole top to the success
        depth) divided by the success depth (15 mm): a potential difference.
    success : once, on success. failure : once, subtracted on damage or a physics fault.
    action : per step, minus the squared norm of the action.
    """

    positioning: float = 0.25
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

"""Design parameters of the 3-PPS manipulator and the errors the core raises."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .checks import check_range

__all__ = ["Design", "InfeasiblePoseError", "sensed_shape"]


class InfeasiblePoseError(ValueError):
    """A design or pose that the mechanism cannot assemble (the message says why)."""


def sensed_shape(delta: float, floor: float = 1e-6) -> float:
    """A measured or observed shape angle (rad) clamped into the range the models take, [``floor``, pi/2]:
    a simulated shape can dip below 0 and a float32 observation rounds pi/2 up, past the range."""
    return min(max(delta, floor), math.pi / 2)


@dataclass(frozen=True)
class Design:
    """Geometry of a 3-PPS manipulator (paper, Section 3).

    Parameters
    ----------
    a : float
        Side of the equilateral moving platform (MP), metres, > 0.
    b : float
        Side of the equilateral base, metres, > 0.
    delta : float
        Pan angle of the limb planes of limbs 2 and 3, radians, in [0, pi/2].
        pi/3 is the star shape, pi/2 the T shape, 0 the singular shape.
    gamma : float
        Tilt of the active prismatic axes from the base plane, radians, in [0, pi/2]
        (pi/2: vertical actuators; 0: singular shape).
    passive_stroke : float
        Half stroke of the passive prismatic joints, metres: poses needing
        ``|d_i| > passive_stroke`` are infeasible. Default 1 m, several times the platform size:
        it catches the 1/sin(delta) runaway of the parasitic x when a != b and delta -> 0.
        ``math.inf`` disables the check.
    """

    a: float
    b: float
    delta: float
    gamma: float
    passive_stroke: float = 1.0

    def __post_init__(self) -> None:
        for name in ("a", "b"):
            object.__setattr__(self, name, check_range(name, getattr(self, name), 0.0, math.inf, low_open=True))
        for name in ("delta", "gamma"):
            object.__setattr__(self, name, check_range(name, getattr(self, name), 0.0, math.pi / 2))
        stroke = float(self.passive_stroke)
        if math.isnan(stroke) or stroke <= 0.0:
            raise ValueError(f"passive_stroke must be in (0, inf], got {self.passive_stroke!r}")
        object.__setattr__(self, "passive_stroke", stroke)

    @classmethod
    def from_degrees(cls, a: float, b: float, delta_deg: float, gamma_deg: float, **kwargs: float) -> Design:
        """Build a design with the two shape angles given in degrees (lengths still in metres)."""
        return cls(a, b, math.radians(delta_deg), math.radians(gamma_deg), **kwargs)

    def with_shape(self, delta: float | None = None, gamma: float | None = None) -> Design:
        """Return a copy with another base shape (radians); ``None`` keeps the current value."""
        return Design(
            self.a,
            self.b,
            self.delta if delta is None else delta,
            self.gamma if gamma is None else gamma,
            self.passive_stroke,
        )

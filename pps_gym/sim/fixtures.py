"""What a task describes its scene with, whatever the engine: fixtures as boxes (:class:`FixtureSpec`), the
chamfered hole (:class:`HoleSpec`), and the contact points an engine reports (:class:`Contact`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..core.checks import check_range

__all__ = ["Contact", "FixtureSpec", "HoleSpec"]

Array = NDArray[np.float64]

#: the funnel plates' orientations (x, y, z, w): pitched 45 deg down, at yaw k * 90 deg, as PyBullet's
#: ``getQuaternionFromEuler([0, -pi/4, k pi/2])`` gives them to the last bit (a formula in Python differs in
#: the last bits, and PyBullet's rollouts stay the same bit for bit; tests/sim/test_fixtures.py)
FUNNEL_QUATERNIONS = (
    (0.0, -0.3826834323650898, 0.0, 0.9238795325112867),
    (0.27059805007309845, -0.2705980500730985, 0.6532814824381882, 0.6532814824381883),
    (0.3826834323650898, -2.3432602026631493e-17, 0.9238795325112867, 5.657130561438501e-17),
    (0.27059805007309856, 0.2705980500730985, 0.6532814824381884, -0.6532814824381883),
)


@dataclass(frozen=True)
class Contact:
    """One contact point between the peg (and the mechanism) and a fixture, after the last physics step.

    ``position``: on the fixture and ``peg_position`` on the peg (or another link of the mechanism), world
    frame (m) (3,); ``normal``: unit, from the fixture to the peg, world frame (3,): the direction of the
    normal force on the peg; ``normal_force`` (N); ``distance``: signed separation along ``normal`` (m),
    negative for penetration. A point Bullet keeps from earlier steps may have drifted: its two positions
    are then apart across the normal too, by up to ``SimConfig.contact_breaking_threshold``.
    """

    position: Array
    peg_position: Array
    normal: Array
    normal_force: float
    distance: float


@dataclass(frozen=True)
class HoleSpec:
    """Square hole in a block, with a 45 deg funnel chamfer above its rim (m).

    ``clearance`` is diametral (hole side = peg side + clearance), ``depth`` the hole depth,
    ``chamfer`` the funnel height (and its widening per side), ``outer`` the block side.
    """

    clearance: float = 5e-4
    depth: float = 0.025
    chamfer: float = 0.003
    outer: float = 0.06
    friction: float = 0.3

    def __post_init__(self) -> None:
        check_range("clearance", self.clearance, 1e-4, 5e-3)
        check_range("depth", self.depth, 0.02, 0.2)
        check_range("chamfer", self.chamfer, 0.0, 0.02, low_open=True)
        check_range("outer", self.outer, 0.02, 1.0)
        check_range("friction", self.friction, 0.0, 10.0)


def _triple(values: Any) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def _quaternion(values: Any) -> tuple[float, float, float, float]:
    x, y, z, w = (float(v) for v in values)
    return (x, y, z, w)


def _hole_shapes(peg_width: float, spec: HoleSpec) -> tuple[list[Any], ...]:
    """Boxes (half extents, positions, orientations) of the fixture in its frame: top at z = 0."""
    w = peg_width + spec.clearance
    o, d, c, t = spec.outer, spec.depth, spec.chamfer, 0.002
    wall = (o - w) / 2
    half, pos, orn = [], [], []
    for sx in (1, -1):  # walls at +-x span the whole block in y
        half.append([wall / 2, o / 2, d / 2])
        pos.append([sx * (w / 2 + wall / 2), 0.0, -d / 2])
        orn.append([0.0, 0.0, 0.0, 1.0])
    for sy in (1, -1):
        half.append([w / 2, wall / 2, d / 2])
        pos.append([0.0, sy * (w / 2 + wall / 2), -d / 2])
        orn.append([0.0, 0.0, 0.0, 1.0])
    half.append([o / 2, o / 2, 0.0025])  # floor
    pos.append([0.0, 0.0, -d - 0.0025])
    orn.append([0.0, 0.0, 0.0, 1.0])
    s2 = math.sqrt(0.5)
    for k in range(4):  # funnel plates: inner faces from the rim (z = 0) up and out at 45 deg
        yaw = k * math.pi / 2
        mid = np.array([w / 2 + c / 2, 0.0, c / 2]) + t / 2 * np.array([s2, 0.0, -s2])
        rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
        half.append([c * s2, w / 2 + c, t / 2])
        pos.append(list(rz @ mid))
        orn.append(list(FUNNEL_QUATERNIONS[k]))
    return half, pos, orn


@dataclass(frozen=True)
class FixtureSpec:
    """A static scene object of boxes, in its own frame (m): what a task adds to the simulation.

    ``half_extents``, ``positions`` (x, y, z) and ``orientations`` (quaternions x, y, z, w) of the
    boxes, one row per box; ``colour`` RGBA; ``friction`` its lateral friction coefficient;
    ``pedestal_top`` the z (fixture frame) from which, with scenery, a visual pedestal of half width
    ``pedestal_half_width`` reaches down to the floor (None: no pedestal).
    """

    half_extents: tuple[tuple[float, float, float], ...]
    positions: tuple[tuple[float, float, float], ...]
    orientations: tuple[tuple[float, float, float, float], ...]
    colour: tuple[float, float, float, float] = (0.45, 0.55, 0.6, 1.0)
    friction: float = 0.3
    pedestal_top: float | None = None
    pedestal_half_width: float = 0.02

    def __post_init__(self) -> None:
        n = len(self.half_extents)
        if n == 0 or len(self.positions) != n or len(self.orientations) != n:
            raise ValueError(
                f"half_extents, positions and orientations must have one row per box (>= 1), got "
                f"{n}, {len(self.positions)} and {len(self.orientations)}"
            )
        for row in self.half_extents:
            if len(row) != 3 or not all(0.0 < float(v) <= 1.0 for v in row):
                raise ValueError(f"half_extents rows must be 3 lengths in (0, 1] m, got {row!r}")
        check_range("friction", self.friction, 0.0, 10.0)

    @classmethod
    def of_hole(cls, peg_width: float, spec: HoleSpec) -> FixtureSpec:
        """The chamfered square hole ``spec`` for a peg of side ``peg_width`` (m): top centre at z = 0."""
        half, pos, orn = _hole_shapes(peg_width, spec)
        return cls(
            tuple(_triple(r) for r in half),
            tuple(_triple(r) for r in pos),
            tuple(_quaternion(r) for r in orn),
            friction=spec.friction,
            pedestal_top=-spec.depth - 0.005,
            pedestal_half_width=spec.outer / 3,
        )

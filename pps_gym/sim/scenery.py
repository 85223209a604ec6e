"""Visual-only geometry: how the 3-PPS looks in frames, videos and the GUI. Nothing here collides or has
mass, so it cannot change the dynamics (``tests/sim`` checks that seeded rollouts are identical).

With ``scenery`` the mechanism shows its base with the shape actuator R (two motors turning the arms of
limbs 2 and 3), the three actuated rails along f_i with their carriages, the passive sliders along g_i
(a rod sliding through each carriage's constraint block), the spherical joints at the MP, and, with the
hole, a floor and a pedestal that carries the fixture. Without it, only the moving parts are drawn.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pybullet

from ..core import Design, limb_axes, triangle_points
from .config import ToolSpec

__all__ = ["RAIL_LENGTH", "ROD_LENGTH", "mechanism_visuals", "add_floor", "pedestal_visual"]

#: m, drawn length of each actuated rail from its base point along f_i
RAIL_LENGTH = 0.40
#: m, drawn length of each passive slider rod, from the spherical joint back along -g_i
ROD_LENGTH = 0.20
FLOOR_Z = -0.015  # m, the floor's top, just under the base plate

STEEL = [0.72, 0.74, 0.78, 1.0]
DARK = [0.3, 0.3, 0.33, 1.0]
CARRIAGE = [0.2, 0.4, 0.8, 1.0]
ROD = [0.85, 0.45, 0.15, 1.0]
MOTOR = [0.65, 0.15, 0.15, 1.0]


def _z_to(u: np.ndarray) -> list[float]:
    """Quaternion (x, y, z, w) turning the z axis onto the unit vector ``u``."""
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, u)
    s = float(np.linalg.norm(axis))
    if s < 1e-12:
        return [0.0, 0.0, 0.0, 1.0] if u[2] > 0 else [1.0, 0.0, 0.0, 0.0]
    angle = math.atan2(s, float(z @ u))
    axis = axis / s * math.sin(angle / 2)
    return [float(axis[0]), float(axis[1]), float(axis[2]), math.cos(angle / 2)]


def _bar(start: np.ndarray, direction: np.ndarray, length: float, half_width: float) -> dict[str, Any]:
    """A box of ``length`` from ``start`` along the unit ``direction``."""
    return {
        "type": pybullet.GEOM_BOX,
        "halfExtents": [half_width, half_width, length / 2],
        "pos": [float(v) for v in start + direction * length / 2],
        "orn": _z_to(direction),
    }


def _shape_array(client: Any, parts: list[tuple[dict[str, Any], list[float]]]) -> int:
    """One visual shape made of ``parts`` (geometry, colour)."""
    kw: dict[str, list[Any]] = {k: [] for k in ("types", "half", "radii", "lengths", "pos", "orn", "rgba")}
    for geometry, colour in parts:
        kw["types"].append(geometry["type"])
        kw["half"].append(geometry.get("halfExtents", [0.0, 0.0, 0.0]))
        kw["radii"].append(geometry.get("radius", 0.0))
        kw["lengths"].append(geometry.get("length", 0.0))
        kw["pos"].append(geometry["pos"])
        kw["orn"].append(geometry.get("orn", [0.0, 0.0, 0.0, 1.0]))
        kw["rgba"].append(colour)
    return int(
        client.createVisualShapeArray(
            shapeTypes=kw["types"],
            halfExtents=kw["half"],
            radii=kw["radii"],
            lengths=kw["lengths"],
            visualFramePositions=kw["pos"],
            visualFrameOrientations=kw["orn"],
            rgbaColors=kw["rgba"],
        )
    )


def _cylinder(pos: np.ndarray | list[float], radius: float, length: float) -> dict[str, Any]:
    return {"type": pybullet.GEOM_CYLINDER, "radius": radius, "length": length, "pos": [float(v) for v in pos]}


def _box(pos: np.ndarray | list[float], half: list[float]) -> dict[str, Any]:
    return {"type": pybullet.GEOM_BOX, "halfExtents": half, "pos": [float(v) for v in pos]}


def _sphere(radius: float) -> dict[str, Any]:
    return {"type": pybullet.GEOM_SPHERE, "radius": radius, "pos": [0.0, 0.0, 0.0]}


def mechanism_visuals(client: Any, design: Design, peg: ToolSpec | None, scenery: bool) -> dict[str, int]:
    """Visual shape ids by link name (``base``, ``carriage``, ``constraint``, ``slider_1``, ``slider_23``,
    ``arm``, ``platform``, ``peg``); frames as in :func:`~pps_gym.sim.mechanism.build_mechanism`."""
    c = client
    a_pts, b_pts = triangle_points(design.a), triangle_points(design.b)
    f1, g1, _ = (v[0] for v in limb_axes(design.delta, design.gamma))
    f0, g0, _ = (v[1] for v in limb_axes(0.0, design.gamma))  # limbs 2 and 3 in their arm frames
    r_mp = design.a / np.sqrt(3.0)
    plate = _cylinder([0, 0, -0.01], design.b / np.sqrt(3.0) * 1.2, 0.01)
    base_parts = [(plate, DARK)]
    slider_1, slider_23 = [(_sphere(0.01), DARK)], [(_sphere(0.01), DARK)]
    arm_parts = [(_box([0, 0, 0], [0.03, 0.01, 0.005]), [0.5, 0.5, 0.5, 1.0])]
    if scenery:
        base_parts.append((_bar(b_pts[0], f1, RAIL_LENGTH, 0.006), STEEL))
        base_parts += [(_cylinder(b_pts[k] + [0, 0, -0.005], 0.014, 0.02), MOTOR) for k in (1, 2)]
        arm_parts.append((_bar(np.zeros(3), f0, RAIL_LENGTH, 0.006), STEEL))
        slider_1.append((_bar(np.zeros(3), -g1, ROD_LENGTH, 0.004), ROD))
        slider_23.append((_bar(np.zeros(3), -g0, ROD_LENGTH, 0.004), ROD))
    visuals = {
        "base": _shape_array(c, base_parts),
        "arm": _shape_array(c, arm_parts),
        "slider_1": _shape_array(c, slider_1),
        "slider_23": _shape_array(c, slider_23),
        "carriage": _shape_array(c, [(_box([0, 0, 0], [0.015, 0.015, 0.015]), CARRIAGE)]),
        "constraint": _shape_array(c, [(_box([0, 0, 0], [0.01, 0.01, 0.01]), [0.8, 0.5, 0.2, 1.0])]),
        "platform": _shape_array(c, [(_cylinder(-a_pts[0], r_mp, 0.01), [0.7, 0.7, 0.75, 1.0])]),
    }
    if peg is not None:
        half = [peg.width / 2, peg.width / 2, peg.length / 2]
        visuals["peg"] = _shape_array(c, [(_box([0, 0, -peg.length / 2], half), [0.85, 0.7, 0.2, 1.0])])
    return visuals


def pedestal_visual(bottom: float, height: float, half_width: float) -> tuple[list[float], list[float]]:
    """(half extents, position) of a pedestal box in a fixture's frame, from ``bottom`` (z, m) down by
    ``height`` m."""
    return [half_width, half_width, height / 2], [0.0, 0.0, bottom - height / 2]


def add_floor(client: Any, size: float = 4.0) -> int:
    """A collision-free, massless floor slab whose top is at ``FLOOR_Z``; returns its body id."""
    visual = _shape_array(client, [(_box([0, 0, -0.005], [size / 2, size / 2, 0.005]), [0.86, 0.85, 0.8, 1.0])])
    return int(client.createMultiBody(baseMass=0.0, baseVisualShapeIndex=visual, basePosition=[0.0, 0.0, FLOOR_Z]))

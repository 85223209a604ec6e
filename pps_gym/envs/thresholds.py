"""Thresholds shared by the envs, the scripted baselines and the evaluation: one source for each.

Forces in N, lengths in m, angles in rad.
"""

from __future__ import annotations

import math

__all__ = [
    "COMPLIANT_SHAPE",
    "COMPLIANT_SHAPE_DEG",
    "COMPLIANT_TARGET",
    "COMPLIANT_TARGET_DEG",
    "CONTACT_FORCE",
    "FREE_SPACE_HEIGHT",
    "STAR_SHAPE",
    "STAR_SHAPE_DEG",
    "STIFF_SHAPE",
    "STIFF_SHAPE_DEG",
]

#: N: a true contact force above it is contact (info, reward, evaluation)
CONTACT_FORCE = 0.5
#: m: a tip this far above the hole top, out of contact, is in free space
FREE_SPACE_HEIGHT = 0.002
# shapes, defined in degrees (the reward's credit is computed in degrees) and given in radians
#: deg: the stiff star shape: home, and the scripted stiff policies' shape
STAR_SHAPE_DEG = 60.0
#: deg: the scripted compliant policies' shape, near the singular delta = 0
COMPLIANT_TARGET_DEG = 3.0
#: deg: a shape at or above it counts as stiff (the evaluation's shape switches)
STIFF_SHAPE_DEG = 40.0
#: deg: at or below it, compliant; the positioning reward's credit is zero here
COMPLIANT_SHAPE_DEG = 20.0
#: rad: ``STAR_SHAPE_DEG``
STAR_SHAPE = math.radians(STAR_SHAPE_DEG)
#: rad: ``COMPLIANT_TARGET_DEG``
COMPLIANT_TARGET = math.radians(COMPLIANT_TARGET_DEG)
#: rad: ``STIFF_SHAPE_DEG``
STIFF_SHAPE = math.radians(STIFF_SHAPE_DEG)
#: rad: ``COMPLIANT_SHAPE_DEG``
COMPLIANT_SHAPE = math.radians(COMPLIANT_SHAPE_DEG)

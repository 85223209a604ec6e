"""Argument checks shared by the whole package: errors name the parameter and the allowed range."""

from __future__ import annotations

import math

__all__ = ["check_finite", "check_range"]


def check_range(name: str, value: float, low: float, high: float, *, low_open: bool = False) -> float:
    """Return ``value`` as float, or raise ``ValueError`` naming ``name`` and the allowed range (a bool or a
    string is no number here, even where ``float`` would take it)."""
    left = "(" if low_open else "["
    if isinstance(value, bool | str | bytes):
        raise ValueError(f"{name} must be a number in {left}{low:g}, {high:g}], got {value!r}")
    value = float(value)
    bad_low = value <= low if low_open else value < low
    if not math.isfinite(value) or bad_low or value > high:
        raise ValueError(f"{name} must be in {left}{low:g}, {high:g}], got {value!r}")
    return value


def check_finite(name: str, value: object) -> None:
    """Raise ``ValueError`` naming ``name`` when an array-like holds NaN or inf."""
    import numpy as np

    arr = np.asarray(value, dtype=float)
    # a short array (a control loop's 3- and 6-vectors) is checked faster in floats than by two NumPy calls
    finite = all(map(math.isfinite, arr.ravel().tolist())) if arr.size <= 16 else bool(np.isfinite(arr).all())
    if not finite:
        raise ValueError(f"{name} must be finite, got {value!r}")

"""The helpers every task's settings use: fields that carry their doc (:func:`setting`, from which the env
docstrings' sections are made), sections built from mappings, validated pairs and vectors."""

from __future__ import annotations

from dataclasses import MISSING, field, fields
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from ..core.checks import check_range

__all__ = [
    "check_weights",
    "from_mapping",
    "pair",
    "rst_text",
    "scenario_vector",
    "setting",
    "setting_lines",
    "values_in_range",
]

T = TypeVar("T")


def setting(default: Any, doc: str) -> Any:
    """A task setting's dataclass field: its default and what it is, with its unit, written once (the env's
    docstring lists it from here, :func:`setting_lines`)."""
    return field(default=default, metadata={"doc": doc})


def rst_text(text: str) -> str:
    """``text`` as reStructuredText prose: a bar (``|x|``) is itself, not a substitution."""
    return text.replace("|", "\\|")


def setting_lines(cls: type) -> list[str]:
    """A bullet per field of the settings dataclass ``cls``: its name, its default and its doc."""
    lines = []
    for f in fields(cls):
        default = "" if f.default is MISSING else f" = {f.default!r}"
        lines.append(f"- ``{f.name}``{default}: {rst_text(f.metadata.get('doc', ''))}")
    return lines


def check_weights(settings: Any, high: float = 1e6) -> None:
    """Every field of the settings dataclass ``settings`` a number in [0, ``high``] (a reward's weights and
    targets; an error names the field and the range)."""
    for f in fields(settings):
        check_range(f.name, getattr(settings, f.name), 0.0, high)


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
    """``ValueError`` naming ``name`` unless ``value`` is a (min, max) pair with low <= min <= max <= high."""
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

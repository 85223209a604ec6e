"""Load environment settings from the YAML files in ``configs/``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["env_overrides", "load_env_config", "load_mapping", "parse_value"]

_TOP = {"env_id", "env_kwargs"}
_COMMON = {
    "control_mode",
    "shape_action",
    "fixed_shape",
    "start_shapes",
    "randomisation",
    "reward_weights",
    "render_mode",
    "render_width",
    "render_height",
}
#: the env kwargs a config file may set, per task (the values are validated by the env's constructor)
_KWARGS = {
    "PPS-Insert-v0": _COMMON | {"clearance", "damage_force"},
    "PPS-Track-v0": _COMMON | {"success_error"},
    "PPS-Flush-v0": _COMMON | {"damage_force"},
}
#: env kwargs that are not a task's conditions: the rendering, the shape action (a trained policy acts
#: as it was trained) and the start shapes (a training device; every evaluation starts as the task does)
_NOT_CONDITIONS = {"render_mode", "render_width", "render_height", "shape_action", "start_shapes"}
#: keys that ``env_overrides`` accepts: the env kwargs that change a task's conditions (the physics too);
#: a key the task does not take is reported when the env is built
_OVERRIDABLE = (set().union(*_KWARGS.values()) - _NOT_CONDITIONS) | {"sim_config"}
_SECTIONS = {"randomisation", "reward_weights", "sim_config"}


def load_mapping(path: str | Path, allowed: set[str], required: tuple[str, ...] = ()) -> dict[str, Any]:
    """A YAML file's top-level mapping; a non-mapping, unknown keys or missing ``required`` keys raise
    ``ValueError`` naming them."""
    import yaml

    data = yaml.safe_load(Path(path).read_text())
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping with keys from {sorted(allowed)}")
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ValueError(f"{path}: unknown keys {unknown}; allowed: {sorted(allowed)}")
    missing = [key for key in required if key not in data]
    if missing:
        raise ValueError(f"{path}: missing keys {missing}")
    return data


def load_env_config(path: str | Path) -> tuple[str, dict[str, Any]]:
    """Return ``(env_id, kwargs)`` from a YAML file; unknown keys raise ``ValueError`` naming them.

    The values themselves are validated by the environment's constructor.
    """
    data = load_mapping(path, _TOP)
    env_id = str(data.get("env_id", "PPS-Insert-v0"))
    if env_id not in _KWARGS:
        raise ValueError(f"{path}: env_id must be one of {sorted(_KWARGS)}, got {env_id!r}")
    kwargs = data.get("env_kwargs") or {}
    bad = sorted(set(kwargs) - _KWARGS[env_id])
    if bad:
        raise ValueError(f"{path}: unknown env_kwargs {bad} for {env_id}; allowed: {sorted(_KWARGS[env_id])}")
    return env_id, dict(kwargs)


def _numbers(value: Any) -> Any:
    """Strings that Python reads as floats become floats (YAML 1.1 leaves ``3e-4`` a string), recursively."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    if isinstance(value, list):
        return [_numbers(v) for v in value]
    if isinstance(value, dict):
        return {k: _numbers(v) for k, v in value.items()}
    return value


def parse_value(raw: str) -> Any:
    """A command-line value parsed as YAML, with exponent notation (``3e-4``) read as a number."""
    import yaml

    return _numbers(yaml.safe_load(raw))


def env_overrides(items: list[str]) -> dict[str, Any]:
    """Env kwargs from ``KEY=VALUE`` items (values parsed as YAML), e.g. ``clearance=3e-4`` or
    ``randomisation.friction=[0.4,0.6]``: a dotted key sets one field of a section (``randomisation``,
    ``reward_weights``, ``sim_config``), the rest keeping their defaults.

    Unknown keys raise ``ValueError`` naming the allowed ones; the values are validated by the
    environment's constructor (build one to check them).
    """
    kwargs: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not key:
            raise ValueError(f"env setting {item!r} must look like KEY=VALUE or SECTION.FIELD=VALUE")
        top, dot, field = key.partition(".")
        if top not in _OVERRIDABLE:
            raise ValueError(f"env setting {item!r}: unknown key {top!r}; allowed: {sorted(_OVERRIDABLE)}")
        if dot and top not in _SECTIONS:
            raise ValueError(f"env setting {item!r}: {top!r} has no fields; sections: {sorted(_SECTIONS)}")
        value = parse_value(raw)
        if dot:
            section = kwargs.setdefault(top, {})
            if not isinstance(section, dict):
                raise ValueError(f"env setting {item!r}: {top!r} was already set as a whole")
            section[field] = value
        else:
            kwargs[top] = value
    return kwargs

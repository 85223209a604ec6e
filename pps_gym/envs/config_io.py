"""Load environment settings from the YAML files in ``configs/``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .. import task_ids
from .registry import env_class

__all__ = ["config_kwargs", "env_overrides", "load_env_config", "load_mapping", "overridable_kwargs", "parse_value"]

_TOP = {"env_id", "env_kwargs"}
#: the sections of env kwargs whose fields ``env_overrides`` sets one by one
_SECTIONS = {"design", "randomisation", "reward_weights", "sim_config"}


def config_kwargs(env_id: str) -> tuple[str, ...]:
    """The env kwargs a config file may set for ``env_id``: every argument of its env (the design as a mapping
    of its fields); their values are validated by the env's constructor."""
    return env_class(env_id).kwarg_names()


def overridable_kwargs() -> tuple[str, ...]:
    """The keys ``env_overrides`` accepts: the arguments that set a registered task's conditions
    (:meth:`~pps_gym.envs.PPSTaskEnv.condition_kwargs`); a key the task does not take is reported
    when its env is built."""
    return tuple(dict.fromkeys(k for env_id in task_ids() for k in env_class(env_id).condition_kwargs()))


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
    data = load_mapping(path, _TOP, required=("env_id",))
    env_id = str(data["env_id"])
    if env_id not in task_ids():
        raise ValueError(f"{path}: env_id must be one of {sorted(task_ids())}, got {env_id!r}")
    kwargs = data.get("env_kwargs") or {}
    allowed = config_kwargs(env_id)
    bad = sorted(set(kwargs) - set(allowed))
    if bad:
        raise ValueError(f"{path}: unknown env_kwargs {bad} for {env_id}; allowed: {sorted(allowed)}")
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
    ``randomisation.friction=[0.4,0.6]``: a dotted key sets one field of a section (``design``, ``randomisation``,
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
        allowed = overridable_kwargs()
        if top not in allowed:
            raise ValueError(f"env setting {item!r}: unknown key {top!r}; allowed: {sorted(allowed)}")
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

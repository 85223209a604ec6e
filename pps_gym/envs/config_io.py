"""Load environment settings from the YAML files in ``configs/``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["load_env_config"]

_TOP = {"env_id", "env_kwargs"}
_KWARGS = {
    "clearance",
    "control_mode",
    "fixed_shape",
    "damage_force",
    "randomisation",
    "reward_weights",
    "render_mode",
    "render_width",
    "render_height",
}


def load_env_config(path: str | Path) -> tuple[str, dict[str, Any]]:
    """Return ``(env_id, kwargs)`` from a YAML file; unknown keys raise ``ValueError`` naming them.

    The values themselves are validated by the environment's constructor.
    """
    import yaml

    data = yaml.safe_load(Path(path).read_text())
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping with keys {sorted(_TOP)}")
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise ValueError(f"{path}: unknown keys {unknown}; allowed: {sorted(_TOP)}")
    kwargs = data.get("env_kwargs") or {}
    bad = sorted(set(kwargs) - _KWARGS)
    if bad:
        raise ValueError(f"{path}: unknown env_kwargs {bad}; allowed: {sorted(_KWARGS)}")
    return str(data.get("env_id", "PPS-Insert-v0")), dict(kwargs)

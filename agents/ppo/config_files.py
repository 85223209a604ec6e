"""Training config files: YAML keyed by the env id they train (rl-zoo3's layout), beside an optional
``base: <file>`` whose section they change (merged key by key), and a section's ``stages`` that make it a
staged recipe (:mod:`pps_agents.ppo.recipe`)."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from pps_gym import task_ids

__all__ = ["BASE_KEY", "STAGES_KEY", "config_env_id", "config_section", "merge_config"]

#: a training config's optional top-level key: the config file it changes (a path relative to its own folder)
BASE_KEY = "base"
#: a training config section's key that makes it a staged recipe: a list of stages run in order
STAGES_KEY = "stages"


def config_env_id(path: str | Path) -> str:
    """The env id a YAML training config is keyed by (its one top-level key besides ``base``, a registered id)."""
    data = yaml.safe_load(Path(path).read_text())
    keys = sorted(set(data) - {BASE_KEY}) if isinstance(data, dict) else []
    if len(keys) != 1 or keys[0] not in task_ids():
        raise ValueError(f"{path}: expected one top-level key, a registered env id ({sorted(task_ids())}), got {keys}")
    return keys[0]


def merge_config(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` applied: a mapping in both is merged key by key, anything else (a list, a
    value, a null) replaces what ``base`` has."""
    out = copy.deepcopy(base)
    for name, value in changes.items():
        if isinstance(value, dict) and isinstance(out.get(name), dict):
            out[name] = merge_config(out[name], value)
        else:
            out[name] = copy.deepcopy(value)
    return out


def _base_path(path: Path, base: Any) -> Path:
    if not isinstance(base, str) or not base:
        raise ValueError(
            f"{path}: {BASE_KEY} must be the path of a config file (relative to {path.parent}), got {base!r}"
        )
    if not (path.parent / base).is_file():
        raise ValueError(f"{path}: {BASE_KEY} {base!r} is not a file ({path.parent / base})")
    return path.parent / base


def config_section(path: Path, env_id: str, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    """The unvalidated section ``env_id`` of the config file ``path``, merged over its ``base``'s."""
    if path.resolve() in seen:
        raise ValueError(f"{path}: its base configs form a cycle: {' -> '.join(map(str, (*seen, path.resolve())))}")
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or env_id not in data:
        raise ValueError(f"{path}: expected a mapping with the env id {env_id!r} as its top-level key")
    unknown = sorted(set(data) - {env_id, BASE_KEY})
    if unknown:
        raise ValueError(f"{path}: unknown top-level keys {unknown}; only {env_id!r} and {BASE_KEY!r} are allowed")
    section = data[env_id]
    if not isinstance(section, dict):
        raise ValueError(f"{path}: {env_id} must be a mapping of config keys, got {section!r}")
    if BASE_KEY not in data:
        return copy.deepcopy(section)
    base = config_section(_base_path(path, data[BASE_KEY]), env_id, (*seen, path.resolve()))
    return merge_config(base, section)

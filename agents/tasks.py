"""What the agents need to know of each task id: its scripted policies, the metrics an evaluation reports
and the keys training logs. One entry per id of ``pps_gym.ENVIRONMENTS``."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["INSERT_ID", "TASKS", "Metric", "TaskSpec", "task"]

INSERT_ID = "PPS-Insert-v0"


@dataclass(frozen=True)
class Metric:
    """An episode metric: the final info's ``key`` times ``scale``, shown as ``label``."""

    key: str
    label: str
    scale: float = 1.0


@dataclass(frozen=True)
class TaskSpec:
    """A task id's scripted policies (name -> factory ``(kind, env) -> policy``), the episode metrics of
    its evaluation table and the info keys that training's ``Monitor`` logs."""

    env_id: str
    scripted: Callable[[str, Any], Any]
    policies: tuple[str, ...]
    metrics: tuple[Metric, ...]
    monitor_keys: tuple[str, ...]
    default_config: str  # file in configs/


def _insert(kind: str, env: Any) -> Any:
    from .baselines import ScriptedPolicy

    return ScriptedPolicy(kind, env)


def _track(kind: str, env: Any) -> Any:
    from .track_baselines import TrackScriptedPolicy

    return TrackScriptedPolicy(kind, env)


def _flush(kind: str, env: Any) -> Any:
    from .flush_baselines import FlushScriptedPolicy

    return FlushScriptedPolicy(kind, env)


TASKS: dict[str, TaskSpec] = {
    INSERT_ID: TaskSpec(
        INSERT_ID,
        _insert,
        ("stiff", "compliant", "switch"),
        (
            Metric("peak_contact_force", "peak contact force (N)"),
            Metric("positioning_error", "positioning error (mm)", 1e3),
        ),
        ("is_success", "peak_contact_force"),
        "ppo_insert.yaml",
    ),
    "PPS-Track-v0": TaskSpec(
        "PPS-Track-v0",
        _track,
        ("stiff", "compliant"),
        (
            Metric("rms_tracking_error", "RMS tool pose error (mm)", 1e3),
            Metric("max_tracking_error", "max tool pose error (mm)", 1e3),
        ),
        ("is_success", "rms_tracking_error"),
        "ppo_track.yaml",
    ),
    "PPS-Flush-v0": TaskSpec(
        "PPS-Flush-v0",
        _flush,
        ("stiff", "compliant", "switch", "stiff_active"),
        (
            Metric("peak_contact_force", "peak contact force (N)"),
            Metric("rms_force_error", "RMS normal-force error (N)"),
            Metric("alignment_error", "final misalignment (deg)", 57.29577951308232),
        ),
        ("is_success", "peak_contact_force", "rms_force_error"),
        "ppo_flush.yaml",
    ),
}


def task(env_id: str) -> TaskSpec:
    """The :class:`TaskSpec` of ``env_id``; an unknown id raises ``ValueError`` naming the known ones."""
    if env_id not in TASKS:
        raise ValueError(f"env id must be one of {sorted(TASKS)}, got {env_id!r}")
    return TASKS[env_id]

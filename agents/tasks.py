"""What the agents need to know of each task id: its scripted policies, the metrics an evaluation reports
and the keys training logs. One entry per id of ``pps_gym.ENVIRONMENTS``."""

from __future__ import annotations

import importlib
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
    """A task id's scripted policies, the episode metrics of its evaluation table and the info keys that
    training's ``Monitor`` logs.

    ``scripted_policy`` names the scripted policy class as ``"module:Class"`` (a
    :class:`~agents.scripted.ScriptedBase`); it is imported on first use, so that reading a spec needs no
    simulator, and its ``kinds`` are the task's scripted policy names (one source for them).
    """

    env_id: str
    scripted_policy: str
    metrics: tuple[Metric, ...]
    monitor_keys: tuple[str, ...]
    default_config: str  # file in configs/

    def _scripted_class(self) -> Any:
        module, name = self.scripted_policy.split(":")
        return getattr(importlib.import_module(module, __package__), name)

    @property
    def policies(self) -> tuple[str, ...]:
        """The names of the task's scripted policies."""
        return tuple(self._scripted_class().kinds)

    def scripted(self, kind: str, env: Any) -> Any:
        """The scripted policy ``kind`` on ``env``."""
        return self._scripted_class()(kind, env)


TASKS: dict[str, TaskSpec] = {
    INSERT_ID: TaskSpec(
        INSERT_ID,
        ".baselines:ScriptedPolicy",
        (
            Metric("peak_contact_force", "peak contact force (N)"),
            Metric("positioning_error", "positioning error (mm)", 1e3),
        ),
        ("is_success", "peak_contact_force"),
        "ppo_insert.yaml",
    ),
    "PPS-Track-v0": TaskSpec(
        "PPS-Track-v0",
        ".track_baselines:TrackScriptedPolicy",
        (
            Metric("rms_tracking_error", "RMS tool pose error (mm)", 1e3),
            Metric("max_tracking_error", "max tool pose error (mm)", 1e3),
        ),
        ("is_success", "rms_tracking_error"),
        "ppo_track.yaml",
    ),
    "PPS-Flush-v0": TaskSpec(
        "PPS-Flush-v0",
        ".flush_baselines:FlushScriptedPolicy",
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

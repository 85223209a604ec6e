"""What the agents know of each task id: its scripted policies (the class itself), its default training
config and the info keys training logs; the episode metrics come from the task (``Task.episode_metrics``).

The shipped tasks are registered here; a task of one's own registers its spec with :func:`register`
next to :func:`pps_gym.register_task`.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from pps_gym import task_ids
from pps_gym.envs import EpisodeMetric, PPSTaskEnv, env_class
from pps_gym.envs.thresholds import CONTACT_FORCE

from .resources import package_path
from .scripted import FlushScriptedPolicy, InsertScriptedPolicy, ScriptedBase, TrackScriptedPolicy

__all__ = [
    "EVALUATED_INFO_KEYS",
    "TASKS",
    "ContactReport",
    "TaskSpec",
    "has_touched",
    "register",
    "shape_by_phase",
    "task",
    "task_of",
]


#: the info keys an evaluation reads of every task's steps (:data:`pps_gym.envs.core.ROBOT_INFO_KEYS` has the last two)
EVALUATED_INFO_KEYS = ("is_success", "delta", "physics_ok")


@dataclass(frozen=True)
class ContactReport:
    """An evaluation of a contact task also reports the contact phase: how each episode ended (success, a
    physics fault, damage, stuck after touching, no contact), the mean and peak contact force, the time to
    success (``time_label``, the ``time_to_success`` column), the mean shape in free space and in contact,
    and the shape switches, with a plot of force and shape over time.

    What the task must provide for it (checked when the task is registered, :meth:`check`): the info keys
    :data:`INFO_KEYS` besides those of every task, and an env argument ``damage_force`` (N) kept as the
    env's attribute of that name, above which a contact force ends an episode as damage."""

    time_label: str = "time to success (s)"
    #: the info keys a contact task's every step carries for the report: the contact force after the step
    #: and the largest so far (N)
    INFO_KEYS: ClassVar[tuple[str, ...]] = ("contact_force", "peak_contact_force")
    #: the env argument (and attribute) that sets the damage limit, N
    DAMAGE_ARGUMENT: ClassVar[str] = "damage_force"

    def check(self, env_id: str, env: type[PPSTaskEnv]) -> None:
        """``ValueError`` naming what ``env`` (the env class of ``env_id``) lacks for the report."""
        if self.DAMAGE_ARGUMENT not in env.kwarg_names():
            raise ValueError(
                f"{env_id} is registered with a ContactReport, so {env.__name__} must take the argument "
                f"{self.DAMAGE_ARGUMENT!r} (N, the contact force that ends an episode as damage) and keep it "
                f"as self.{self.DAMAGE_ARGUMENT}"
            )


def has_touched(info: dict[str, Any]) -> bool:
    """Whether a contact task's episode has touched the fixture by this step's ``info``: its peak contact
    force so far (``peak_contact_force``, N; 0 when the task reports none) is ``CONTACT_FORCE`` or more."""
    return float(info.get("peak_contact_force", 0.0)) >= CONTACT_FORCE


def shape_by_phase(deltas: np.ndarray, touched: np.ndarray) -> tuple[float, float]:
    """An episode's mean shape delta (deg) before its first contact and from it on, from its per-step
    deltas (rad) and :func:`has_touched` flags; NaN for a phase with no steps."""
    free, contact = deltas[~touched], deltas[touched]
    return (
        float(np.degrees(free.mean())) if free.size else float("nan"),
        float(np.degrees(contact.mean())) if contact.size else float("nan"),
    )


@dataclass(frozen=True)
class TaskSpec:
    """A task id's scripted policy class (a :class:`~pps_agents.scripted.ScriptedBase`, whose ``kinds`` are
    the task's scripted policy names), its default training config (a path, or None without one) and, for
    a contact task, its :class:`ContactReport`."""

    env_id: str
    scripted_policy: type[ScriptedBase]
    default_config: str | None = None
    contact_report: ContactReport | None = None

    def check(self) -> None:
        """``ValueError`` naming what the task's env lacks for an evaluation: an info key of
        :data:`EVALUATED_INFO_KEYS`, an episode metric's key, or what its :class:`ContactReport` needs."""
        env = env_class(self.env_id)
        report = self.contact_report
        wanted = [*EVALUATED_INFO_KEYS, *(m.key for m in self.metrics), *(report.INFO_KEYS if report else ())]
        missing = [key for key in dict.fromkeys(wanted) if key not in env.task_class.info_keys]
        if missing:
            raise ValueError(
                f"{self.env_id}: {env.task_class.__name__}.info_keys lacks {missing}, which an evaluation reads "
                "of every step's info (is_success, delta and physics_ok: every task; the episode metrics' keys; "
                f"{', '.join(ContactReport.INFO_KEYS)}: a task with a ContactReport)"
            )
        if report is not None:
            report.check(self.env_id, env)

    @property
    def policies(self) -> tuple[str, ...]:
        """The names of the task's scripted policies."""
        return tuple(self.scripted_policy.kinds)

    @property
    def metrics(self) -> tuple[EpisodeMetric, ...]:
        """The episode metrics an evaluation of the task reports (its ``Task.episode_metrics``)."""
        return env_class(self.env_id).task_class.episode_metrics

    @property
    def monitor_keys(self) -> tuple[str, ...]:
        """The info keys training's ``Monitor`` logs per episode: success and the episode metrics."""
        return ("is_success", *(m.key for m in self.metrics))


#: the tasks by env id: the shipped ones, then those registered with :func:`register`
TASKS: dict[str, TaskSpec] = {
    "PPS-Insert-v0": TaskSpec(
        "PPS-Insert-v0",
        InsertScriptedPolicy,
        str(package_path("configs", "ppo_insert.yaml")),
        ContactReport("time to insertion (s)"),
    ),
    "PPS-Track-v0": TaskSpec("PPS-Track-v0", TrackScriptedPolicy, str(package_path("configs", "ppo_track.yaml"))),
    "PPS-Flush-v0": TaskSpec("PPS-Flush-v0", FlushScriptedPolicy, str(package_path("configs", "ppo_flush.yaml"))),
}


def register(spec: TaskSpec) -> None:
    """Make the agents know ``spec``'s task (its env id registered with :func:`pps_gym.register_task`), once
    :meth:`TaskSpec.check` finds what an evaluation of it needs."""
    if spec.env_id not in task_ids():
        raise ValueError(f"register the env first (pps_gym.register_task): {spec.env_id!r} is not registered")
    spec.check()
    TASKS[spec.env_id] = spec


def task(env_id: str) -> TaskSpec:
    """The :class:`TaskSpec` of ``env_id``; ``module:ID`` imports ``module`` first (which registers the task),
    as ``gymnasium.make`` does; an unknown id raises ``ValueError`` naming the known ones."""
    module, sep, name = env_id.rpartition(":")
    if sep:
        importlib.import_module(module)
        env_id = name
    if env_id not in TASKS:
        raise ValueError(
            f"env id must be one of {sorted(TASKS)}, got {env_id!r}; a task of one's own is named MODULE:ID, "
            "where importing MODULE registers the task's env (pps_gym.register_task) and its policies "
            "(pps_agents.tasks.register), e.g. my_press_policies:PPS-Press-v0"
        )
    return TASKS[env_id]


def task_of(env: Any) -> TaskSpec:
    """The :class:`TaskSpec` of the task env ``env`` (wrapped or not); ``ValueError`` for an env of no known task."""
    base = env.unwrapped
    for spec in TASKS.values():
        if type(base) is env_class(spec.env_id):
            return spec
    raise ValueError(f"{type(base).__name__} is the env of no registered task: {sorted(TASKS)}")

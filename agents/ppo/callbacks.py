"""stable-baselines3 callbacks of ``pps-train``: evaluation on held-out seeds with contact forces, the
curriculum and the critic's warm-up."""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Callable
from dataclasses import astuple, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback, EvalCallback

from pps_gym.envs.robot import SHAPE_ACTION

from ..tasks import has_touched, shape_by_phase
from .config import Curriculum

__all__ = [
    "EVAL_LOG_COLUMNS",
    "CriticWarmup",
    "Curriculum",
    "CurriculumCallback",
    "EvalRecord",
    "TaskEvalCallback",
    "shape_action_std",
]


@dataclass(frozen=True)
class EvalRecord:
    """One evaluation during training: env steps, mean episode reward, success rate, mean peak contact
    force (N) of the evaluation episodes, the wall time the evaluation took (s), the episodes' mean shape
    delta (deg) before the first contact and from it on (each episode's mean, averaged over the episodes that
    have such steps; NaN when none has), which shows when a policy learns to switch its shape, and the
    policy's exploration noise on the shape action (the standard deviation of its Gaussian, in action units;
    NaN for a policy without a state-independent one), which shows whether it still tries other shapes."""

    timesteps: int
    mean_reward: float
    success_rate: float
    mean_peak_contact_force: float
    eval_seconds: float
    mean_delta_free: float = float("nan")
    mean_delta_contact: float = float("nan")
    shape_action_std: float = float("nan")


#: Columns of a run's ``eval_log.csv``: the fields of :class:`EvalRecord`.
EVAL_LOG_COLUMNS = tuple(EvalRecord.__dataclass_fields__)


class _EpisodeShapes:
    """Each evaluation episode's mean shape delta (deg) before its first contact and from it on
    (:func:`~pps_agents.tasks.shape_by_phase`), from the steps' infos (``delta``, ``peak_contact_force``)."""

    def __init__(self) -> None:
        self._steps: dict[int, list[tuple[float, bool]]] = {}
        self.free: list[float] = []
        self.contact: list[float] = []

    def add(self, env_index: int, info: dict[str, Any], done: bool) -> None:
        if "delta" in info:
            self._steps.setdefault(env_index, []).append((float(info["delta"]), has_touched(info)))
        if done and (steps := self._steps.pop(env_index, [])):
            deltas, touched = np.array([d for d, _ in steps]), np.array([t for _, t in steps], dtype=bool)
            for mean, means in zip(shape_by_phase(deltas, touched), (self.free, self.contact), strict=True):
                if not math.isnan(mean):
                    means.append(mean)

    def means(self) -> tuple[float, float]:
        """The mean over the finished episodes of each one's mean delta in free space and in contact, deg."""
        free = float(np.mean(self.free)) if self.free else float("nan")
        contact = float(np.mean(self.contact)) if self.contact else float("nan")
        return free, contact


def shape_action_std(policy: Any) -> float:
    """The standard deviation of ``policy``'s Gaussian on the shape action (``SHAPE_ACTION``), from its
    ``log_std`` parameter; NaN when it has none (a state-dependent or a deterministic policy)."""
    log_std = getattr(policy, "log_std", None)
    if log_std is None or log_std.numel() <= SHAPE_ACTION:
        return float("nan")
    return float(log_std.detach()[SHAPE_ACTION].exp())


class TaskEvalCallback(EvalCallback):
    """``EvalCallback`` that also records each evaluation episode's peak contact force (NaN for a task that
    reports none), appends a row
    to ``log_csv`` per evaluation, hands the :class:`EvalRecord` to ``on_evaluation`` (e.g. a sweep's
    report to Ray Tune) and keeps the total wall time spent evaluating (``eval_seconds``)."""

    def __init__(
        self, *args: Any, log_csv: Path, on_evaluation: Callable[[EvalRecord], None] | None = None, **kwargs: Any
    ) -> None:
        super().__init__(*args, **kwargs)
        self.log_csv = Path(log_csv)
        self.on_evaluation = on_evaluation
        self.eval_seconds = 0.0
        self._forces: list[float] = []
        self._shapes = _EpisodeShapes()

    def _on_training_start(self) -> None:
        super()._on_training_start()
        if self.log_csv.exists():
            self._continue_log()

    def _continue_log(self) -> None:
        """A resumed run's log keeps the evaluations up to its checkpoint (those after it are done again) and
        takes the current columns; a column that a log written by an older version lacks is NaN."""
        with open(self.log_csv, newline="") as fh:
            rows = [row for row in csv.DictReader(fh) if int(row["timesteps"]) <= self.num_timesteps]
        with open(self.log_csv, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(EVAL_LOG_COLUMNS)
            writer.writerows([row.get(column) or "nan" for column in EVAL_LOG_COLUMNS] for row in rows)

    def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
        super()._log_success_callback(locals_, globals_)
        info = locals_["info"]
        self._shapes.add(locals_["i"], info, bool(locals_["done"]))
        if locals_["done"]:
            self._forces.append(float(info.get("peak_contact_force", np.nan)))

    def _on_step(self) -> bool:
        evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
        if not evaluating:
            return super()._on_step()
        self._forces = []
        self._shapes = _EpisodeShapes()
        t0 = time.perf_counter()
        keep_going = super()._on_step()
        seconds = time.perf_counter() - t0
        self.eval_seconds += seconds
        success = float(np.mean(self._is_success_buffer)) if self._is_success_buffer else float("nan")
        force = float(np.mean(self._forces)) if self._forces else float("nan")
        self.logger.record("eval/mean_peak_contact_force", force)
        free, contact = self._shapes.means()
        record = EvalRecord(
            self.num_timesteps,
            float(self.last_mean_reward),
            success,
            force,
            round(seconds, 3),
            free,
            contact,
            shape_action_std(self.model.policy),
        )
        new = not self.log_csv.exists()
        with open(self.log_csv, "a", newline="") as fh:
            writer = csv.writer(fh)
            if new:
                writer.writerow(EVAL_LOG_COLUMNS)
            writer.writerow(astuple(record))
        if self.on_evaluation is not None:
            self.on_evaluation(record)
        return keep_going


class CurriculumCallback(BaseCallback):
    """Sets ``difficulty`` on every training env (``env_method("set_difficulty", d)``) and raises it by the
    :class:`Curriculum`; each change is appended to ``log_csv`` (timesteps, difficulty), from which a
    resumed run takes its stage."""

    def __init__(self, curriculum: Curriculum, log_csv: Path) -> None:
        super().__init__()
        self.curriculum = curriculum
        self.log_csv = Path(log_csv)
        self.difficulty = curriculum.start
        self._outcomes: list[bool] = []

    def _on_training_start(self) -> None:
        if self.log_csv.exists():  # a resumed run goes on from its last stage
            rows = self.log_csv.read_text().split()
            if len(rows) > 1:
                self.difficulty = float(rows[-1].split(",")[1])
        self._set(self.difficulty, log=not self.log_csv.exists())

    def _set(self, difficulty: float, log: bool = True) -> None:
        self.difficulty = min(1.0, round(difficulty, 9))  # ten steps of 0.1 reach 1.0 exactly
        self.training_env.env_method("set_difficulty", self.difficulty)
        self.logger.record("curriculum/difficulty", self.difficulty)
        if log:
            new = not self.log_csv.exists()
            with open(self.log_csv, "a", newline="") as fh:
                if new:
                    fh.write("timesteps,difficulty\n")
                fh.write(f"{self.num_timesteps},{self.difficulty:.4f}\n")

    def _on_step(self) -> bool:
        for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
            if done:
                self._outcomes.append(bool(info.get("is_success", False)))
        c = self.curriculum
        if len(self._outcomes) >= c.window and self.difficulty < 1.0:
            rate = float(np.mean(self._outcomes[-c.window :]))
            if rate >= c.success_threshold:
                self._set(self.difficulty + c.step)
                self._outcomes.clear()
        return True


class CriticWarmup(BaseCallback):
    """In the PPO updates before the run's ``steps``-th env step only the critic learns: the actor's parameters
    (its network, action layer and log-std) are frozen (``requires_grad`` off, so PPO's Adam leaves them), as
    residual RL burns in the critic before the policy moves (Johannink et al., 2019). PPO's first updates
    otherwise follow the advantages of an untrained value function away from a good initial policy."""

    def __init__(self, steps: int) -> None:
        super().__init__()
        self.steps = steps

    def _actor(self) -> list[Any]:
        policy: Any = self.model.policy
        return [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters(), policy.log_std]

    def _freeze(self, frozen: bool) -> None:
        for p in self._actor():
            p.requires_grad_(not frozen)
        self.logger.record("train/actor_frozen", float(frozen))

    def _on_training_start(self) -> None:
        self.frozen = self.num_timesteps < self.steps
        self._freeze(self.frozen)

    def _on_rollout_end(self) -> None:  # before the update of this rollout
        if self.frozen and self.num_timesteps >= self.steps:
            self.frozen = False
            self._freeze(False)

    def _on_step(self) -> bool:
        return True

"""stable-baselines3 callbacks of ``pps-train``: evaluation on held-out seeds with contact forces."""

from __future__ import annotations

import csv
import time
from collections.abc import Callable
from dataclasses import astuple, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import EvalCallback

__all__ = ["EVAL_LOG_COLUMNS", "EvalRecord", "InsertEvalCallback"]


@dataclass(frozen=True)
class EvalRecord:
    """One evaluation during training: env steps, mean episode reward, success rate, mean peak contact
    force (N) of the evaluation episodes, and the wall time the evaluation took (s)."""

    timesteps: int
    mean_reward: float
    success_rate: float
    mean_peak_contact_force: float
    eval_seconds: float


#: Columns of a run's ``eval_log.csv``: the fields of :class:`EvalRecord`.
EVAL_LOG_COLUMNS = tuple(EvalRecord.__dataclass_fields__)


class InsertEvalCallback(EvalCallback):
    """``EvalCallback`` that also records each evaluation episode's peak contact force, appends a row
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

    def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
        super()._log_success_callback(locals_, globals_)
        if locals_["done"]:
            self._forces.append(float(locals_["info"].get("peak_contact_force", np.nan)))

    def _on_step(self) -> bool:
        evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
        if not evaluating:
            return super()._on_step()
        self._forces = []
        t0 = time.perf_counter()
        keep_going = super()._on_step()
        seconds = time.perf_counter() - t0
        self.eval_seconds += seconds
        success = float(np.mean(self._is_success_buffer)) if self._is_success_buffer else float("nan")
        force = float(np.mean(self._forces)) if self._forces else float("nan")
        self.logger.record("eval/mean_peak_contact_force", force)
        record = EvalRecord(self.num_timesteps, float(self.last_mean_reward), success, force, round(seconds, 3))
        new = not self.log_csv.exists()
        with open(self.log_csv, "a", newline="") as fh:
            writer = csv.writer(fh)
            if new:
                writer.writerow(EVAL_LOG_COLUMNS)
            writer.writerow(astuple(record))
        if self.on_evaluation is not None:
            self.on_evaluation(record)
        return keep_going

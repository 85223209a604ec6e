"""A staged run's records: ``recipe.yaml`` (its stages' resolved configs, folders, env steps and wall times,
and its seed), the recipe's ``eval_log.csv`` merged from its stages', and the last stage's policy published
to the run folder."""

from __future__ import annotations

import csv
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from ..runs import CONFIG, EVAL_LOG, INIT_RECORD, MODEL, RECIPE_RECORD, VECNORMALIZE, read_run_config, write_run_config
from .callbacks import EVAL_LOG_COLUMNS

__all__ = ["StageClock", "publish", "read_recipe_record", "write_recipe_eval_log", "write_recipe_record"]


def read_recipe_record(run: Path) -> dict[str, Any]:
    """The ``recipe.yaml`` of the staged run in ``run``."""
    return yaml.safe_load((run / RECIPE_RECORD).read_text())


def write_recipe_record(run: Path, record: dict[str, Any]) -> None:
    """Write ``record`` as the ``recipe.yaml`` of the staged run in ``run``."""
    (run / RECIPE_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


def write_recipe_eval_log(run: Path) -> Path:
    """Write the staged run's ``eval_log.csv``: every stage's evaluations in order, their ``timesteps`` counted
    from the recipe's start (a stage's own plus the env steps of the stages before it, from ``recipe.yaml``),
    with the stage's name in a last column ``stage``; returns its path."""
    record = read_recipe_record(run)
    rows, offset = [], 0
    for entry in record["stages"]:
        log = run / entry["folder"] / EVAL_LOG
        if log.exists():
            with open(log, newline="") as fh:
                for row in csv.DictReader(fh):
                    row["timesteps"] = str(int(float(row["timesteps"])) + offset)
                    rows.append({**row, "stage": entry["name"]})
        offset = int(entry.get("env_steps") or offset)
    with open(run / EVAL_LOG, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=[*EVAL_LOG_COLUMNS, "stage"], restval="nan", extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    return run / EVAL_LOG


def publish(run: Path, last: Path, before: Path | None) -> None:
    """Copy the last stage's policy and records to the run folder, which then names the recipe's policy
    (pps-eval, ``make ship``), with the whole recipe's evaluations (:func:`write_recipe_eval_log`); its
    ``init_from.yaml`` names the stage ``before`` it relative to the run folder (the stage's own records hold
    the path of the machine it started on, which a resumed run may not be)."""
    for name in (MODEL, VECNORMALIZE):
        if (last / name).exists():
            shutil.copyfile(last / name, run / name)
    write_recipe_eval_log(run)
    env_id, config, seed = read_run_config(last / CONFIG)
    source = None if before is None else str(before.relative_to(run))
    if source is not None:  # a one-stage recipe's init_from is the policy its config names, kept as it is
        config["init_from"] = source
    write_run_config(run, env_id, config, int(seed or 0))
    if (last / INIT_RECORD).exists():
        record = yaml.safe_load((last / INIT_RECORD).read_text())
        record["init_from"] = source or record["init_from"]
        (run / INIT_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


class StageClock:
    """A stage's wall time in its ``recipe.yaml`` entry (``seconds``, over every resume), also written at each
    of its evaluations, so that a trial killed from outside (as a stopped sweep's is) keeps the time up to its
    last evaluation, which is also where its checkpoints are."""

    def __init__(
        self, run: Path, record: dict[str, Any], entry: dict[str, Any], on_evaluation: Callable[[Any], None] | None
    ) -> None:
        self.run, self.record, self.entry, self.on_evaluation = run, record, entry, on_evaluation
        self.before, self.t0 = float(entry.get("seconds", 0.0)), time.perf_counter()

    def stop(self) -> None:
        self.entry["seconds"] = round(self.before + time.perf_counter() - self.t0, 1)
        write_recipe_record(self.run, self.record)

    def evaluated(self, evaluation: Any) -> None:
        self.stop()
        if self.on_evaluation is not None:
            self.on_evaluation(evaluation)

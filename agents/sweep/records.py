"""A sweep's records: what of each finished trial is kept when its run folders are not (a few small files), so
that a sweep can span machines and sessions (``pps-sweep SWEEP --out DIR --records KEPT``).

Before the sweep the kept records go back into ``DIR``, where a trial whose final evaluation is there reports
it and trains nothing; after it, every finished trial's records and the sweep's summary are copied to ``KEPT``
(a folder one commits)."""

from __future__ import annotations

import shutil
from pathlib import Path

from ..runs import (
    CONFIG,
    CURRICULUM_LOG,
    EVAL_LOG,
    FINAL_EVAL,
    INIT_RECORD,
    PRETRAIN_RECORD,
    RECIPE_RECORD,
    TRIAL_RECORD,
)

__all__ = ["SWEEP_FILES", "TRIAL_FILES", "restore_records", "save_records"]

#: what a trial's record holds: its label and seed, final evaluation, training evaluations, curriculum, config
#: and the provenance of its policy (a recipe's stages, the policy it was fine-tuned from, its demonstrations)
TRIAL_FILES = (TRIAL_RECORD, FINAL_EVAL, EVAL_LOG, CURRICULUM_LOG, RECIPE_RECORD, CONFIG, INIT_RECORD, PRETRAIN_RECORD)
#: what the sweep's record holds besides its trials: the scripted policies' evaluation and the summary
SWEEP_FILES = ("scripted_eval.csv", "summary.md", "summary.csv", "trials.csv", "curves.csv", "learning_curves.png")


def _copy(names: tuple[str, ...], source: Path, dest: Path, overwrite: bool) -> int:
    copied = 0
    for name in names:
        if (source / name).exists() and (overwrite or not (dest / name).exists()):
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source / name, dest / name)
            copied += 1
    return copied


def restore_records(kept: Path, out: Path) -> list[str]:
    """Copy the kept trials' records into the sweep folder ``out`` (never over a file there); returns the
    trials restored. The scripted evaluation comes back too, so that it is not run again."""
    restored = []
    for trial in sorted((kept / "runs").glob(f"*/{FINAL_EVAL}")):
        if _copy(TRIAL_FILES, trial.parent, out / "runs" / trial.parent.name, overwrite=False):
            restored.append(trial.parent.name)
    _copy(("scripted_eval.csv",), kept, out, overwrite=False)
    return restored


def save_records(out: Path, kept: Path) -> list[str]:
    """Copy every finished trial's records and the sweep's summary from ``out`` to ``kept``; returns the trials."""
    saved = []
    for trial in sorted((out / "runs").glob(f"*/{FINAL_EVAL}")):
        _copy(TRIAL_FILES, trial.parent, kept / "runs" / trial.parent.name, overwrite=True)
        saved.append(trial.parent.name)
    _copy(SWEEP_FILES, out, kept, overwrite=True)
    return saved

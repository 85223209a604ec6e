"""A sweep's records: what of each trial is kept when its run folders are not, so that a sweep can span
machines and sessions (``pps-sweep SWEEP --out DIR --records KEPT``).

A finished trial keeps a few small files (:data:`TRIAL_FILES`). An unfinished one keeps its records and the one
policy it goes on from (its newest checkpoint, or the last finished stage's policy), in ``KEPT/unfinished``,
until it finishes: a trial longer than a sitting then loses at most the steps since that checkpoint.

Before the sweep the kept records go back into ``DIR``, where a trial whose final evaluation is there reports
it and trains nothing and an unfinished one resumes; after it, every trial's records and the sweep's summary
are copied to ``KEPT`` (a folder one commits)."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml

from ..runs import (
    CONFIG,
    CURRICULUM_LOG,
    EVAL_LOG,
    FINAL_EVAL,
    INIT_RECORD,
    MODEL,
    PRETRAIN_RECORD,
    RECIPE_RECORD,
    TRIAL_RECORD,
    VECNORMALIZE,
    checkpoints,
)

__all__ = ["SWEEP_FILES", "TRIAL_FILES", "UNFINISHED", "restore_records", "resume_policy", "save_records"]

#: what a trial's record holds: its label and seed, final evaluation, training evaluations, curriculum, config
#: and the provenance of its policy (a recipe's stages, the policy it was fine-tuned from, its demonstrations)
TRIAL_FILES = (TRIAL_RECORD, FINAL_EVAL, EVAL_LOG, CURRICULUM_LOG, RECIPE_RECORD, CONFIG, INIT_RECORD, PRETRAIN_RECORD)
#: what the sweep's record holds besides its trials: the scripted policies' evaluation and the summary
SWEEP_FILES = ("scripted_eval.csv", "summary.md", "summary.csv", "trials.csv", "curves.csv", "learning_curves.png")
#: the folder of the kept records that holds the unfinished trials' resume points
UNFINISHED = "unfinished"
#: what of a stage's folder an unfinished staged trial keeps besides the policy it goes on from
STAGE_FILES = (CONFIG, EVAL_LOG, CURRICULUM_LOG, PRETRAIN_RECORD, INIT_RECORD)


def _copy(names: tuple[str, ...], source: Path, dest: Path, overwrite: bool) -> int:
    copied = 0
    for name in names:
        if (source / name).exists() and (overwrite or not (dest / name).exists()):
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source / name, dest / name)
            copied += 1
    return copied


def _stages(run: Path) -> list[tuple[Path, bool]]:
    """A staged run's stage folders and whether each finished, from its ``recipe.yaml``."""
    record = yaml.safe_load((run / RECIPE_RECORD).read_text())
    return [(run / s["folder"], bool(s.get("finished"))) for s in record["stages"]]


def _newest_checkpoint(run: Path) -> list[Path]:
    found = checkpoints(run)
    if not found:
        return []
    model, stats = found[max(found)]
    return [model] if stats is None else [model, stats]


def resume_policy(run: Path) -> list[Path]:
    """The files of the policy an unfinished run folder goes on from: the newest checkpoint (and its
    normalisation stats) of the run or of a staged run's unfinished stage, or, when that stage has no checkpoint
    yet, the last finished stage's policy, which the stage starts from; none for a run that starts afresh."""
    if not (run / RECIPE_RECORD).exists():
        return _newest_checkpoint(run)
    previous: Path | None = None
    for folder, finished in _stages(run):
        if not finished:
            if checkpoints(folder) or previous is None:
                return _newest_checkpoint(folder)
            return [p for p in (previous / MODEL, previous / VECNORMALIZE) if p.exists()]
        previous = folder
    return []  # every stage finished: the run publishes its policy without training


def _save_unfinished(run: Path, dest: Path) -> None:
    """An unfinished trial's resume point: its records, the records of its finished stages and of the stage it
    goes on in (when that has a checkpoint), and the policy it goes on from."""
    shutil.rmtree(dest, ignore_errors=True)
    _copy(TRIAL_FILES, run, dest, overwrite=True)
    if (run / RECIPE_RECORD).exists():
        for folder, finished in _stages(run):
            if finished or checkpoints(folder):
                _copy(STAGE_FILES, folder, dest / folder.relative_to(run), overwrite=True)
    for path in resume_policy(run):
        target = dest / path.relative_to(run)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, target)


def restore_records(kept: Path, out: Path) -> list[str]:
    """Copy the kept trials' records into the sweep folder ``out`` (never over a file there); returns the
    trials restored. The scripted evaluation comes back too, so that it is not run again. An unfinished
    trial's resume point comes back only where ``out`` has no folder of that trial (a run there is this
    machine's own, newer or not)."""
    restored = []
    for trial in sorted((kept / "runs").glob(f"*/{FINAL_EVAL}")):
        if _copy(TRIAL_FILES, trial.parent, out / "runs" / trial.parent.name, overwrite=False):
            restored.append(trial.parent.name)
    for point in sorted(p for p in (kept / UNFINISHED).glob("*") if p.is_dir()):
        if not (out / "runs" / point.name).exists():
            shutil.copytree(point, out / "runs" / point.name)
            restored.append(point.name)
    _copy(("scripted_eval.csv",), kept, out, overwrite=False)
    return restored


def save_records(out: Path, kept: Path) -> list[str]:
    """Copy every finished trial's records and the sweep's summary from ``out`` to ``kept``, and every
    unfinished trial's resume point (a finished trial's is removed); returns the trials saved."""
    saved = []
    for run in sorted(p for p in (out / "runs").glob("*") if p.is_dir()):
        if (run / FINAL_EVAL).exists():
            _copy(TRIAL_FILES, run, kept / "runs" / run.name, overwrite=True)
            shutil.rmtree(kept / UNFINISHED / run.name, ignore_errors=True)
        elif (run / TRIAL_RECORD).exists():
            _save_unfinished(run, kept / UNFINISHED / run.name)
        else:
            continue
        saved.append(run.name)
    if (kept / UNFINISHED).exists() and not any((kept / UNFINISHED).iterdir()):
        (kept / UNFINISHED).rmdir()
    _copy(SWEEP_FILES, out, kept, overwrite=True)
    return saved

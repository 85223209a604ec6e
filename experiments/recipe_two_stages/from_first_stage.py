"""Start a run of a shorter recipe from the first stage of a run of the shipped recipe.

The candidates' first stages are the shipped recipe's config, and a stage with the same config and training seed
trains bit for bit the same policy (checked: `make train` against the sweep's trial of the same seed), so the first
stage is copied instead of trained again; ``pps-train --resume DEST`` then trains the rest:

    python experiments/recipe_two_stages/from_first_stage.py SOURCE_RUN DEST_RUN
    python experiments/recipe_two_stages/from_first_stage.py SOURCE_RUN DEST_RUN \\
        --recipe experiments/recipe_two_stages/ppo_insert_recipe_short_first_stage.yaml --checkpoint 500000
    pps-train --resume DEST_RUN

With ``--checkpoint N`` (PPO steps) a candidate whose first stage is shorter starts from the first stage's
checkpoint at N steps: the first stage keeps only that checkpoint and the training evaluations up to it, and
``pps-train --resume`` ends it there when the candidate's budget is reached (it trains on to the budget otherwise).
Only a first stage whose learning rate and clip range are constants and which has no curriculum is cut: nothing in
its training then depends on its budget, so the checkpoint holds the policy a run with the shorter budget reaches
at the same update.
"""

from __future__ import annotations

import argparse
import csv
import shutil
from pathlib import Path
from typing import Any

import yaml
from pps_agents.ppo.recipe import load_recipe, recipe_of_run
from pps_agents.runs import (
    CHECKPOINTS,
    EVAL_LOG,
    PRETRAIN_RECORD,
    RECIPE_RECORD,
    checkpoints,
    stage_folder,
    write_run_config,
)

RECIPE = Path(__file__).with_name("ppo_insert_recipe_two_stages.yaml")
#: how a run is executed, not what it trains: a sweep's trial sets them for its CPUs, and its policy is bit for bit
#: the one of `make train` with the same seed
EXECUTION = {"torch_threads", "vec_env_kwargs"}
#: the first stage's hyperparameters that would make its training depend on its budget if they were schedules
SCHEDULED = ("learning_rate", "clip_range")


def _budget_free(config: dict[str, Any]) -> bool:
    """No schedule or curriculum: a stage trains the same updates whatever its ``n_timesteps``."""
    hp = config.get("hyperparameters") or {}
    return config.get("curriculum") is None and all(isinstance(hp.get(k, 0.0), int | float) for k in SCHEDULED)


def _first_stage_entry(source: Path) -> dict[str, Any]:
    record = yaml.safe_load((source / RECIPE_RECORD).read_text())
    return record["stages"][0]


def _copy_up_to(folder: Path, dest: Path, steps: int) -> None:
    """The stage ``folder`` into ``dest`` as it was at its checkpoint of ``steps`` PPO steps."""
    found = checkpoints(folder)
    if steps not in found:
        raise ValueError(f"checkpoint must be one of {folder / CHECKPOINTS}'s steps {sorted(found)}, got {steps}")
    dest.mkdir(parents=True)
    shutil.copyfile(folder / PRETRAIN_RECORD, dest / PRETRAIN_RECORD)  # its demonstration steps count in the budget
    (dest / CHECKPOINTS).mkdir()
    for path in found[steps]:
        if path is not None:
            shutil.copyfile(path, dest / CHECKPOINTS / path.name)
    if (folder / EVAL_LOG).exists():
        with (folder / EVAL_LOG).open(newline="") as f:
            rows = list(csv.reader(f))
        kept = [rows[0]] + [row for row in rows[1:] if int(row[0]) <= steps]
        with (dest / EVAL_LOG).open("w", newline="") as f:
            csv.writer(f).writerows(kept)


def seed_run(source: Path, dest: Path, recipe_file: Path = RECIPE, checkpoint: int | None = None) -> None:
    """Copy ``source``'s first stage into ``dest`` with a ``recipe.yaml`` of the recipe ``recipe_file``: the
    finished stage, or (``checkpoint``, PPO steps) the stage at that checkpoint, unfinished."""
    recipe = load_recipe(recipe_file)
    shipped, seed = recipe_of_run(source)
    mine, theirs = recipe.stages[0].config.as_dict(), shipped.stages[0].config.as_dict()
    free = EXECUTION | ({"n_timesteps"} if checkpoint is not None else set())
    differing = sorted(k for k in mine if k not in free and mine[k] != theirs.get(k))
    if differing:
        raise ValueError(f"{source}'s first stage has another {', '.join(differing)} than {recipe_file.name}'s")
    first = _first_stage_entry(source)
    if dest.exists():
        raise ValueError(f"{dest} exists already")
    if checkpoint is None:
        if not first.get("finished"):
            raise ValueError(f"{source}'s first stage has not finished")
        shutil.copytree(source / first["folder"], dest / first["folder"], ignore=shutil.ignore_patterns(CHECKPOINTS))
        entry = {**first, "config": mine}
    else:
        if not _budget_free(mine):
            raise ValueError(f"{recipe_file.name}'s first stage has a schedule or a curriculum: it cannot be cut")
        _copy_up_to(source / first["folder"], dest / first["folder"], checkpoint)
        write_run_config(dest / first["folder"], recipe.env_id, mine, seed)  # the candidate's budget, not theirs
        entry = {"name": first["name"], "folder": first["folder"], "config": mine}  # its time is not measured
    stages = [entry] + [
        {"name": s.name, "folder": str(stage_folder(Path(), i, s.name)), "config": s.config.as_dict()}
        for i, s in enumerate(recipe.stages[1:], 2)
    ]
    (dest / RECIPE_RECORD).write_text(yaml.safe_dump({"env_id": recipe.env_id, "seed": seed, "stages": stages}))
    again, again_seed = recipe_of_run(dest)
    if again.difference(recipe) is not None or again_seed != seed:
        raise ValueError(f"{dest}: {again.difference(recipe)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path, help="a run of configs/ppo_insert_recipe.yaml")
    parser.add_argument("dest", type=Path, help="the new run of the candidate recipe")
    parser.add_argument("--recipe", type=Path, default=RECIPE, help=f"the candidate recipe (default {RECIPE.name})")
    parser.add_argument("--checkpoint", type=int, help="start from the first stage's checkpoint at these PPO steps")
    args = parser.parse_args()
    seed_run(args.source, args.dest, args.recipe, args.checkpoint)
    print(f"{args.dest}: first stage from {args.source}; continue with pps-train --resume {args.dest}")


if __name__ == "__main__":
    main()

"""Start a run of the two-stage recipe from the finished first stage of a run of the shipped recipe.

Both recipes' first stages are the same config, and a stage with the same config and training seed trains bit
for bit the same policy (checked: `make train` against the sweep's trial of the same seed), so the first stage is
copied instead of trained again; ``pps-train --resume DEST`` then trains the second stage:

    python experiments/recipe_two_stages/from_first_stage.py SOURCE_RUN DEST_RUN
    pps-train --resume DEST_RUN
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import yaml
from pps_agents.ppo.config import load_recipe
from pps_agents.ppo.train import recipe_of_run, stage_folder
from pps_agents.runs import RECIPE_RECORD

RECIPE = Path(__file__).with_name("ppo_insert_recipe_two_stages.yaml")
#: how a run is executed, not what it trains: a sweep's trial sets them for its CPUs, and its policy is bit for bit
#: the one of `make train` with the same seed
EXECUTION = {"torch_threads", "vec_env_kwargs"}


def seed_run(source: Path, dest: Path) -> None:
    """Copy ``source``'s finished first stage into ``dest`` with a ``recipe.yaml`` of the two-stage recipe."""
    recipe = load_recipe(RECIPE)
    shipped, seed = recipe_of_run(source)
    mine, theirs = recipe.stages[0].config.as_dict(), shipped.stages[0].config.as_dict()
    differing = sorted(k for k in mine if k not in EXECUTION and mine[k] != theirs.get(k))
    if differing:
        raise ValueError(f"{source}'s first stage has another {', '.join(differing)} than {RECIPE.name}'s")
    record = yaml.safe_load((source / RECIPE_RECORD).read_text())
    first = record["stages"][0]
    if not first.get("finished"):
        raise ValueError(f"{source}'s first stage has not finished")
    if dest.exists():
        raise ValueError(f"{dest} exists already")
    stages = [{**first, "config": mine}] + [
        {"name": s.name, "folder": str(stage_folder(Path(), i, s.name)), "config": s.config.as_dict()}
        for i, s in enumerate(recipe.stages[1:], 2)
    ]
    shutil.copytree(source / first["folder"], dest / first["folder"], ignore=shutil.ignore_patterns("checkpoints"))
    record = {"env_id": recipe.env_id, "seed": seed, "stages": stages}
    (dest / RECIPE_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))
    again, again_seed = recipe_of_run(dest)
    if again.difference(recipe) is not None or again_seed != seed:
        raise ValueError(f"{dest}: {again.difference(recipe)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path, help="a run of configs/ppo_insert_recipe.yaml")
    parser.add_argument("dest", type=Path, help="the new run of the two-stage recipe")
    args = parser.parse_args()
    seed_run(args.source, args.dest)
    print(f"{args.dest}: first stage from {args.source}; continue with pps-train --resume {args.dest}")


if __name__ == "__main__":
    main()

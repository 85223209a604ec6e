"""``pps-train`` (or ``python -m pps_agents.ppo.cli``): train a config or a staged recipe, keyed by its env id
(``configs/ppo_insert.yaml``: PPS-Insert-v0, ``ppo_track.yaml``, ``ppo_flush.yaml``; default: the shipped
policy's recipe). ``--set key.sub=value`` changes any key (:func:`pps_agents.ppo.config.apply_overrides`);
``--resume RUN_DIR`` continues from the newest checkpoint; Ctrl-C saves before exiting."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..runs import write_run_config
from .config import SHIPPED_RECIPE, VEC_ENVS
from .recipe import load_recipe, recipe_of_run, schedule_notes, train_recipe

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-train``."""
    parser = argparse.ArgumentParser(prog="pps-train", description="PPO on a PPS task (the config's env id)")
    parser.add_argument(
        "--config", type=Path, default=SHIPPED_RECIPE, help="rl-zoo3 style YAML (default: the shipped policy's recipe)"
    )
    parser.add_argument("--run-dir", type=Path, help="output folder (default runs/ppo_<task>_<time>_s<seed>)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-timesteps", type=int)
    parser.add_argument(
        "--max-timesteps",
        type=int,
        metavar="N",
        help="train every stage (of a staged recipe too) for at most N env steps: a short trial of a recipe",
    )
    parser.add_argument("--n-envs", type=int)
    parser.add_argument("--vec-env", choices=list(VEC_ENVS))
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config key")
    parser.add_argument("--resume", type=Path, metavar="RUN_DIR", help="continue a run from its last checkpoint")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        if args.resume:
            recipe, seed = recipe_of_run(args.resume)
            run = args.resume
        else:
            recipe, seed = load_recipe(args.config), args.seed
            name = recipe.env_id.split("-")[1].lower()
            run = args.run_dir or Path("runs") / f"ppo_{name}_{time.strftime('%Y%m%d-%H%M%S')}_s{seed}"
        overrides = list(args.set)
        for key, value in (("n_timesteps", args.n_timesteps), ("n_envs", args.n_envs), ("vec_env", args.vec_env)):
            if value is not None:
                overrides.append(f"{key}={value}")
        recipe = recipe.with_overrides(overrides)
        if args.max_timesteps is not None:
            recipe = recipe.capped(args.max_timesteps)
    except (ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    if args.resume and not recipe.staged:
        write_run_config(run, recipe.env_id, recipe.stages[0].config.as_dict(), seed)
    for note in schedule_notes(recipe):
        print(note)
    t0 = time.perf_counter()
    try:
        path = train_recipe(recipe, run, seed, resume=bool(args.resume), progress_bar=not args.no_progress)
    except ValueError as exc:
        parser.error(str(exc))
    print(f"saved {path} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Staged recipes: what one ``pps-train`` call trains, and the runner that trains it.

A :class:`Recipe` is a single training config (run in the run folder itself) or the stages of a staged recipe
(a config section with ``stages``, each stage ``{name, <keys it changes>}`` merged over the config of the stage
before it), run in order by :func:`train_recipe`, each fine-tuning the policy of the one before, each in its own
folder (:func:`pps_agents.runs.stage_folder`), recorded in the run's ``recipe.yaml``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..runs import (
    CONFIG,
    EVAL_LOG,
    MODEL,
    RECIPE_RECORD,
    checkpoints,
    read_run_config,
    source_env_steps,
    stage_folder,
)
from .config import (
    STAGES_KEY,
    TrainConfig,
    apply_overrides,
    check_same_interface,
    config_env_id,
    config_section,
    merge_config,
)
from .recipe_record import StageClock, publish, read_recipe_record, write_recipe_record
from .train import learn, prepare

__all__ = [
    "FIRST_STAGE_ONLY",
    "STAGES_DOC",
    "continues",
    "Recipe",
    "Stage",
    "load_recipe",
    "recipe_of_run",
    "recipe_of_section",
    "schedule_notes",
    "train_recipe",
]

#: what the docs' config-key page says of a section's ``stages``
STAGES_DOC = (
    "a staged recipe: a list of stages, each ``{name, <keys it changes>}``, run in order by one pps-train call; each "
    "stage's keys are merged over the config of the stage before it, and each later stage starts from the policy "
    "of the one before (so ``pretrain`` and ``init_from`` belong to the first)"
)
#: what names a stage (its run folder is ``stages/<index>_<name>``)
STAGE_NAME = re.compile(r"[a-z][a-z0-9_]{0,39}")
#: config keys of the first stage only: every later stage starts from the policy of the stage before it
FIRST_STAGE_ONLY = ("pretrain", "init_from")


@dataclass(frozen=True)
class Stage:
    """One stage of a :class:`Recipe`: its name and its training config. A later stage's config has no
    ``init_from``: the recipe's runner (:func:`train_recipe`) starts it from the stage before."""

    name: str
    config: TrainConfig


@dataclass(frozen=True)
class Recipe:
    """What one ``pps-train`` call trains: a single config (``staged`` False: one stage, run in the run
    folder itself), or the ``stages`` of a staged recipe, run in order, each fine-tuning the policy of the
    one before, each in its own folder ``stages/<index>_<name>`` of the run."""

    env_id: str
    stages: tuple[Stage, ...]
    staged: bool

    def __post_init__(self) -> None:
        if not self.stages:
            raise ValueError("a recipe needs at least one stage")
        for before, after in zip(self.stages, self.stages[1:], strict=False):
            _check_stage_follows(before, after)

    @property
    def names(self) -> list[str]:
        """The stages' names, in order."""
        return [s.name for s in self.stages]

    @property
    def n_timesteps(self) -> int:
        """The env steps of every stage together (the first's demonstrations included)."""
        return sum(s.config.n_timesteps for s in self.stages)

    def stage(self, name: str) -> Stage:
        """The stage called ``name``."""
        for s in self.stages:
            if s.name == name:
                return s
        raise ValueError(f"stage must be one of {self.names}, got {name!r}")

    @classmethod
    def single(cls, cfg: TrainConfig) -> Recipe:
        """The recipe of one config, run in the run folder itself."""
        return cls(cfg.env_id, (Stage("train", cfg),), staged=False)

    def with_overrides(self, overrides: list[str]) -> Recipe:
        """The recipe with ``key.sub=value`` overrides (:func:`~pps_agents.ppo.config.apply_overrides`) applied
        to every stage, those of :data:`FIRST_STAGE_ONLY` to the first only; a staged recipe's ``n_timesteps`` is
        each stage's own and cannot be overridden."""
        if not self.staged:
            return Recipe.single(apply_overrides(self.stages[0].config, overrides))
        keys = [item.split("=", 1)[0].split(".")[0] for item in overrides]
        if "n_timesteps" in keys:
            raise ValueError(
                f"n_timesteps cannot be overridden in a staged recipe: each of its stages ({', '.join(self.names)}) "
                "has its own budget in the file"
            )
        first = [item for item, key in zip(overrides, keys, strict=True) if key in FIRST_STAGE_ONLY]
        every = [item for item, key in zip(overrides, keys, strict=True) if key not in FIRST_STAGE_ONLY]
        stages = [
            Stage(s.name, apply_overrides(s.config, every + (first if i == 0 else [])))
            for i, s in enumerate(self.stages)
        ]
        return Recipe(self.env_id, tuple(stages), staged=True)

    def capped(self, max_timesteps: int) -> Recipe:
        """The recipe with every stage's budget at most ``max_timesteps`` env steps (a short trial of it)."""
        if isinstance(max_timesteps, bool) or not isinstance(max_timesteps, int) or max_timesteps < 1:
            raise ValueError(f"max_timesteps must be an integer >= 1, got {max_timesteps!r}")
        stages = tuple(
            Stage(s.name, replace(s.config, n_timesteps=min(s.config.n_timesteps, max_timesteps))) for s in self.stages
        )
        return Recipe(self.env_id, stages, staged=self.staged)

    def as_dict(self) -> dict[str, Any]:
        """The recipe as resolved configs, stage by stage (what a staged run records)."""
        return {"stages": [{"name": s.name, "config": s.config.as_dict()} for s in self.stages]}

    def difference(self, other: Recipe) -> str | None:
        """The first difference between this recipe and ``other`` in words (a stage's name or a resolved
        config key, dotted, with both values), or None when they train the same."""
        if self.names != other.names:
            return f"the stages are {self.names} here, {other.names} there"
        for mine, theirs in zip(self.stages, other.stages, strict=True):
            here, there = _flatten(_as_trained(mine.config)), _flatten(_as_trained(theirs.config))
            for key in sorted(set(here) | set(there)):
                value, other_value = here.get(key, "unset"), there.get(key, "unset")
                if value != other_value:
                    return f"stage {mine.name!r} has {key}={value!r} here, {other_value!r} there"
        return None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], env_id: str) -> Recipe:
        """The staged recipe :meth:`as_dict` wrote."""
        stages = tuple(Stage(s["name"], TrainConfig.parse(s["config"], env_id)) for s in data["stages"])
        return cls(env_id, stages, staged=True)


def _as_trained(cfg: TrainConfig) -> dict[str, Any]:
    """``cfg.as_dict()`` with settings that train the same written the same: a ``schedule_min_timesteps`` that
    the budget reaches, or that has no ``lin_<x>`` hyperparameter to act on, is null."""
    out = cfg.as_dict()
    if not cfg.schedule_floored:
        out["schedule_min_timesteps"] = None
    return out


def _flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested mapping as dotted keys and their values."""
    flat: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, Mapping) and value:
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _check_stage_follows(before: Stage, after: Stage) -> None:
    """A stage's policy must act as the one it starts from does: the same residual and policy interface."""
    source = before.config
    residual = None if source.residual is None else source.residual.as_dict()
    check_same_interface(after.config, residual, source.env_kwargs, f"stage {after.name!r}", "the stage before it has")


def _stage_name(entry: Any, index: int, source: str | Path, seen: list[str]) -> str:
    name = entry.get("name") if isinstance(entry, dict) else None
    if not isinstance(name, str) or not STAGE_NAME.fullmatch(name):
        raise ValueError(
            f"{source}: stages[{index}] must be a mapping with a name of lower-case letters, digits and _ (at most "
            f"40, a letter first) and the config keys it changes, got {entry!r}"
        )
    if name in seen:
        raise ValueError(f"{source}: stage names must be distinct, {name!r} is there twice")
    return name


def recipe_of_section(section: dict[str, Any], env_id: str, source: str | Path) -> Recipe:
    """The staged recipe of a config section with ``stages``: each stage's keys merged over the config of the
    stage before it (the first's over the section's other keys)."""
    entries = section.get(STAGES_KEY)
    if not isinstance(entries, list) or not entries:
        raise ValueError(f"{source}: {STAGES_KEY} must be a non-empty list of stages, got {entries!r}")
    current = {k: v for k, v in section.items() if k != STAGES_KEY}
    stages: list[Stage] = []
    for index, entry in enumerate(entries):
        name = _stage_name(entry, index, source, [s.name for s in stages])
        changes = {k: v for k, v in entry.items() if k != "name"}
        if STAGES_KEY in changes:
            raise ValueError(f"{source}: stage {name!r} cannot have stages of its own")
        if index and set(changes) & set(FIRST_STAGE_ONLY):
            raise ValueError(
                f"{source}: stage {name!r} sets {sorted(set(changes) & set(FIRST_STAGE_ONLY))}: a later stage starts "
                f"from the policy of the stage before it, so {' and '.join(FIRST_STAGE_ONLY)} belong to the first stage"
            )
        current = merge_config(current, changes)
        if index:
            current = {**current, "pretrain": None, "init_from": None}
        stages.append(Stage(name, TrainConfig.parse(current, env_id, f"{source}, stage {name!r}")))
    return Recipe(env_id, tuple(stages), staged=True)


def load_recipe(path: str | Path, env_id: str | None = None) -> Recipe:
    """What ``pps-train --config path`` trains: the file's staged recipe, or its one config as a recipe of
    one stage (:meth:`Recipe.single`). Errors name the file, the stage and the key."""
    env_id = env_id or config_env_id(path)
    section = config_section(Path(path), env_id)
    if STAGES_KEY not in section:
        return Recipe.single(TrainConfig.parse(section, env_id, path))
    return recipe_of_section(section, env_id, path)


def _new_recipe_record(recipe: Recipe, run: Path, seed: int) -> dict[str, Any]:
    if (run / RECIPE_RECORD).exists():
        raise ValueError(
            f"{run} holds a staged run already: continue it with --resume {run}, or choose another --run-dir"
        )
    stages = [
        {"name": s.name, "folder": str(stage_folder(Path(), i, s.name)), "config": s.config.as_dict()}
        for i, s in enumerate(recipe.stages, 1)
    ]
    return {"env_id": recipe.env_id, "seed": seed, "stages": stages}


def continues(run: Path, staged: bool) -> bool:
    """Whether ``run`` holds a run to continue: a staged recipe's ``recipe.yaml``, or a single config's
    checkpoints. When it does not, the eval log of a run stopped before its first checkpoint is removed, so
    that a restart from nothing starts a fresh log."""
    resume = (run / RECIPE_RECORD).exists() if staged else bool(checkpoints(run))
    if not resume:
        (run / EVAL_LOG).unlink(missing_ok=True)
    return resume


def _train_stage(
    cfg: TrainConfig, folder: Path, seed: int, progress_bar: bool, on_evaluation: Callable[[Any], None] | None
) -> bool:
    """Train (or resume, from its newest checkpoint) one stage in ``folder``; True when it ran to its end."""
    prepared = prepare(cfg, folder, seed, resume=continues(folder, staged=False), on_evaluation=on_evaluation)
    learn(prepared, progress_bar)
    return not prepared.interrupted


def train_recipe(
    recipe: Recipe,
    run: Path,
    seed: int,
    resume: bool = False,
    progress_bar: bool = True,
    on_evaluation: Callable[[Any], None] | None = None,
) -> Path:
    """Train ``recipe`` into ``run`` with training seed ``seed`` (every stage's); returns the saved model.

    A single config trains in ``run`` itself (:func:`pps_agents.ppo.train.train`). A staged recipe trains each
    stage in :func:`pps_agents.runs.stage_folder`, each later one from the policy of the one before (its
    ``init_from``), records the stages, their env steps and wall times in ``recipe.yaml`` and copies the last
    stage's policy to ``run``.
    ``resume`` continues: finished stages are kept, the unfinished one resumes from its newest checkpoint.
    """
    if not recipe.staged:
        cfg = recipe.stages[0].config
        prepared = prepare(cfg, run, seed, resume=resume, on_evaluation=on_evaluation)
        return learn(prepared, progress_bar)
    run.mkdir(parents=True, exist_ok=True)
    record = read_recipe_record(run) if resume else _new_recipe_record(recipe, run, seed)
    write_recipe_record(run, record)
    previous: Path | None = None
    before: Path | None = None
    for entry, stage in zip(record["stages"], recipe.stages, strict=True):
        folder = run / entry["folder"]
        cfg = stage.config if previous is None else replace(stage.config, init_from=str(previous))
        if not entry.get("finished"):
            clock = StageClock(run, record, entry, on_evaluation)
            finished = _train_stage(cfg, folder, seed, progress_bar, clock.evaluated)
            clock.stop()
            entry["finished"] = finished
            entry["env_steps"] = source_env_steps(str(folder))
            write_recipe_record(run, record)
            if not finished:
                return folder / MODEL
        before, previous = previous, folder
    assert previous is not None
    publish(run, previous, before)
    return run / MODEL


def schedule_notes(recipe: Recipe) -> list[str]:
    """A line for each stage whose ``lin_<x>`` schedules fall over more env steps than its budget
    (``schedule_min_timesteps``): what the run trains of them."""
    notes = []
    for stage in recipe.stages:
        cfg = stage.config
        if cfg.schedule_floored and cfg.schedule_min_timesteps is not None:
            where = f"stage {stage.name}: " if recipe.staged else ""
            share = cfg.n_timesteps / cfg.schedule_min_timesteps
            verb = "falls" if len(cfg.scheduled) == 1 else "fall"
            notes.append(
                f"{where}{' and '.join(cfg.scheduled)} {verb} to 0 over {cfg.schedule_min_timesteps} env steps "
                f"(schedule_min_timesteps): this run of {cfg.n_timesteps} trains the first {100 * share:.0f} % of "
                "that schedule"
            )
    return notes


def recipe_of_run(run: Path) -> tuple[Recipe, int]:
    """The recipe and seed of a run folder, from its ``recipe.yaml`` (staged) or ``config.yaml``."""
    if (run / RECIPE_RECORD).exists():
        record = read_recipe_record(run)
        return Recipe.from_dict(record, record["env_id"]), int(record["seed"])
    env_id, saved, saved_seed = read_run_config(run / CONFIG)
    return Recipe.single(TrainConfig.parse(saved, env_id, run / CONFIG)), 0 if saved_seed is None else saved_seed

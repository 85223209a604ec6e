"""Saved runs: the one module that knows a run folder's layout, and the policy specs that name runs.

A pps-train run folder holds ``config.yaml`` (the resolved configuration, keyed by its env id, and the
seed), ``model.zip`` and ``vecnormalize.pkl`` (SB3's model and its ``VecNormalize`` statistics),
``checkpoints/ppo_<N>_steps.zip`` with ``ppo_vecnormalize_<N>_steps.pkl``, ``eval_log.csv``,
``curriculum.csv`` and the provenance records ``pretrain.yaml`` (the behaviour-cloning warm start) and
``init_from.yaml`` (the saved policy a fine-tune started from). An rl-zoo3 experiment folder holds
``<env id>.zip`` and ``<env id>/vecnormalize.pkl`` (and the zoo's ``config.yml``).

A policy spec (:class:`PolicySpec`, what pps-eval, ``init_from`` and the sweeps take) names a scripted
policy of the task, ``pretrained`` (the shipped policy, package data), a run folder, one of its
checkpoints (``RUN@STEPS``) or an rl-zoo3 folder; ``:stochastic`` after a trained policy samples its actions.
"""

from __future__ import annotations

import json
import re
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from pps_gym import task_ids
from pps_gym.envs import env_class

from .resources import package_path

__all__ = [
    "BEST",
    "CHECKPOINTS",
    "CHECKPOINT_PREFIX",
    "CHECKPOINT_SEPARATOR",
    "CONFIG",
    "CURRICULUM_LOG",
    "EVALUATIONS",
    "EVAL_LOG",
    "FINAL_EVAL",
    "INIT_RECORD",
    "MODEL",
    "PRETRAINED",
    "PRETRAIN_RECORD",
    "RECIPE_RECORD",
    "STAGES",
    "STOCHASTIC_SUFFIX",
    "TENSORBOARD",
    "TRIAL_RECORD",
    "VECNORMALIZE",
    "PolicySpec",
    "SavedRun",
    "checkpoints",
    "demo_steps",
    "find_run",
    "latest_checkpoint",
    "read_run_config",
    "robot_env_kwargs",
    "run_config",
    "source_env_steps",
    "source_steps",
    "stage_folder",
    "trained_env_kwargs",
    "trained_residual",
    "trained_with",
    "training_steps",
    "write_run_config",
]

#: the shipped policy, a pps-train run folder; spec "pretrained"
PRETRAINED = package_path("pretrained")
#: a run's resolved configuration, keyed by its env id, and its seed
CONFIG = "config.yaml"
#: the SB3 model
MODEL = "model.zip"
#: its ``VecNormalize`` statistics
VECNORMALIZE = "vecnormalize.pkl"
#: the training evaluations (``pps_agents.ppo.callbacks.EVAL_LOG_COLUMNS``)
EVAL_LOG = "eval_log.csv"
#: a curriculum's difficulty over the run
CURRICULUM_LOG = "curriculum.csv"
#: folder of the checkpoints
CHECKPOINTS = "checkpoints"
#: folder of the TensorBoard logs
TENSORBOARD = "tb"
#: folder of the best evaluated model (SB3's EvalCallback best_model_save_path)
BEST = "best"
#: folder of SB3's EvalCallback log (evaluations.npz)
EVALUATIONS = "eval"
#: in a sweep trial's run folder: the final evaluation on the held-out seeds
FINAL_EVAL = "final_eval.csv"
#: in a sweep trial's run folder: the trial's label and seed
TRIAL_RECORD = "trial.yaml"
#: what the warm start did (demo_steps, losses, ...)
PRETRAIN_RECORD = "pretrain.yaml"
#: in a run started from a saved policy: where its parameters came from
INIT_RECORD = "init_from.yaml"
#: in a staged recipe's run folder: its stages' resolved configs, env steps and wall times, and its seed
RECIPE_RECORD = "recipe.yaml"
#: folder of a staged recipe's stage runs, ``stages/<index>_<name>``
STAGES = "stages"
#: the name prefix of a run's checkpoints (SB3's CheckpointCallback): ``checkpoints/ppo_<N>_steps.zip`` and
#: ``ppo_vecnormalize_<N>_steps.pkl``
CHECKPOINT_PREFIX = "ppo"
CHECKPOINT_NAME = re.compile(rf"{CHECKPOINT_PREFIX}_(\d+)_steps\.zip")
#: after a trained-policy spec: act by sampling the policy's action distribution (as PPO does in training;
#: rl-zoo3's ``enjoy --stochastic``) instead of with its mean (SB3's ``deterministic=True``, the default)
STOCHASTIC_SUFFIX = ":stochastic"
#: between a pps-train run folder and a checkpoint's env steps: ``runs/x@300000`` (rl-zoo3's --load-checkpoint)
CHECKPOINT_SEPARATOR = "@"
#: rl-zoo3 names a residual run's env wrapper so in its ``env_wrapper`` hyperparameter (experiments
#: exported before the package had sub-packages name it by its old module)
RESIDUAL_WRAPPER = "pps_agents.ppo.residual.ResidualWrapper"
LEGACY_RESIDUAL_WRAPPER = "pps_agents.residual.ResidualWrapper"


@dataclass(frozen=True)
class PolicySpec:
    """A policy named on the command line, parsed once: ``name`` (a scripted policy's name, ``pretrained``
    or a folder), ``steps`` (a checkpoint's env steps, ``RUN@STEPS``; None: the run's final model) and
    ``stochastic`` (``:stochastic``: sample the actions). ``text`` is the spec as given."""

    text: str
    name: str
    steps: int | None = None
    stochastic: bool = False

    @classmethod
    def parse(cls, text: str) -> PolicySpec:
        """The spec ``text``; a malformed checkpoint suffix raises ``ValueError`` naming it."""
        if not isinstance(text, str) or not text:
            raise ValueError(f"a policy must be a non-empty name or path, got {text!r}")
        name, stochastic = text, text.endswith(STOCHASTIC_SUFFIX)
        if stochastic:
            name = name[: -len(STOCHASTIC_SUFFIX)]
        steps = None
        if CHECKPOINT_SEPARATOR in name and not Path(name).exists():
            name, _, raw = name.rpartition(CHECKPOINT_SEPARATOR)
            if not raw.isdigit():
                raise ValueError(f"policy {text!r}: STEPS in RUN{CHECKPOINT_SEPARATOR}STEPS must be an integer")
            steps = int(raw)
        return cls(text, name, steps, stochastic)

    @property
    def label(self) -> str:
        """How tables name the policy: a scripted name as it is, a folder by its last part."""
        return Path(self.text).name


@dataclass(frozen=True)
class SavedRun:
    """The files of a saved PPO policy: the SB3 model and, if it was trained normalised, its
    ``VecNormalize`` statistics. ``folder`` is the run folder (pps-train) or experiment folder (rl-zoo3,
    ``zoo_env_id`` then names its env id)."""

    folder: Path
    model: Path
    vecnormalize: Path | None
    zoo_env_id: str | None = None


def find_run(spec: str | PolicySpec) -> SavedRun:
    """The saved run a trained-policy spec names: ``pretrained``, a pps-train run (or ``RUN@STEPS``, one of
    its checkpoints, evaluated with the run's ``config.yaml``) or an rl-zoo3 folder; anything else raises
    ``ValueError`` saying what a spec may name."""
    spec = spec if isinstance(spec, PolicySpec) else PolicySpec.parse(spec)
    folder = PRETRAINED if spec.name == "pretrained" else Path(spec.name)
    if spec.steps is not None:
        found = checkpoints(folder)
        if spec.steps not in found:
            raise ValueError(
                f"policy {spec.text!r}: STEPS in RUN{CHECKPOINT_SEPARATOR}STEPS must be one of the checkpoints in "
                f"{folder / CHECKPOINTS}: {sorted(found) or 'none'}"
            )
        model, stats = found[spec.steps]
        return SavedRun(folder, model, stats)
    if (folder / MODEL).exists():
        stats = folder / VECNORMALIZE
        return SavedRun(folder, folder / MODEL, stats if stats.exists() else None)
    for env_id in task_ids():
        if (folder / f"{env_id}.zip").exists():
            stats = folder / env_id / VECNORMALIZE
            return SavedRun(folder, folder / f"{env_id}.zip", stats if stats.exists() else None, env_id)
    raise ValueError(
        f"policy {spec.text!r} is neither a scripted policy of the task, nor 'pretrained', nor a run folder with "
        f"{MODEL} (pps-train) or <env id>.zip (rl-zoo3)"
    )


def stage_folder(run: Path, index: int, name: str) -> Path:
    """The run folder of a staged recipe's stage ``index`` (from 1) called ``name``."""
    return run / STAGES / f"{index}_{name}"


def checkpoints(run: Path) -> dict[int, tuple[Path, Path | None]]:
    """A run's checkpoints by env steps: ``checkpoints/ppo_<N>_steps.zip`` and its normalisation stats (or None)."""
    found: dict[int, tuple[Path, Path | None]] = {}
    for p in (run / CHECKPOINTS).glob(f"{CHECKPOINT_PREFIX}_*_steps.zip"):
        if m := CHECKPOINT_NAME.fullmatch(p.name):
            stats = run / CHECKPOINTS / f"{CHECKPOINT_PREFIX}_vecnormalize_{m.group(1)}_steps.pkl"
            found[int(m.group(1))] = (p, stats if stats.exists() else None)
    return found


def latest_checkpoint(run: Path) -> tuple[Path, Path | None]:
    """Newest ``checkpoints/ppo_<N>_steps.zip`` of a run and its normalisation stats."""
    found = checkpoints(run)
    if not found:
        raise FileNotFoundError(f"no checkpoint in {run / CHECKPOINTS} to resume from")
    return found[max(found)]


def _env_id_key(data: Any, path: str | Path) -> str:
    """The one top-level key of a loaded training config besides ``seed``: a registered env id."""
    keys = sorted(set(data) - {"seed"}) if isinstance(data, dict) else []
    if len(keys) != 1 or keys[0] not in task_ids():
        raise ValueError(f"{path}: expected one top-level key, a registered env id ({sorted(task_ids())}), got {keys}")
    return keys[0]


def read_run_config(path: str | Path) -> tuple[str, dict[str, Any], int | None]:
    """A run's saved ``config.yaml`` (pps-train writes it): its env id, that config and the seed (None
    when not recorded)."""
    data = yaml.safe_load(Path(path).read_text())
    env_id = _env_id_key(data, path)
    seed = data.get("seed")
    return env_id, data[env_id], None if seed is None else int(seed)


def write_run_config(run: Path, env_id: str, config: dict[str, Any], seed: int) -> None:
    """Save a run's resolved ``config`` for ``env_id`` and its ``seed`` as the run's ``config.yaml``."""
    (run / CONFIG).write_text(yaml.safe_dump({env_id: config, "seed": seed}, sort_keys=False))


def run_config(run: SavedRun) -> tuple[str, dict[str, Any]] | None:
    """(env id, config) a pps-train run saved (its ``config.yaml``); None for an rl-zoo3 folder and without one."""
    saved = run.folder / CONFIG
    if run.zoo_env_id is not None or not saved.exists():
        return None
    env_id, config, _ = read_run_config(saved)
    return env_id, config


def trained_env_kwargs(spec: str | PolicySpec) -> dict[str, Any]:
    """The env kwargs of the policy interface and of the robot (``POLICY_INTERFACE`` and ``ROBOT`` of the run's
    env) a trained-policy spec was trained with (from its pps-train ``config.yaml``; {} for an rl-zoo3 folder
    or what is no run): an evaluation builds its env with them, so that, for example, a policy trained in
    pose control acts in pose control, and one trained on another design acts on that design."""
    try:
        run = find_run(spec)
    except ValueError:
        return {}
    return trained_with(run)[0]


def trained_with(run: SavedRun) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """What a saved run was trained with, from one read of its config: the env kwargs of its policy interface
    and robot (:func:`trained_env_kwargs`) and its ``residual`` section (:func:`trained_residual`)."""
    if run.zoo_env_id is not None:
        return {}, _zoo_residual(run.folder / run.zoo_env_id)
    saved = run_config(run)
    if saved is None:
        return {}, None
    env_id, config = saved
    trained = config.get("env_kwargs") or {}
    interface = {key: trained[key] for key in env_class(env_id).POLICY_INTERFACE if key in trained}
    return {**interface, **robot_env_kwargs(trained, env_id)}, config.get("residual")


def robot_env_kwargs(env_kwargs: Mapping[str, Any], env_id: str) -> dict[str, Any]:
    """The robot's env kwargs (``ROBOT`` of task ``env_id``: design, tool) that ``env_kwargs`` sets."""
    return {key: env_kwargs[key] for key in env_class(env_id).ROBOT if key in env_kwargs}


class _ZooConfigLoader(yaml.SafeLoader):
    """Reads rl-zoo3's saved ``config.yml``, an OrderedDict in PyYAML's Python tag, as a plain dict (and
    nothing else of Python's tags)."""


_ZooConfigLoader.add_constructor(
    "tag:yaml.org,2002:python/object/apply:collections.OrderedDict",
    lambda loader, node: dict(loader.construct_sequence(node.value[0], deep=True)),
)


def _zoo_residual(stats_folder: Path) -> dict[str, Any] | None:
    """The residual wrapper's kwargs in an rl-zoo3 experiment's ``config.yml`` (its ``env_wrapper``), or None."""
    path = stats_folder / "config.yml"
    if not path.exists():
        return None
    wrappers = (yaml.load(path.read_text(), Loader=_ZooConfigLoader) or {}).get("env_wrapper") or []
    for wrapper in wrappers if isinstance(wrappers, list) else [wrappers]:
        for name in (RESIDUAL_WRAPPER, LEGACY_RESIDUAL_WRAPPER):
            if isinstance(wrapper, dict) and name in wrapper:
                return dict(wrapper[name])
    return None


def trained_residual(run: SavedRun) -> dict[str, Any] | None:
    """The ``residual`` section ({policy, scale}) a saved run was trained with: from its pps-train
    ``config.yaml``, or for an rl-zoo3 folder from its ``config.yml``'s ``env_wrapper``; None when it acts alone."""
    return trained_with(run)[1]


def demo_steps(run: Path) -> int:
    """Demonstration steps a run's warm start used (0 for a run without one)."""
    path = run / PRETRAIN_RECORD
    return int(yaml.safe_load(path.read_text())["demo_steps"]) if path.exists() else 0


def training_steps(spec: str | PolicySpec) -> tuple[int, int]:
    """(demonstration steps, PPO steps) a saved run (a trained-policy spec) was trained with."""
    run = find_run(spec)
    with zipfile.ZipFile(run.model) as z:  # SB3's "data" entry holds num_timesteps
        ppo = int(json.loads(z.read("data"))["num_timesteps"])
    return demo_steps(run.folder), ppo


def source_steps(spec: str | PolicySpec) -> int | None:
    """The environment steps of the policy a fine-tuned run started from: from its ``init_from.yaml``, or
    for a staged recipe's run (its ``recipe.yaml``) the steps of the stages before the last; 0 for a run
    that was not fine-tuned, None when the record does not say."""
    folder = find_run(spec).folder
    record = folder / INIT_RECORD
    if record.exists():
        steps = (yaml.safe_load(record.read_text()) or {}).get("source_env_steps")
        return None if steps is None else int(steps)
    if (folder / RECIPE_RECORD).exists():
        stages = yaml.safe_load((folder / RECIPE_RECORD).read_text())["stages"]
        if len(stages) > 1:
            steps = stages[-2].get("env_steps")  # each stage records all the steps behind its policy
            return None if steps is None else int(steps)
    return 0


def source_env_steps(spec: str | PolicySpec) -> int | None:
    """All the environment steps behind a saved policy: its demonstrations, its PPO steps and, if it was
    fine-tuned itself, its source's (from its ``init_from.yaml``; None when that does not say)."""
    demo, ppo = training_steps(spec)
    before = source_steps(spec)
    return None if before is None else demo + ppo + before

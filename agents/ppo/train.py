"""PPO training on the PPS tasks (stable-baselines3): ``pps-train`` or ``python -m pps_agents.ppo.train``.

The config file's top-level key is the env id it trains (``configs/ppo_insert.yaml``: PPS-Insert-v0,
``ppo_track.yaml``, ``ppo_flush.yaml``).

Each run directory holds ``config.yaml`` (the resolved configuration), ``checkpoints/``, ``model.zip``,
``vecnormalize.pkl``, ``eval_log.csv`` (success rate, contact forces, the shape in free space and in
contact, and the evaluation's wall time on held-out seeds, ``pps_agents.ppo.callbacks.EVAL_LOG_COLUMNS``), ``tb/``
(TensorBoard) and, with a ``pretrain`` section, ``pretrain.yaml`` (the behaviour-cloning warm start:
demonstration steps, their success rate, the fit's losses); with ``residual`` ({policy, scale}), the policy
learns a correction of a scripted policy's actions (``pps_agents.ppo.residual``); with ``init_from`` (a saved policy:
``pretrained`` or a run directory, as pps-eval names it), the run starts from that policy's parameters and
normalisation and writes ``init_from.yaml``. ``n_timesteps`` is the run's whole budget of
environment steps, demonstrations included. ``--resume RUN_DIR`` continues from the newest checkpoint;
Ctrl-C saves before exiting.
"""

from __future__ import annotations

import argparse
import csv
import functools
import hashlib
import pickle
import shutil
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import torch
import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import CheckpointCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

from pps_gym.envs import env_class
from pps_gym.envs.vector import available_cpus
from pps_gym.workers import can_start_workers

from ..datasets import read_demonstrations
from ..runs import (
    CHECKPOINT_PREFIX,
    CHECKPOINTS,
    CONFIG,
    CURRICULUM_LOG,
    EVAL_LOG,
    INIT_RECORD,
    MODEL,
    PRETRAIN_RECORD,
    RECIPE_RECORD,
    STAGES,
    TENSORBOARD,
    VECNORMALIZE,
    SavedRun,
    checkpoints,
    demo_steps,
    find_run,
    latest_checkpoint,
    read_run_config,
    source_env_steps,
    trained_env_kwargs,
    trained_residual,
    write_run_config,
)
from ..tasks import task
from .asymmetric import AsymmetricActorCriticPolicy, actor_inputs, grow_critic_inputs, grow_observation_statistics
from .callbacks import EVAL_LOG_COLUMNS, CriticWarmup, CurriculumCallback, TaskEvalCallback
from .config import (
    ASYMMETRIC_POLICY,
    GROWABLE_INTERFACE,
    SCHEDULABLE,
    SHIPPED_RECIPE,
    VEC_ENVS,
    PretrainSpec,
    Recipe,
    TrainConfig,
    interface_env_kwargs,
    linear_schedule_start,
    load_recipe,
)
from .pretrain import DEMO_SEED, collect_demonstrations, warm_start
from .residual import ResidualWrapper
from .trained import legacy_policy_class
from .vec_env import PinnedSubprocVecEnv, default_workers, learner_threads

__all__ = [
    "TrainingRun",
    "check_init_from",
    "prepare",
    "learn",
    "recipe_of_run",
    "train",
    "train_recipe",
    "stage_folder",
    "main",
]

#: model attributes left out of a saved model.zip: where this machine keeps the run's TensorBoard logs (a resumed
#: run sets it again), so that a shipped model names no machine's path
MACHINE_SPECIFIC = ("tensorboard_log",)


def make_id(env_id: str) -> str:
    """``env_id`` with the module prefix that makes subprocess workers import pps_gym (registration)."""
    return f"pps_gym:{env_id}"


def _callbacks(cfg: TrainConfig, run: Path, eval_env: Any, on_evaluation: Callable[[Any], None] | None) -> list[Any]:
    n_envs = cfg.n_envs
    extra: list[Any] = []
    if cfg.curriculum is not None:
        extra.append(CurriculumCallback(cfg.curriculum, run / CURRICULUM_LOG))
    if cfg.critic_warmup:
        extra.append(CriticWarmup(cfg.critic_warmup))
    return [
        *extra,
        TaskEvalCallback(
            eval_env,
            log_csv=run / EVAL_LOG,
            on_evaluation=on_evaluation,
            n_eval_episodes=cfg.eval_episodes,
            eval_freq=max(cfg.eval_freq // n_envs, 1),
            best_model_save_path=str(run / "best"),
            log_path=str(run / "eval"),
            deterministic=True,
            verbose=0,
        ),
        CheckpointCallback(
            save_freq=max(cfg.checkpoint_freq // n_envs, 1),
            save_path=str(run / CHECKPOINTS),
            name_prefix=CHECKPOINT_PREFIX,
            save_vecnormalize=True,
        ),
    ]


def _vec_env_cls(kind: str) -> type:
    return {"pinned": PinnedSubprocVecEnv, "subproc": SubprocVecEnv, "dummy": DummyVecEnv}[kind]


def _stepping_processes(cfg: TrainConfig) -> int:
    """Worker processes that step the training envs (0: they step in the main process)."""
    if cfg.vec_env == "dummy":
        return 0
    if cfg.vec_env == "subproc":
        return cfg.n_envs
    return (cfg.vec_env_kwargs or {}).get("n_workers") or default_workers(cfg.n_envs)


def _wrap_twice(env: Any, inner: Callable[[Any], Any], outer: Callable[[Any], Any]) -> Any:
    return outer(inner(env))


def _env_wrapper(cfg: TrainConfig, env_wrapper: Callable[[Any], Any] | None) -> Callable[[Any], Any] | None:
    """What wraps each env: the config's ``residual`` (``pps_agents.ppo.residual.ResidualWrapper``, innermost),
    then ``env_wrapper``; picklable for the subprocess workers."""
    if cfg.residual is None:
        return env_wrapper
    residual = functools.partial(ResidualWrapper, policy=cfg.residual.policy, scale=cfg.residual.scale)
    return residual if env_wrapper is None else functools.partial(_wrap_twice, inner=residual, outer=env_wrapper)


def _vec_envs(cfg: TrainConfig, seed: int, env_wrapper: Callable[[Any], Any] | None = None) -> tuple[Any, Any]:
    """The training VecEnv (``n_envs`` envs in ``vec_env``) and the evaluation VecEnv (one env per
    training worker process, of the same kind, so that an evaluation uses the cores the paused training
    workers leave), both under ``VecNormalize`` when the config normalises."""
    env_id = cfg.env_id
    if cfg.vec_env != "dummy" and not can_start_workers("training's vector env"):
        cfg = replace(cfg, vec_env="dummy", vec_env_kwargs=None)
    cls = _vec_env_cls(cfg.vec_env)
    kwargs = dict(cfg.vec_env_kwargs or {})
    monitor_keys = task(env_id).monitor_keys
    env_wrapper = _env_wrapper(cfg, env_wrapper)

    def make(n_envs: int, first_seed: int, vec_env_kwargs: dict[str, Any], env_kwargs: dict[str, Any]) -> Any:
        return make_vec_env(
            make_id(env_id),
            n_envs=n_envs,
            seed=first_seed,
            vec_env_cls=cls,
            vec_env_kwargs=vec_env_kwargs,
            env_kwargs=env_kwargs,
            monitor_kwargs={"info_keywords": monitor_keys},
            wrapper_class=env_wrapper,
        )

    venv = make(cfg.n_envs, seed, kwargs, dict(cfg.env_kwargs))
    n_eval = min(max(_stepping_processes(cfg), 1), cfg.eval_episodes)
    eval_kwargs = {k: v for k, v in kwargs.items() if k != "n_workers"}  # one env per eval worker
    exploration = env_class(env_id).EXPLORATION
    eval_env_kwargs = {k: v for k, v in cfg.env_kwargs.items() if k not in exploration}
    eval_env = make(n_eval, cfg.eval_seed, eval_kwargs, eval_env_kwargs)
    norm = cfg.normalize
    if not norm:
        return venv, eval_env
    eval_norm = {"norm_obs": norm.get("norm_obs", True), "clip_obs": norm.get("clip_obs", 10.0)}
    return VecNormalize(venv, **norm), VecNormalize(eval_env, training=False, norm_reward=False, **eval_norm)


@dataclass
class LinearSchedule:
    """SB3 schedule of rl-zoo3's ``lin_<start>``: ``start`` at the run's first step, falling linearly to 0 at
    ``stretch`` times the run's PPO steps (1: at the run's end, rl-zoo3's; above 1 it ends at
    ``start * (1 - 1 / stretch)``: the run is the first part of a longer schedule).

    Mutable so that :func:`prepare` can stretch it once a warm start's demonstration steps are known (the
    model holds this very object); a checkpoint pickles it, so a resumed run goes on along the same line."""

    start: float
    stretch: float = 1.0

    def __call__(self, progress_remaining: float) -> float:
        if self.stretch == 1.0:  # exactly rl-zoo3's value (1 - (1 - p) is not always p in floating point)
            return progress_remaining * self.start
        return self.start * (1.0 - (1.0 - progress_remaining) / self.stretch)


def schedule_stretch(n_timesteps: int, min_timesteps: int | None, demo_steps: int) -> float:
    """How much longer than the run a ``lin_<x>`` schedule falls: over ``max(n_timesteps, min_timesteps)`` env
    steps of the budget instead of ``n_timesteps`` (``schedule_min_timesteps``; None: 1). The schedule counts
    PPO's steps, which are the budget less the warm start's ``demo_steps``."""
    if min_timesteps is None or min_timesteps <= n_timesteps or demo_steps >= n_timesteps:
        return 1.0
    return (min_timesteps - demo_steps) / (n_timesteps - demo_steps)


def hyperparameters(hp: Mapping[str, Any]) -> dict[str, Any]:
    """PPO's keyword arguments: ``lin_<x>`` strings become a :class:`LinearSchedule` (x)."""
    out = dict(hp)
    for name in SCHEDULABLE:
        if isinstance(out.get(name), str):
            out[name] = LinearSchedule(linear_schedule_start(out[name]))
    return out


def _pretrain(model: Any, venv: Any, cfg: TrainConfig, pre: PretrainSpec, run: Path, seed: int) -> None:
    t0 = time.perf_counter()
    # in as many processes as step the training envs (a sweep's trial gets only its own CPUs), at most one per CPU
    workers = max(1, min(_stepping_processes(cfg), len(available_cpus())))
    if pre.dataset is not None:
        demos = read_demonstrations(pre.dataset)
        if demos.obs.shape[1:] != venv.observation_space.shape:
            raise ValueError(
                f"pretrain.dataset {pre.dataset!r} holds observations of shape {demos.obs.shape[1:]}, this config's "
                f"env {venv.observation_space.shape}"
            )
    else:
        assert pre.policy is not None and pre.episodes is not None
        first = DEMO_SEED + 100_000 * seed
        demos = collect_demonstrations(cfg.env_id, pre.policy, pre.episodes, first, dict(cfg.env_kwargs), workers)
    losses = warm_start(model, venv, demos, pre.epochs, pre.learning_rate, seed=seed)
    record = {
        **pre.as_dict(),
        "demo_steps": demos.steps,
        "demo_success_rate": float(demos.successes.mean()),
        **losses,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    (run / PRETRAIN_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


def check_init_from(cfg: TrainConfig, source: str) -> SavedRun:
    """The :class:`~pps_agents.runs.SavedRun` of the saved policy ``source`` a run of ``cfg`` starts from;
    ``ValueError`` when there is none, or when it was trained with another residual or other policy
    interface env kwargs (``POLICY_INTERFACE``)."""
    saved = find_run(source)
    theirs_residual = trained_residual(saved)
    mine_residual = None if cfg.residual is None else asdict(cfg.residual)
    if theirs_residual != mine_residual:
        raise ValueError(
            f"init_from {source!r} was trained with residual={theirs_residual!r}, this config has "
            f"{mine_residual!r}: a policy's actions mean what they meant in training"
        )
    env_id = cfg.env_id
    theirs = interface_env_kwargs(trained_env_kwargs(source), env_id)
    mine = interface_env_kwargs(cfg.env_kwargs, env_id)
    for key in theirs:
        if theirs[key] != mine[key] and GROWABLE_INTERFACE.get(key) != (theirs[key], mine[key]):
            raise ValueError(
                f"init_from {source!r} was trained with env_kwargs.{key}={theirs[key]!r}, this config has "
                f"{mine[key]!r}: a policy's actions mean what they meant in training"
            )
    return saved


def _init_from(model: Any, venv: Any, source: str, saved: SavedRun, run: Path) -> None:
    """Start from the saved policy ``source`` (``init_from``, found as ``saved`` by :func:`check_init_from`;
    rl-zoo3's ``--trained-agent``): its network parameters and its observation and return normalisation;
    this config's hyperparameters, envs and budget stay."""
    symmetric = _symmetric_source(model, saved)
    try:
        if symmetric is not None:
            grow_critic_inputs(model.policy, symmetric["policy"], symmetric.get("policy.optimizer"))
        else:
            model.set_parameters(str(saved.model), exact_match=True, device="cpu")
    except (RuntimeError, ValueError) as exc:  # another network shape or observation size
        raise ValueError(f"init_from {source!r} does not fit this config's policy: {exc}") from exc
    if isinstance(venv, VecNormalize):
        if saved.vecnormalize is None:
            raise ValueError(f"init_from {source!r} has no vecnormalize.pkl, and this config normalises")
        with saved.vecnormalize.open("rb") as f:
            stats = pickle.load(f)
        venv.obs_rms, venv.ret_rms = stats.obs_rms, stats.ret_rms
        if symmetric is not None:
            _grow_statistics(venv)
    record = {
        "init_from": source,
        "model": saved.model.name,  # in the folder init_from names: no machine's absolute path
        "model_sha256": hashlib.sha256(saved.model.read_bytes()).hexdigest(),  # names the source once it is gone
        "source_env_steps": source_env_steps(source),
        "env_kwargs": trained_env_kwargs(source),
    }
    (run / INIT_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


def _symmetric_source(model: Any, saved: SavedRun) -> dict[str, Any] | None:
    """The saved parameters (``policy``, ``policy.optimizer``) when ``model`` is an asymmetric policy started
    from a symmetric one on its actor's entries, whose critic then grows
    (:func:`~pps_agents.ppo.asymmetric.grow_critic_inputs`); None otherwise."""
    if not isinstance(model.policy, AsymmetricActorCriticPolicy):
        return None
    data, params, _ = load_from_zip_file(str(saved.model), device="cpu")
    assert data is not None and params is not None, f"{saved.model} holds no model"
    return params if tuple(data["observation_space"].shape) == (model.policy.actor_inputs,) else None


def _grow_statistics(venv: Any) -> None:
    """Widen the source's observation normalisation (loaded into ``venv``) to the critic's entries, from their
    layout bounds (:func:`~pps_agents.ppo.asymmetric.grow_observation_statistics`)."""
    space, rms = venv.observation_space, venv.obs_rms
    actor = rms.mean.shape[0]
    mean, var = grow_observation_statistics(rms.mean, rms.var, space.low[actor:], space.high[actor:])
    grown = RunningMeanStd(shape=mean.shape)
    grown.mean, grown.var, grown.count = mean, var, rms.count
    venv.obs_rms = grown


def _policy(cfg: TrainConfig) -> tuple[Any, dict[str, Any] | None]:
    """SB3's policy argument and ``policy_kwargs`` for ``cfg``'s ``policy``: ``MlpPolicy`` as it is, or the
    asymmetric policy with ``actor_inputs`` the size of the task's policy observation (``Task.layout()``)."""
    kwargs, env_id = dict(cfg.policy_kwargs) or None, cfg.env_id
    if cfg.policy != ASYMMETRIC_POLICY:
        return cfg.policy, kwargs
    if "critic_observation" not in env_class(env_id).kwarg_names():
        raise ValueError(f"policy AsymmetricMlpPolicy needs a task env with critic_observation; {env_id} has none")
    return AsymmetricActorCriticPolicy, {**(kwargs or {}), "actor_inputs": actor_inputs(env_id)}


@dataclass
class TrainingRun:
    """A prepared run: the model on its training VecEnv, the evaluation VecEnv, the callbacks and the
    env steps still to go (``n_timesteps`` minus demonstrations minus steps already trained)."""

    run: Path
    model: Any
    venv: Any
    eval_env: Any
    callbacks: list[Any]
    remaining: int
    resume: bool
    interrupted: bool = False

    @property
    def eval_callback(self) -> TaskEvalCallback:
        """The run's ``TaskEvalCallback`` (its ``eval_seconds`` is the time spent evaluating)."""
        return next(cb for cb in self.callbacks if isinstance(cb, TaskEvalCallback))


def prepare(
    cfg: TrainConfig,
    run: Path,
    seed: int,
    resume: bool = False,
    env_wrapper: Callable[[Any], Any] | None = None,
    on_evaluation: Callable[[Any], None] | None = None,
) -> TrainingRun:
    """Build (or load, with ``resume``) the model, its envs and callbacks, and run the warm start.

    ``env_wrapper`` wraps every training and evaluation env (outermost, after ``Monitor``);
    ``on_evaluation`` gets each evaluation's :class:`~pps_agents.ppo.callbacks.EvalRecord`.
    """
    env_id = cfg.env_id
    if cfg.curriculum is not None and not hasattr(env_class(env_id), "set_difficulty"):
        raise ValueError(f"curriculum must be null for {env_id}: its env has no difficulty to raise (set_difficulty)")
    # the saved policy to start from, checked before anything is built or written
    init_run = check_init_from(cfg, cfg.init_from) if cfg.init_from is not None and not resume else None
    torch.set_num_threads(cfg.torch_threads or learner_threads(_stepping_processes(cfg)))
    run.mkdir(parents=True, exist_ok=True)
    venv, eval_env = _vec_envs(cfg, seed, env_wrapper)
    if resume:
        ckpt, stats = latest_checkpoint(run)
        if stats is not None and isinstance(venv, VecNormalize):
            venv = VecNormalize.load(str(stats), venv.venv)
        model = PPO.load(
            str(ckpt),
            env=venv,
            tensorboard_log=str(run / TENSORBOARD),
            seed=seed,
            custom_objects=legacy_policy_class(ckpt),
        )
    else:
        write_run_config(run, env_id, cfg.as_dict(), seed)
        policy, policy_kwargs = _policy(cfg)
        hp = hyperparameters(cfg.hyperparameters)
        model = PPO(
            policy,
            venv,
            seed=seed,
            policy_kwargs=policy_kwargs,
            tensorboard_log=str(run / TENSORBOARD),
            verbose=0,
            device="cpu",
            **hp,
        )
        if cfg.pretrain is not None:
            _pretrain(model, venv, cfg, cfg.pretrain, run, seed)
        stretch = schedule_stretch(cfg.n_timesteps, cfg.schedule_min_timesteps, demo_steps(run))
        for schedule in (v for v in hp.values() if isinstance(v, LinearSchedule)):
            schedule.stretch = stretch
        if init_run is not None and cfg.init_from is not None:
            _init_from(model, venv, cfg.init_from, init_run, run)
    remaining = max(cfg.n_timesteps - demo_steps(run) - model.num_timesteps, 0)
    callbacks = _callbacks(cfg, run, eval_env, on_evaluation)
    return TrainingRun(run, model, venv, eval_env, callbacks, remaining, resume)


def learn(prepared: TrainingRun, progress_bar: bool = True, extra_callbacks: list[Any] | None = None) -> Path:
    """Train a prepared run for its remaining steps and save it (also on Ctrl-C); closes its envs and
    returns the path of the saved model. ``extra_callbacks`` run after the run's own."""
    model, venv, run = prepared.model, prepared.venv, prepared.run
    interrupted = False
    try:
        model.learn(
            total_timesteps=prepared.remaining,
            callback=[*prepared.callbacks, *(extra_callbacks or [])],
            reset_num_timesteps=not prepared.resume,
            progress_bar=progress_bar,
            tb_log_name="ppo",
        )
    except KeyboardInterrupt:
        interrupted = prepared.interrupted = True
    finally:
        model.save(str(run / MODEL), exclude=list(MACHINE_SPECIFIC))
        if isinstance(venv, VecNormalize):
            venv.save(str(run / VECNORMALIZE))
        venv.close()
        prepared.eval_env.close()
    if interrupted:
        print(f"interrupted: saved {run / MODEL} at {model.num_timesteps} steps; resume with --resume {run}")
    return run / MODEL


def train(cfg: TrainConfig, run: Path, seed: int, resume: bool = False, progress_bar: bool = True) -> Path:
    """Train (or resume) the task of the training config ``cfg`` into ``run``; returns the path of the
    saved model."""
    return learn(prepare(cfg, run, seed, resume), progress_bar)


def stage_folder(run: Path, index: int, name: str) -> Path:
    """The run folder of a staged recipe's stage ``index`` (from 1) called ``name``."""
    return run / STAGES / f"{index}_{name}"


def _read_recipe_record(run: Path) -> dict[str, Any]:
    return yaml.safe_load((run / RECIPE_RECORD).read_text())


def _write_recipe_record(run: Path, record: dict[str, Any]) -> None:
    (run / RECIPE_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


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


def write_recipe_eval_log(run: Path) -> Path:
    """Write the staged run's ``eval_log.csv``: every stage's evaluations in order, their ``timesteps`` counted
    from the recipe's start (a stage's own plus the env steps of the stages before it, from ``recipe.yaml``),
    with the stage's name in a last column ``stage``; returns its path."""
    record = _read_recipe_record(run)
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


def _publish(run: Path, last: Path, before: Path | None) -> None:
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


class _StageClock:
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
        _write_recipe_record(self.run, self.record)

    def evaluated(self, evaluation: Any) -> None:
        self.stop()
        if self.on_evaluation is not None:
            self.on_evaluation(evaluation)


def _train_stage(
    cfg: TrainConfig, folder: Path, seed: int, progress_bar: bool, on_evaluation: Callable[[Any], None] | None
) -> bool:
    """Train (or resume, from its newest checkpoint) one stage in ``folder``; True when it ran to its end."""
    resume = bool(checkpoints(folder))
    if not resume:
        (folder / EVAL_LOG).unlink(missing_ok=True)  # a restart from nothing starts a fresh log
    prepared = prepare(cfg, folder, seed, resume=resume, on_evaluation=on_evaluation)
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

    A single config trains in ``run`` itself (:func:`train`). A staged recipe trains each stage in
    :func:`stage_folder`, each later one from the policy of the one before (its ``init_from``), records the
    stages, their env steps and wall times in ``recipe.yaml`` and copies the last stage's policy to ``run``.
    ``resume`` continues: finished stages are kept, the unfinished one resumes from its newest checkpoint.
    """
    if not recipe.staged:
        cfg = recipe.stages[0].config
        prepared = prepare(cfg, run, seed, resume=resume, on_evaluation=on_evaluation)
        return learn(prepared, progress_bar)
    run.mkdir(parents=True, exist_ok=True)
    record = _read_recipe_record(run) if resume else _new_recipe_record(recipe, run, seed)
    _write_recipe_record(run, record)
    previous: Path | None = None
    before: Path | None = None
    for entry, stage in zip(record["stages"], recipe.stages, strict=True):
        folder = run / entry["folder"]
        cfg = stage.config if previous is None else replace(stage.config, init_from=str(previous))
        if not entry.get("finished"):
            clock = _StageClock(run, record, entry, on_evaluation)
            finished = _train_stage(cfg, folder, seed, progress_bar, clock.evaluated)
            clock.stop()
            entry["finished"] = finished
            entry["env_steps"] = source_env_steps(str(folder))
            _write_recipe_record(run, record)
            if not finished:
                return folder / MODEL
        before, previous = previous, folder
    assert previous is not None
    _publish(run, previous, before)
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
        record = _read_recipe_record(run)
        return Recipe.from_dict(record, record["env_id"]), int(record["seed"])
    env_id, saved, saved_seed = read_run_config(run / CONFIG)
    return Recipe.single(TrainConfig.parse(saved, env_id, run / CONFIG)), 0 if saved_seed is None else saved_seed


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

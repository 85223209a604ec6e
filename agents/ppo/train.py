"""PPO training of one config (stable-baselines3): :func:`prepare` a run, :func:`learn` it.

Each run directory holds ``config.yaml`` (the resolved configuration), ``checkpoints/``, ``model.zip``,
``vecnormalize.pkl``, ``eval_log.csv`` (success rate, contact forces, the shape in free space and in
contact, and the evaluation's wall time on held-out seeds, ``pps_agents.ppo.callbacks.EVAL_LOG_COLUMNS``), ``tb/``
(TensorBoard) and, with a ``pretrain`` section, ``pretrain.yaml`` (the behaviour-cloning warm start:
demonstration steps, their success rate, the fit's losses); with ``residual`` ({policy, scale}), the policy
learns a correction of a scripted policy's actions (``pps_agents.ppo.residual``); with ``init_from`` (a saved
policy, :mod:`pps_agents.ppo.init_from`), the run starts from that policy. ``n_timesteps`` is the run's whole
budget of environment steps, demonstrations included. The folder's names are :mod:`pps_agents.runs`'s; a
staged recipe of several configs is trained by :func:`pps_agents.ppo.recipe.train_recipe`, and ``pps-train``
is :mod:`pps_agents.ppo.cli`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch
import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import CheckpointCallback
from stable_baselines3.common.vec_env import VecNormalize

from pps_gym.envs import env_class
from pps_gym.envs.vector import available_cpus

from ..datasets import read_demonstrations
from ..runs import (
    BEST,
    CHECKPOINT_PREFIX,
    CHECKPOINTS,
    CURRICULUM_LOG,
    EVAL_LOG,
    EVALUATIONS,
    MODEL,
    PRETRAIN_RECORD,
    TENSORBOARD,
    VECNORMALIZE,
    SavedRun,
    demo_steps,
    latest_checkpoint,
    write_run_config,
)
from ..schema import resolve_kwargs
from .asymmetric import actor_inputs
from .callbacks import CriticWarmup, CurriculumCallback, TaskEvalCallback
from .config import ASYMMETRIC_POLICY, PretrainSpec, TrainConfig, policy_class
from .init_from import check_init_from, start_from
from .pretrain import DEMO_SEED, collect_demonstrations, warm_start
from .schedules import LinearSchedule, ppo_kwargs, schedule_stretch
from .trained import legacy_policy_class
from .training_envs import stepping_processes, vec_envs
from .vec_env import learner_threads

__all__ = ["LinearSchedule", "TrainingRun", "learn", "prepare", "train"]

# LinearSchedule is imported here too: the models and checkpoints saved before it had its own module pickle it
# as pps_agents.ppo.train.LinearSchedule

#: model attributes left out of a saved model.zip: where this machine keeps the run's TensorBoard logs (a resumed
#: run sets it again), so that a shipped model names no machine's path
MACHINE_SPECIFIC = ("tensorboard_log",)


def _callbacks(cfg: TrainConfig, run: Path, eval_env: Any, on_evaluation: Callable[[Any], None] | None) -> list[Any]:
    extra: list[Any] = []
    if cfg.curriculum is not None:
        extra.append(CurriculumCallback(cfg.curriculum, run / CURRICULUM_LOG))
    if cfg.critic_warmup:
        extra.append(CriticWarmup(cfg.critic_warmup))
    evaluation = TaskEvalCallback(
        eval_env,
        log_csv=run / EVAL_LOG,
        on_evaluation=on_evaluation,
        n_eval_episodes=cfg.eval_episodes,
        eval_freq=max(cfg.eval_freq // cfg.n_envs, 1),
        best_model_save_path=str(run / BEST),
        log_path=str(run / EVALUATIONS),
        deterministic=True,
        verbose=0,
    )
    checkpoint = CheckpointCallback(
        save_freq=max(cfg.checkpoint_freq // cfg.n_envs, 1),
        save_path=str(run / CHECKPOINTS),
        name_prefix=CHECKPOINT_PREFIX,
        save_vecnormalize=True,
    )
    return [*extra, evaluation, checkpoint]


def _pretrain(model: Any, venv: Any, cfg: TrainConfig, pre: PretrainSpec, run: Path, seed: int) -> None:
    t0 = time.perf_counter()
    # in as many processes as step the training envs (a sweep's trial gets only its own CPUs), at most one per CPU
    workers = max(1, min(stepping_processes(cfg), len(available_cpus())))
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


def _policy(cfg: TrainConfig) -> tuple[Any, dict[str, Any] | None]:
    """SB3's policy argument and ``policy_kwargs`` for ``cfg``'s ``policy`` (a class named by a string, such as
    ``activation_fn: ReLU``, made that class): ``MlpPolicy`` as it is, or the asymmetric policy with
    ``actor_inputs`` the size of the task's policy observation (``Task.layout()``)."""
    kwargs = resolve_kwargs(cfg.policy_kwargs, policy_class(cfg.policy)) or None
    if cfg.policy != ASYMMETRIC_POLICY:
        return cfg.policy, kwargs
    if "critic_observation" not in env_class(cfg.env_id).kwarg_names():
        raise ValueError(f"policy AsymmetricMlpPolicy needs a task env with critic_observation; {cfg.env_id} has none")
    return policy_class(cfg.policy), {**(kwargs or {}), "actor_inputs": actor_inputs(cfg.env_id)}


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


def _resumed_model(run: Path, venv: Any, seed: int) -> tuple[Any, Any]:
    """The model of ``run``'s newest checkpoint on ``venv`` (its normalisation loaded too), and that venv."""
    ckpt, stats = latest_checkpoint(run)
    if stats is not None and isinstance(venv, VecNormalize):
        venv = VecNormalize.load(str(stats), venv.venv)
    model = PPO.load(
        str(ckpt), env=venv, tensorboard_log=str(run / TENSORBOARD), seed=seed, custom_objects=legacy_policy_class(ckpt)
    )
    return model, venv


def _new_model(cfg: TrainConfig, run: Path, venv: Any, seed: int, init_run: SavedRun | None) -> Any:
    """A new model of ``cfg`` on ``venv``, after its warm start (``pretrain``, or ``init_from``: ``init_run``),
    its ``config.yaml`` written."""
    write_run_config(run, cfg.env_id, cfg.as_dict(), seed)
    policy, policy_kwargs = _policy(cfg)
    hp = ppo_kwargs(cfg.hyperparameters)
    tb = str(run / TENSORBOARD)
    model = PPO(policy, venv, seed=seed, policy_kwargs=policy_kwargs, tensorboard_log=tb, verbose=0, device="cpu", **hp)
    if cfg.pretrain is not None:
        _pretrain(model, venv, cfg, cfg.pretrain, run, seed)
    stretch = schedule_stretch(cfg.n_timesteps, cfg.schedule_min_timesteps, demo_steps(run))
    for schedule in (v for v in hp.values() if isinstance(v, LinearSchedule)):
        schedule.stretch = stretch
    if init_run is not None and cfg.init_from is not None:
        start_from(model, venv, cfg.init_from, init_run, run)
    return model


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
    if cfg.curriculum is not None and not hasattr(env_class(cfg.env_id), "set_difficulty"):
        raise ValueError(
            f"curriculum must be null for {cfg.env_id}: its env has no difficulty to raise (set_difficulty)"
        )
    # the saved policy to start from, checked before anything is built or written
    init_run = check_init_from(cfg, cfg.init_from) if cfg.init_from is not None and not resume else None
    torch.set_num_threads(cfg.torch_threads or learner_threads(stepping_processes(cfg)))
    run.mkdir(parents=True, exist_ok=True)
    venv, eval_env = vec_envs(cfg, seed, env_wrapper)
    if resume:
        model, venv = _resumed_model(run, venv, seed)
    else:
        model = _new_model(cfg, run, venv, seed, init_run)
    remaining = max(cfg.n_timesteps - demo_steps(run) - model.num_timesteps, 0)
    return TrainingRun(run, model, venv, eval_env, _callbacks(cfg, run, eval_env, on_evaluation), remaining, resume)


def learn(prepared: TrainingRun, progress_bar: bool = True, extra_callbacks: list[Any] | None = None) -> Path:
    """Train a prepared run for its remaining steps and save it (also on Ctrl-C); closes its envs and
    returns the path of the saved model. ``extra_callbacks`` run after the run's own."""
    model, venv, run = prepared.model, prepared.venv, prepared.run
    try:
        model.learn(
            total_timesteps=prepared.remaining,
            callback=[*prepared.callbacks, *(extra_callbacks or [])],
            reset_num_timesteps=not prepared.resume,
            progress_bar=progress_bar,
            tb_log_name="ppo",
        )
    except KeyboardInterrupt:
        prepared.interrupted = True
    finally:
        model.save(str(run / MODEL), exclude=list(MACHINE_SPECIFIC))
        if isinstance(venv, VecNormalize):
            venv.save(str(run / VECNORMALIZE))
        venv.close()
        prepared.eval_env.close()
    if prepared.interrupted:
        print(f"interrupted: saved {run / MODEL} at {model.num_timesteps} steps; resume with --resume {run}")
    return run / MODEL


def train(cfg: TrainConfig, run: Path, seed: int, resume: bool = False, progress_bar: bool = True) -> Path:
    """Train (or resume) the task of the training config ``cfg`` into ``run``; returns the path of the
    saved model."""
    return learn(prepare(cfg, run, seed, resume), progress_bar)

"""PPO training on the PPS tasks (stable-baselines3): ``pps-train`` or ``python -m pps_agents.train``.

The config file's top-level key is the env id it trains (``configs/ppo_insert.yaml``: PPS-Insert-v0,
``ppo_track.yaml``, ``ppo_flush.yaml``).

Each run directory holds ``config.yaml`` (the resolved configuration), ``checkpoints/``, ``model.zip``,
``vecnormalize.pkl``, ``eval_log.csv`` (success rate, contact forces and the evaluation's wall time on
held-out seeds, ``pps_agents.callbacks.EVAL_LOG_COLUMNS``), ``tb/``
(TensorBoard) and, with a ``pretrain`` section, ``pretrain.yaml`` (the behaviour-cloning warm start:
demonstration steps, their success rate, the fit's losses); with ``residual`` ({policy, scale}), the policy
learns a correction of a scripted policy's actions (``pps_agents.residual``); with ``init_from`` (a saved policy:
``pretrained`` or a run directory, as pps-eval names it), the run starts from that policy's parameters and
normalisation and writes ``init_from.yaml``. ``n_timesteps`` is the run's whole budget of
environment steps, demonstrations included. ``--resume RUN_DIR`` continues from the newest checkpoint;
Ctrl-C saves before exiting.
"""

from __future__ import annotations

import argparse
import functools
import re
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from .config import (
    ASYMMETRIC_POLICY,
    DEFAULT_CONFIG,
    SCHEDULABLE,
    VEC_ENVS,
    apply_overrides,
    config_env_id,
    linear_schedule_start,
    load_train_config,
    saved_run_config,
    validate_train_config,
)
from .pretrain import DEMO_SEED, RECORD, collect_demonstrations, demo_steps, warm_start

__all__ = ["TrainingRun", "prepare", "learn", "train", "main", "latest_checkpoint"]

ENV_ID = "PPS-Insert-v0"  # the default task
#: the name prefix of a run's checkpoints (SB3's CheckpointCallback): ``checkpoints/ppo_<N>_steps.zip`` and
#: ``ppo_vecnormalize_<N>_steps.pkl``
CHECKPOINT_PREFIX = "ppo"
CHECKPOINT_NAME = re.compile(rf"{CHECKPOINT_PREFIX}_(\d+)_steps\.zip")


def make_id(env_id: str) -> str:
    """``env_id`` with the module prefix that makes subprocess workers import pps_gym (registration)."""
    return f"pps_gym:{env_id}"


def _callbacks(cfg: dict[str, Any], run: Path, eval_env: Any, on_evaluation: Callable[[Any], None] | None) -> list[Any]:
    from stable_baselines3.common.callbacks import CheckpointCallback

    from .callbacks import CriticWarmup, Curriculum, CurriculumCallback, InsertEvalCallback

    n_envs = cfg["n_envs"]
    extra: list[Any] = []
    if cfg.get("curriculum"):
        extra.append(CurriculumCallback(Curriculum(**cfg["curriculum"]), run / "curriculum.csv"))
    if cfg.get("critic_warmup"):
        extra.append(CriticWarmup(cfg["critic_warmup"]))
    return [
        *extra,
        InsertEvalCallback(
            eval_env,
            log_csv=run / "eval_log.csv",
            on_evaluation=on_evaluation,
            n_eval_episodes=cfg["eval_episodes"],
            eval_freq=max(cfg["eval_freq"] // n_envs, 1),
            best_model_save_path=str(run / "best"),
            log_path=str(run / "eval"),
            deterministic=True,
            verbose=0,
        ),
        CheckpointCallback(
            save_freq=max(cfg["checkpoint_freq"] // n_envs, 1),
            save_path=str(run / "checkpoints"),
            name_prefix=CHECKPOINT_PREFIX,
            save_vecnormalize=True,
        ),
    ]


def _vec_env_cls(kind: str) -> type:
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from .vec_env import PinnedSubprocVecEnv

    return {"pinned": PinnedSubprocVecEnv, "subproc": SubprocVecEnv, "dummy": DummyVecEnv}[kind]


def _stepping_processes(cfg: dict[str, Any]) -> int:
    """Worker processes that step the training envs (0: they step in the main process)."""
    if cfg["vec_env"] == "dummy":
        return 0
    if cfg["vec_env"] == "subproc":
        return cfg["n_envs"]
    from .vec_env import default_workers

    return (cfg.get("vec_env_kwargs") or {}).get("n_workers") or default_workers(cfg["n_envs"])


def _wrap_twice(env: Any, inner: Callable[[Any], Any], outer: Callable[[Any], Any]) -> Any:
    return outer(inner(env))


def _env_wrapper(cfg: dict[str, Any], env_wrapper: Callable[[Any], Any] | None) -> Callable[[Any], Any] | None:
    """What wraps each env: the config's ``residual`` (``pps_agents.residual.ResidualWrapper``, innermost),
    then ``env_wrapper``; picklable for the subprocess workers."""
    if not cfg.get("residual"):
        return env_wrapper
    from .residual import ResidualWrapper

    residual = functools.partial(ResidualWrapper, **cfg["residual"])
    return residual if env_wrapper is None else functools.partial(_wrap_twice, inner=residual, outer=env_wrapper)


def _vec_envs(
    cfg: dict[str, Any], seed: int, env_wrapper: Callable[[Any], Any] | None = None, env_id: str = ENV_ID
) -> tuple[Any, Any]:
    """The training VecEnv (``n_envs`` envs in ``vec_env``) and the evaluation VecEnv (one env per
    training worker process, of the same kind, so that an evaluation uses the cores the paused training
    workers leave), both under ``VecNormalize`` when the config normalises."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from .policies import EXPLORATION_ENV_KWARGS
    from .tasks import task

    cls = _vec_env_cls(cfg["vec_env"])
    kwargs = cfg.get("vec_env_kwargs") or {}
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

    venv = make(cfg["n_envs"], seed, kwargs, cfg["env_kwargs"])
    n_eval = min(max(_stepping_processes(cfg), 1), cfg["eval_episodes"])
    eval_kwargs = {k: v for k, v in kwargs.items() if k != "n_workers"}  # one env per eval worker
    eval_env_kwargs = {k: v for k, v in cfg["env_kwargs"].items() if k not in EXPLORATION_ENV_KWARGS}
    eval_env = make(n_eval, cfg["eval_seed"], eval_kwargs, eval_env_kwargs)
    norm = cfg["normalize"]
    if not norm:
        return venv, eval_env
    eval_norm = {"norm_obs": norm.get("norm_obs", True), "clip_obs": norm.get("clip_obs", 10.0)}
    return VecNormalize(venv, **norm), VecNormalize(eval_env, training=False, norm_reward=False, **eval_norm)


def linear_schedule(start: float) -> Callable[[float], float]:
    """SB3 schedule falling linearly from ``start`` (at progress_remaining 1) to 0 (at the run's end)."""

    def schedule(progress_remaining: float) -> float:
        return progress_remaining * start

    return schedule


def hyperparameters(hp: dict[str, Any]) -> dict[str, Any]:
    """PPO's keyword arguments: ``lin_<x>`` strings become :func:`linear_schedule` (x)."""
    out = dict(hp)
    for name in SCHEDULABLE:
        if isinstance(out.get(name), str):
            out[name] = linear_schedule(linear_schedule_start(out[name]))
    return out


def checkpoints(run: Path) -> dict[int, tuple[Path, Path | None]]:
    """A run's checkpoints by env steps: ``checkpoints/ppo_<N>_steps.zip`` and its normalisation stats (or None)."""
    found: dict[int, tuple[Path, Path | None]] = {}
    for p in (run / "checkpoints").glob(f"{CHECKPOINT_PREFIX}_*_steps.zip"):
        if m := CHECKPOINT_NAME.fullmatch(p.name):
            stats = run / "checkpoints" / f"{CHECKPOINT_PREFIX}_vecnormalize_{m.group(1)}_steps.pkl"
            found[int(m.group(1))] = (p, stats if stats.exists() else None)
    return found


def latest_checkpoint(run: Path) -> tuple[Path, Path | None]:
    """Newest ``checkpoints/ppo_<N>_steps.zip`` of a run and its normalisation stats."""
    found = checkpoints(run)
    if not found:
        raise FileNotFoundError(f"no checkpoint in {run / 'checkpoints'} to resume from")
    return found[max(found)]


def _pretrain(model: Any, venv: Any, cfg: dict[str, Any], run: Path, seed: int) -> None:
    pre = cfg["pretrain"]
    t0 = time.perf_counter()
    from pps_gym.envs.vector import available_cpus

    # in as many processes as step the training envs (a sweep's trial gets only its own CPUs), at most one per CPU
    workers = max(1, min(_stepping_processes(cfg), len(available_cpus())))
    demos = collect_demonstrations(
        pre["policy"], pre["episodes"], DEMO_SEED + 100_000 * seed, cfg["env_kwargs"], workers
    )
    losses = warm_start(model, venv, demos, pre["epochs"], pre["learning_rate"], seed=seed)
    record = {
        "policy": pre["policy"],
        "episodes": pre["episodes"],
        "demo_steps": demos.steps,
        "demo_success_rate": float(demos.successes.mean()),
        **losses,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    (run / RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


INIT_RECORD = "init_from.yaml"  # in a run started from a saved policy: where its parameters came from


def _interface(env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """The :data:`~pps_agents.policies.POLICY_INTERFACE` env kwargs, the env's defaults filled in."""
    import inspect

    from pps_gym.envs.insert_env import PPSInsertEnv
    from pps_gym.envs.pps_env import PPSTaskEnv

    from .policies import POLICY_INTERFACE

    defaults = {
        **inspect.signature(PPSTaskEnv.__init__).parameters,
        **inspect.signature(PPSInsertEnv.__init__).parameters,
    }
    return {key: env_kwargs.get(key, defaults[key].default) for key in POLICY_INTERFACE}


#: interface env kwargs a fine-tune may change from its source's: a symmetric policy's critic may grow the
#: critic's inputs (``pps_agents.asymmetric``); its actor reads the same observation entries
GROWABLE_INTERFACE = {"critic_observation": (False, True)}


def check_init_from(cfg: dict[str, Any]) -> Any:
    """The :class:`~pps_agents.policies.SavedRun` of ``cfg``'s ``init_from``; ``ValueError`` when there is
    none, or when it was trained with other :data:`~pps_agents.policies.POLICY_INTERFACE` env kwargs."""
    from .policies import find_run, trained_env_kwargs, trained_residual

    source = cfg["init_from"]
    saved = find_run(source)
    theirs_residual = trained_residual(source)
    if theirs_residual != cfg.get("residual"):
        raise ValueError(
            f"init_from {source!r} was trained with residual={theirs_residual!r}, this config has "
            f"{cfg.get('residual')!r}: a policy's actions mean what they meant in training"
        )
    theirs, mine = _interface(trained_env_kwargs(source)), _interface(cfg["env_kwargs"])
    for key in theirs:
        if theirs[key] != mine[key] and GROWABLE_INTERFACE.get(key) != (theirs[key], mine[key]):
            raise ValueError(
                f"init_from {source!r} was trained with env_kwargs.{key}={theirs[key]!r}, this config has "
                f"{mine[key]!r}: a policy's actions mean what they meant in training"
            )
    return saved


def _env_steps(source: str) -> int | None:
    """All the environment steps behind a saved policy: its demonstrations, its PPO steps and, if it was
    fine-tuned itself, its source's (from its ``init_from.yaml``; None when that does not say)."""
    from .evaluate import source_steps, training_steps

    demo, ppo = training_steps(source)
    before = source_steps(source)
    return None if before is None else demo + ppo + before


def _init_from(model: Any, venv: Any, source: str, saved: Any, run: Path) -> None:
    """Start from the saved policy ``source`` (``init_from``, found as ``saved`` by :func:`check_init_from`;
    rl-zoo3's ``--trained-agent``): its network parameters and its observation and return normalisation;
    this config's hyperparameters, envs and budget stay."""
    import hashlib
    import pickle

    from stable_baselines3.common.vec_env import VecNormalize

    from .asymmetric import grow_critic_inputs
    from .policies import trained_env_kwargs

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
        "model": str(saved.model.resolve()),
        "model_sha256": hashlib.sha256(saved.model.read_bytes()).hexdigest(),  # names the source once it is gone
        "source_env_steps": _env_steps(source),
        "env_kwargs": trained_env_kwargs(source),
    }
    (run / INIT_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


def _symmetric_source(model: Any, saved: Any) -> dict[str, Any] | None:
    """The saved parameters (``policy``, ``policy.optimizer``) when ``model`` is an asymmetric policy started
    from a symmetric one on its actor's entries, whose critic then grows
    (:func:`~pps_agents.asymmetric.grow_critic_inputs`); None otherwise."""
    from stable_baselines3.common.save_util import load_from_zip_file

    from .asymmetric import AsymmetricActorCriticPolicy

    if not isinstance(model.policy, AsymmetricActorCriticPolicy):
        return None
    data, params, _ = load_from_zip_file(str(saved.model), device="cpu")
    return params if tuple(data["observation_space"].shape) == (model.policy.actor_inputs,) else None


def _grow_statistics(venv: Any) -> None:
    """Widen the source's observation normalisation (loaded into ``venv``) to the critic's entries, from their
    layout bounds (:func:`~pps_agents.asymmetric.grow_observation_statistics`)."""
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    from .asymmetric import grow_observation_statistics

    space, rms = venv.observation_space, venv.obs_rms
    actor = rms.mean.shape[0]
    mean, var = grow_observation_statistics(rms.mean, rms.var, space.low[actor:], space.high[actor:])
    grown = RunningMeanStd(shape=mean.shape)
    grown.mean, grown.var, grown.count = mean, var, rms.count
    venv.obs_rms = grown


def _policy(cfg: dict[str, Any], env_id: str) -> tuple[Any, dict[str, Any] | None]:
    """SB3's policy argument and ``policy_kwargs`` for ``cfg``'s ``policy``: ``MlpPolicy`` as it is, or the
    asymmetric policy with ``actor_inputs`` the size of the task's policy observation (``OBS_LAYOUT``)."""
    kwargs = dict(cfg["policy_kwargs"]) or None
    if cfg["policy"] != ASYMMETRIC_POLICY:
        return cfg["policy"], kwargs
    if env_id != ENV_ID:
        raise ValueError(f"policy AsymmetricMlpPolicy needs {ENV_ID}: only its env has critic_observation")
    from .asymmetric import AsymmetricActorCriticPolicy, actor_inputs

    return AsymmetricActorCriticPolicy, {**(kwargs or {}), "actor_inputs": actor_inputs()}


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

    @property
    def eval_callback(self) -> Any:
        """The run's ``InsertEvalCallback`` (its ``eval_seconds`` is the time spent evaluating)."""
        from .callbacks import InsertEvalCallback

        return next(cb for cb in self.callbacks if isinstance(cb, InsertEvalCallback))


def prepare(
    cfg: dict[str, Any],
    run: Path,
    seed: int,
    resume: bool = False,
    env_wrapper: Callable[[Any], Any] | None = None,
    on_evaluation: Callable[[Any], None] | None = None,
    env_id: str = ENV_ID,
) -> TrainingRun:
    """Build (or load, with ``resume``) the model, its envs and callbacks, and run the warm start.

    ``env_wrapper`` wraps every training and evaluation env (outermost, after ``Monitor``);
    ``on_evaluation`` gets each evaluation's :class:`~pps_agents.callbacks.EvalRecord`; ``env_id`` is
    the task trained (a warm start exists for PPS-Insert-v0 only).
    """
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from .vec_env import learner_threads

    cfg = validate_train_config(cfg)
    if cfg.get("pretrain") and env_id != ENV_ID:
        raise ValueError(f"pretrain must be null for {env_id}: the warm start's demonstrations are {ENV_ID}'s")
    if cfg.get("residual") and env_id != ENV_ID:
        raise ValueError(f"residual must be null for {env_id}: its scripted policies are {ENV_ID}'s")
    if cfg.get("curriculum") and env_id != ENV_ID:
        raise ValueError(f"curriculum must be null for {env_id}: only {ENV_ID} has a difficulty to raise")
    # the saved policy to start from, checked before anything is built or written
    init_run = check_init_from(cfg) if cfg.get("init_from") and not resume else None
    torch.set_num_threads(cfg.get("torch_threads") or learner_threads(_stepping_processes(cfg)))
    run.mkdir(parents=True, exist_ok=True)
    venv, eval_env = _vec_envs(cfg, seed, env_wrapper, env_id)
    if resume:
        ckpt, stats = latest_checkpoint(run)
        if stats is not None and isinstance(venv, VecNormalize):
            venv = VecNormalize.load(str(stats), venv.venv)
        model = PPO.load(str(ckpt), env=venv, tensorboard_log=str(run / "tb"), seed=seed)
    else:
        (run / "config.yaml").write_text(yaml.safe_dump({env_id: cfg, "seed": seed}, sort_keys=False))
        policy, policy_kwargs = _policy(cfg, env_id)
        model = PPO(
            policy,
            venv,
            seed=seed,
            policy_kwargs=policy_kwargs,
            tensorboard_log=str(run / "tb"),
            verbose=0,
            device="cpu",
            **hyperparameters(cfg["hyperparameters"]),
        )
        if cfg.get("pretrain"):
            _pretrain(model, venv, cfg, run, seed)
        if init_run is not None:
            _init_from(model, venv, cfg["init_from"], init_run, run)
    remaining = max(cfg["n_timesteps"] - demo_steps(run) - model.num_timesteps, 0)
    callbacks = _callbacks(cfg, run, eval_env, on_evaluation)
    return TrainingRun(run, model, venv, eval_env, callbacks, remaining, resume)


def learn(prepared: TrainingRun, progress_bar: bool = True, extra_callbacks: list[Any] | None = None) -> Path:
    """Train a prepared run for its remaining steps and save it (also on Ctrl-C); closes its envs and
    returns the path of the saved model. ``extra_callbacks`` run after the run's own."""
    from stable_baselines3.common.vec_env import VecNormalize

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
        interrupted = True
    finally:
        model.save(str(run / "model.zip"))
        if isinstance(venv, VecNormalize):
            venv.save(str(run / "vecnormalize.pkl"))
        venv.close()
        prepared.eval_env.close()
    if interrupted:
        print(f"interrupted: saved {run / 'model.zip'} at {model.num_timesteps} steps; resume with --resume {run}")
    return run / "model.zip"


def train(
    cfg: dict[str, Any], run: Path, seed: int, resume: bool = False, progress_bar: bool = True, env_id: str = ENV_ID
) -> Path:
    """Train (or resume) ``env_id`` into ``run``; returns the path of the saved model."""
    return learn(prepare(cfg, run, seed, resume, env_id=env_id), progress_bar)


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-train``."""
    parser = argparse.ArgumentParser(prog="pps-train", description="PPO on a PPS task (the config's env id)")
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="rl-zoo3 style YAML")
    parser.add_argument("--run-dir", type=Path, help="output folder (default runs/ppo_insert_<time>_s<seed>)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-timesteps", type=int)
    parser.add_argument("--n-envs", type=int)
    parser.add_argument("--vec-env", choices=list(VEC_ENVS))
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config key")
    parser.add_argument("--resume", type=Path, metavar="RUN_DIR", help="continue a run from its last checkpoint")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        if args.resume:
            env_id, cfg, saved_seed = saved_run_config(args.resume / "config.yaml")
            seed, run = args.seed if saved_seed is None else saved_seed, args.resume
        else:
            env_id = config_env_id(args.config)
            cfg, seed = load_train_config(args.config, env_id), args.seed
            name = env_id.split("-")[1].lower()
            run = args.run_dir or Path("runs") / f"ppo_{name}_{time.strftime('%Y%m%d-%H%M%S')}_s{seed}"
        overrides = list(args.set)
        for key, value in (("n_timesteps", args.n_timesteps), ("n_envs", args.n_envs), ("vec_env", args.vec_env)):
            if value is not None:
                overrides.append(f"{key}={value}")
        cfg = apply_overrides(cfg, overrides)
    except (ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    if args.resume:
        (run / "config.yaml").write_text(yaml.safe_dump({env_id: cfg, "seed": seed}, sort_keys=False))
    t0 = time.perf_counter()
    try:
        path = train(cfg, run, seed, resume=bool(args.resume), progress_bar=not args.no_progress, env_id=env_id)
    except ValueError as exc:
        parser.error(str(exc))
    print(f"saved {path} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

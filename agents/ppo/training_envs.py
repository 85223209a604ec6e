"""The vector envs a training run steps: ``n_envs`` envs of the config's ``vec_env`` kind for PPO, and the
evaluation envs, one per training worker process, both under ``VecNormalize`` when the config normalises."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from pps_gym.envs import env_class
from pps_gym.workers import can_start_workers

from ..tasks import task
from .config import TrainConfig, vec_env_class
from .residual import ResidualWrapper
from .vec_env import default_workers

__all__ = ["make_id", "stepping_processes", "vec_envs"]


def make_id(env_id: str) -> str:
    """``env_id`` with the module prefix that makes subprocess workers import pps_gym (registration)."""
    return f"pps_gym:{env_id}"


def stepping_processes(cfg: TrainConfig) -> int:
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


def vec_envs(cfg: TrainConfig, seed: int, env_wrapper: Callable[[Any], Any] | None = None) -> tuple[Any, Any]:
    """The training VecEnv (``n_envs`` envs in ``vec_env``) and the evaluation VecEnv (one env per
    training worker process, of the same kind, so that an evaluation uses the cores the paused training
    workers leave), both under ``VecNormalize`` when the config normalises."""
    env_id = cfg.env_id
    if cfg.vec_env != "dummy" and not can_start_workers("training's vector env"):
        cfg = replace(cfg, vec_env="dummy", vec_env_kwargs=None)
    kwargs = dict(cfg.vec_env_kwargs or {})
    monitor_keys = task(env_id).monitor_keys
    wrapper = _env_wrapper(cfg, env_wrapper)

    def make(n_envs: int, first_seed: int, vec_env_kwargs: dict[str, Any], env_kwargs: dict[str, Any]) -> Any:
        return make_vec_env(
            make_id(env_id),
            n_envs=n_envs,
            seed=first_seed,
            vec_env_cls=vec_env_class(cfg.vec_env),
            vec_env_kwargs=vec_env_kwargs,
            env_kwargs=env_kwargs,
            monitor_kwargs={"info_keywords": monitor_keys},
            wrapper_class=wrapper,
        )

    venv = make(cfg.n_envs, seed, kwargs, dict(cfg.env_kwargs))
    n_eval = min(max(stepping_processes(cfg), 1), cfg.eval_episodes)
    eval_kwargs = {k: v for k, v in kwargs.items() if k != "n_workers"}  # one env per eval worker
    exploration = env_class(env_id).EXPLORATION
    eval_env = make(
        n_eval, cfg.eval_seed, eval_kwargs, {k: v for k, v in cfg.env_kwargs.items() if k not in exploration}
    )
    norm = cfg.normalize
    if not norm:
        return venv, eval_env
    eval_norm = {"norm_obs": norm.get("norm_obs", True), "clip_obs": norm.get("clip_obs", 10.0)}
    return VecNormalize(venv, **norm), VecNormalize(eval_env, training=False, norm_reward=False, **eval_norm)

"""A run that starts from a saved policy (``init_from``; rl-zoo3's ``--trained-agent``): its network parameters
and its observation and return normalisation, the run's own hyperparameters, envs and budget. A symmetric
source's critic grows the asymmetric policy's privileged inputs (:mod:`pps_agents.ppo.asymmetric`). The run
records where it started in ``init_from.yaml``, with the source model's sha256."""

from __future__ import annotations

import hashlib
import pickle
from pathlib import Path
from typing import Any

import yaml
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.vec_env import VecNormalize

from ..runs import INIT_RECORD, SavedRun, find_run, source_env_steps, trained_env_kwargs, trained_residual
from .asymmetric import AsymmetricActorCriticPolicy, grow_critic_inputs, grow_observation_statistics
from .config import TrainConfig, check_same_interface

__all__ = ["check_init_from", "start_from"]


def check_init_from(cfg: TrainConfig, source: str) -> SavedRun:
    """The :class:`~pps_agents.runs.SavedRun` of the saved policy ``source`` a run of ``cfg`` starts from;
    ``ValueError`` when there is none, or when it was trained with another residual or other policy
    interface env kwargs (``POLICY_INTERFACE``)."""
    saved = find_run(source)
    where = f"init_from {source!r} was trained with"
    check_same_interface(cfg, trained_residual(saved), trained_env_kwargs(source), "this config", where)
    return saved


def start_from(model: Any, venv: Any, source: str, saved: SavedRun, run: Path) -> None:
    """Start ``model`` (on ``venv``) from the saved policy ``source``, found as ``saved`` by
    :func:`check_init_from`, and write the run's ``init_from.yaml``."""
    symmetric = _symmetric_source(model, saved)
    try:
        if symmetric is not None:
            grow_critic_inputs(model.policy, symmetric["policy"], symmetric.get("policy.optimizer"))
        else:
            model.set_parameters(str(saved.model), exact_match=True, device="cpu")
    except (RuntimeError, ValueError) as exc:  # another network shape or observation size
        raise ValueError(f"init_from {source!r} does not fit this config's policy: {exc}") from exc
    if isinstance(venv, VecNormalize):
        _load_statistics(venv, source, saved, grow=symmetric is not None)
    record = {
        "init_from": source,
        "model": saved.model.name,  # in the folder init_from names: no machine's absolute path
        "model_sha256": hashlib.sha256(saved.model.read_bytes()).hexdigest(),  # names the source once it is gone
        "source_env_steps": source_env_steps(source),
        "env_kwargs": trained_env_kwargs(source),
    }
    (run / INIT_RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


def _load_statistics(venv: VecNormalize, source: str, saved: SavedRun, grow: bool) -> None:
    if saved.vecnormalize is None:
        raise ValueError(f"init_from {source!r} has no vecnormalize.pkl, and this config normalises")
    with saved.vecnormalize.open("rb") as f:
        stats = pickle.load(f)
    venv.obs_rms, venv.ret_rms = stats.obs_rms, stats.ret_rms
    if grow:
        _grow_statistics(venv)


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

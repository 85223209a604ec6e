"""The registered 3-PPS task envs by id: their classes, found through Gymnasium's registry."""

from __future__ import annotations

import gymnasium as gym
from gymnasium.envs.registration import load_env_creator

from .. import task_ids
from .pps_env import PPSTaskEnv

__all__ = ["env_class"]


def env_class(env_id: str) -> type[PPSTaskEnv]:
    """The env class registered as ``env_id`` (a 3-PPS task env, :func:`pps_gym.register_task`); an unknown
    id raises ``ValueError`` naming the registered 3-PPS ids."""
    if env_id not in task_ids():
        raise ValueError(f"env id must be one of {sorted(task_ids())}, got {env_id!r}")
    entry = gym.spec(env_id).entry_point
    cls = load_env_creator(entry) if isinstance(entry, str) else entry
    if not (isinstance(cls, type) and issubclass(cls, PPSTaskEnv)):
        raise ValueError(f"{env_id} is registered with {entry!r}, which is not a PPSTaskEnv")
    return cls

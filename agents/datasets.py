"""Offline data in Minari's format (Farama's datasets for offline RL and imitation): naming and finding a
dataset, the step infos a dataset records, and a dataset read back as demonstrations.

Datasets live where Minari keeps them (``MINARI_DATASETS_PATH``, default ``~/.minari/datasets``) and load
with ``minari.load_dataset(NAME)``; ``pps-collect`` writes them (``pps_agents.collect``).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from pps_gym.envs import env_class
from pps_gym.extras import require

__all__ = ["Demonstrations", "check_dataset_name", "dataset_exists", "info_keys", "read_demonstrations"]


@dataclass
class Demonstrations:
    """Observations (N, obs), actions (N, 4), rewards (N,), episode starts (N,) and per-episode success."""

    obs: NDArray[np.float32]
    actions: NDArray[np.float32]
    rewards: NDArray[np.float64]
    starts: NDArray[np.bool_]
    successes: NDArray[np.bool_]

    @property
    def steps(self) -> int:
        return len(self.actions)

    def episode_slices(self) -> list[slice]:
        """The steps of each episode, in order."""
        idx = [*np.flatnonzero(self.starts).tolist(), len(self.starts)]
        return [slice(a, b) for a, b in pairwise(idx)]


def info_keys(env_id: str) -> tuple[str, ...]:
    """The step infos a dataset of task ``env_id`` records (floats, one per step and one at the reset):
    success, the shape, the contact force where the task reports one, and the task's episode metrics."""
    task = env_class(env_id).task_class
    wanted = ["is_success", "delta", "contact_force", *(m.key for m in task.episode_metrics)]
    return tuple(key for key in dict.fromkeys(wanted) if key in task.info_keys)


def _minari(name: str) -> Any:
    """Minari's module ``minari`` or one of its submodules (the ``data`` extra)."""
    return require(name, "a Minari dataset")


def _dataset_path(name: str) -> Path:
    return Path(_minari("minari.storage").get_dataset_path(name))


def check_dataset_name(name: str) -> str:
    """``name`` if it is a Minari dataset id, ``(namespace/)name-v(version)``; else ``ValueError`` naming the form."""
    try:
        _minari("minari.dataset.minari_dataset").parse_dataset_id(name)
    except (ValueError, TypeError):
        raise ValueError(
            f"dataset must be a Minari dataset id, (namespace/)name-v<version> such as pps/insert-early_switch-v0, "
            f"got {name!r}"
        ) from None
    return name


def dataset_exists(name: str) -> bool:
    """Whether a local dataset of that name exists (where ``minari.load_dataset`` looks)."""
    return _dataset_path(check_dataset_name(name)).exists()


def read_demonstrations(name: str) -> Demonstrations:
    """The local dataset ``name`` as demonstrations: every step's observation before its action, the action,
    the reward, whether it opens an episode, and each episode's success (its last ``is_success`` info, or
    its termination where the dataset has no infos)."""
    if not dataset_exists(name):
        raise ValueError(f"dataset {name!r} is not at {_dataset_path(name)}: collect it with pps-collect")
    obs, actions, rewards, starts, successes = [], [], [], [], []
    for episode in _minari("minari").load_dataset(name, download=False).iterate_episodes():
        steps = len(episode.actions)
        obs.append(np.asarray(episode.observations[:steps], np.float32))
        actions.append(np.asarray(episode.actions, np.float32))
        rewards.append(np.asarray(episode.rewards, np.float64))
        starts.append(np.arange(steps) == 0)
        success = episode.infos.get("is_success") if episode.infos else None
        successes.append(bool(success[-1]) if success is not None else bool(episode.terminations[-1]))
    return Demonstrations(
        np.concatenate(obs), np.concatenate(actions), np.concatenate(rewards), np.concatenate(starts),
        np.asarray(successes),
    )  # fmt: skip

"""A saved PPO run as a policy: ``TrainedPolicy(run, env)(obs) -> action``, on the run's own normalisation.

Its actions are the mean of its Gaussian (SB3's ``deterministic=True``) or, with ``stochastic``, samples
seeded per episode. Runs are found by :func:`pps_agents.runs.find_run`.
"""

from __future__ import annotations

import base64
import json
import pickle
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from ..runs import SavedRun
from .asymmetric import AsymmetricActorCriticPolicy

__all__ = ["SAMPLING_STREAM", "TrainedPolicy", "legacy_policy_class"]

#: the sampling noise's stream, beside the episode seed: independent of the env's draws from that seed
SAMPLING_STREAM = 0x5A3D
#: the asymmetric policy's module before the package had sub-packages: models saved then name it so
LEGACY_ASYMMETRIC_MODULE = b"pps_agents.asymmetric"


def _sampling_rng(seed: int | None) -> np.random.Generator:
    """The sampling noise's generator for the episode of ``seed`` (None: before any episode)."""
    return np.random.default_rng([SAMPLING_STREAM] if seed is None else [seed, SAMPLING_STREAM])


def legacy_policy_class(model: Path) -> dict[str, Any] | None:
    """SB3's ``custom_objects`` that load a model saved when the asymmetric policy lived in
    ``pps_agents.asymmetric`` (its pickled ``policy_class`` names that module); None for any other model."""
    with zipfile.ZipFile(model) as z:
        serialised = json.loads(z.read("data")).get("policy_class", {}).get(":serialized:", "")
    if LEGACY_ASYMMETRIC_MODULE in base64.b64decode(serialised):
        return {"policy_class": AsymmetricActorCriticPolicy}
    return None


class TrainedPolicy:
    """A saved PPO run used as ``policy(obs) -> action`` on observations normalised by the run's own
    ``VecNormalize`` (loaded through SB3's API, frozen: no statistics updates). Its actions are the mean of
    its Gaussian (SB3's ``deterministic=True``) or, with ``stochastic``, a sample of it clipped to the
    action space as SB3 clips, drawn from a generator that :meth:`reset` seeds per episode. An asymmetric
    policy (``pps_agents.ppo.asymmetric``) acts in an env with the critic's entries as in training and, in one
    without them (``critic_observation=False``: what a robot senses), on its actor's entries alone, with the
    same actions."""

    #: :func:`~pps_agents.evaluation.policies.start_episode` hands :meth:`reset` each episode's seed
    seeds_its_episodes = True

    def __init__(self, run: SavedRun, env: Any, stochastic: bool = False) -> None:
        self.model = PPO.load(str(run.model), device="cpu", custom_objects=legacy_policy_class(run.model))
        self.stochastic = stochastic
        self._rng = _sampling_rng(None)
        self.normalisation: VecNormalize | None = None
        #: an asymmetric policy in an env without the critic's entries acts on the actor's entries alone
        self.actor_only = _acts_on_actor_entries(self.model.policy, env)
        if run.vecnormalize is not None and self.actor_only:
            with run.vecnormalize.open("rb") as f:  # its spaces are the critic's, wider than this env's
                self.normalisation = pickle.load(f)
        elif run.vecnormalize is not None:
            # VecNormalize.load checks the statistics against the env's spaces; the env is not stepped here
            self.normalisation = VecNormalize.load(str(run.vecnormalize), DummyVecEnv([lambda: env]))
        if self.normalisation is not None:
            self.normalisation.training = False
            self.normalisation.norm_reward = False

    def _normalised(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` normalised as in training (the leading statistics when it holds the actor's entries only)."""
        norm = self.normalisation
        if norm is None:
            return obs
        if not self.actor_only:
            return np.asarray(norm.normalize_obs(obs), dtype=np.float32)
        n, rms = obs.shape[-1], norm.obs_rms
        assert isinstance(rms, RunningMeanStd), "a Box observation has one RunningMeanStd"
        scaled = (obs - rms.mean[:n]) / np.sqrt(rms.var[:n] + norm.epsilon)
        return np.clip(scaled, -norm.clip_obs, norm.clip_obs).astype(np.float32)

    def _gaussian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The mean and standard deviation of the policy's action Gaussian at the normalised ``x``."""
        policy: Any = self.model.policy
        with torch.no_grad():
            observation = torch.as_tensor(x, dtype=torch.float32).reshape(1, -1)
            if self.actor_only:
                gaussian = policy.actor_distribution(observation).distribution
            else:
                gaussian = policy.get_distribution(policy.obs_to_tensor(x)[0]).distribution
        return gaussian.mean.numpy()[0], gaussian.stddev.numpy()[0]

    def reset(self, obs: np.ndarray, seed: int | None = None) -> None:
        """A new episode; ``seed`` (the episode's) seeds the sampling noise (no effect when deterministic)."""
        self._rng = _sampling_rng(seed)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = self._normalised(obs)
        space = self.model.action_space
        assert isinstance(space, spaces.Box)
        if not self.stochastic and not self.actor_only:
            action, _ = self.model.predict(x, deterministic=True)
            return action
        mean, std = self._gaussian(x)
        if not self.stochastic:  # as SB3's predict: the Gaussian's mean, clipped to the action space
            return np.clip(mean, space.low, space.high).astype(np.float32)
        sample = mean + std * self._rng.standard_normal(mean.shape)
        return np.clip(sample, space.low, space.high).astype(np.float32)


def _acts_on_actor_entries(policy: Any, env: Any) -> bool:
    """Whether ``policy`` is asymmetric and ``env`` observes its actor's entries only (no critic entries)."""
    size = env.observation_space.shape[0]
    return isinstance(policy, AsymmetricActorCriticPolicy) and size == policy.actor_inputs

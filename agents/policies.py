"""Policies that pps-eval runs: the scripted shape policies and saved PPO runs (pps-train or rl-zoo3).

A saved run is found from a spec: ``pretrained`` (the shipped policy, package data), a pps-train run
directory (``model.zip``, ``vecnormalize.pkl``), one of its checkpoints (``RUN@STEPS``: the policy after
STEPS env steps) or an rl-zoo3 experiment folder
(``ppo/PPS-Insert-v0_1``: ``PPS-Insert-v0.zip`` and ``PPS-Insert-v0/vecnormalize.pkl``). A run trained
with a ``residual`` section acts as its scripted policy plus its correction (``pps_agents.residual``). A trained
spec followed by ``:stochastic`` (e.g. ``pretrained:stochastic``) samples its actions from the policy's
Gaussian, seeded per episode, instead of acting with its mean.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .baselines import POLICIES
from .resources import package_path
from .train import ENV_ID, checkpoints

__all__ = [
    "CHECKPOINT_SEPARATOR",
    "EXPLORATION_ENV_KWARGS",
    "POLICY_INTERFACE",
    "PRETRAINED",
    "STOCHASTIC_SUFFIX",
    "SavedRun",
    "TrainedPolicy",
    "find_run",
    "make_policy",
    "parse_spec",
    "start_episode",
    "trained_env_kwargs",
    "trained_residual",
]

#: the shipped policy, a pps-train run directory; spec "pretrained"
PRETRAINED = package_path("pretrained")
#: after a trained-policy spec: act by sampling the policy's action distribution (as PPO does in training;
#: rl-zoo3's ``enjoy --stochastic``) instead of with its mean (SB3's ``deterministic=True``, the default)
STOCHASTIC_SUFFIX = ":stochastic"
#: between a pps-train run directory and a checkpoint's env steps: ``runs/x@300000`` (rl-zoo3's --load-checkpoint)
CHECKPOINT_SEPARATOR = "@"
#: the sampling noise's stream, beside the episode seed: independent of the env's draws from that seed
SAMPLING_STREAM = 0x5A3D


def _sampling_rng(seed: int | None) -> np.random.Generator:
    """The sampling noise's generator for the episode of ``seed`` (None: before any episode)."""
    return np.random.default_rng([SAMPLING_STREAM] if seed is None else [seed, SAMPLING_STREAM])


def parse_spec(spec: str) -> tuple[str, bool]:
    """(the spec without :data:`STOCHASTIC_SUFFIX`, whether it had it)."""
    if spec.endswith(STOCHASTIC_SUFFIX):
        return spec[: -len(STOCHASTIC_SUFFIX)], True
    return spec, False


@dataclass(frozen=True)
class SavedRun:
    """The files of a saved PPO policy: the SB3 model and, if it was trained normalised, its
    ``VecNormalize`` statistics. ``folder`` is the run directory (pps-train) or experiment folder (rl-zoo3)."""

    folder: Path
    model: Path
    vecnormalize: Path | None


def find_run(spec: str) -> SavedRun:
    """The saved run of a trained-policy spec: ``pretrained``, a pps-train run or an rl-zoo3 folder (with or
    without :data:`STOCHASTIC_SUFFIX`)."""
    spec, stochastic = parse_spec(spec)
    if stochastic and spec in POLICIES:
        raise ValueError(f"policy {spec + STOCHASTIC_SUFFIX!r}: only a trained policy acts stochastically")
    if CHECKPOINT_SEPARATOR in spec and not Path(spec).exists():
        return _find_checkpoint(spec)
    folder = PRETRAINED if spec == "pretrained" else Path(spec)
    layouts = (  # (model, statistics): pps-train, then rl-zoo3
        (folder / "model.zip", folder / "vecnormalize.pkl"),
        (folder / f"{ENV_ID}.zip", folder / ENV_ID / "vecnormalize.pkl"),
    )
    for model, stats in layouts:
        if model.exists():
            return SavedRun(folder, model, stats if stats.exists() else None)
    raise ValueError(
        f"policy {spec!r} is neither one of {list(POLICIES)}, nor 'pretrained', nor a run directory with "
        f"model.zip (pps-train) or {ENV_ID}.zip (rl-zoo3)"
    )


def _find_checkpoint(spec: str) -> SavedRun:
    """``RUN@STEPS``: pps-train run RUN's checkpoint after STEPS env steps (``checkpoints/ppo_<STEPS>_steps.zip``
    and its normalisation), evaluated with RUN's ``config.yaml`` like the run itself."""
    folder, _, steps = spec.rpartition(CHECKPOINT_SEPARATOR)
    found = checkpoints(Path(folder))
    if not steps.isdigit() or int(steps) not in found:
        raise ValueError(
            f"policy {spec!r}: STEPS in RUN{CHECKPOINT_SEPARATOR}STEPS must be one of the checkpoints in "
            f"{Path(folder) / 'checkpoints'}: {sorted(found) or 'none'}"
        )
    model, stats = found[int(steps)]
    return SavedRun(Path(folder), model, stats)


#: the env kwargs that say what a trained policy's actions mean (its interface to the robot) and, with
#: ``critic_observation``, which observation its saved networks take (``pps_agents.asymmetric``); a trained
#: policy is evaluated with its own, and under the evaluation's conditions in everything else: the
#: randomisation and the rewards it was trained with are not the task it is measured on
POLICY_INTERFACE = ("control_mode", "shape_action", "fixed_shape", "critic_observation")
#: env kwargs that only widen what training explores (random start shapes): the training evaluations
#: leave them out, as every evaluation does, so that they measure the task's own start state
EXPLORATION_ENV_KWARGS = ("start_shapes",)


def trained_env_kwargs(spec: str) -> dict[str, Any]:
    """The :data:`POLICY_INTERFACE` env kwargs a trained-policy spec was trained with (from its pps-train
    ``config.yaml``; {} for an rl-zoo3 folder or a scripted policy): an evaluation builds its env with
    them, so that, for example, a policy trained in pose control acts in pose control."""
    try:
        run = find_run(spec)
    except ValueError:
        return {}
    trained = (_pps_train_config(run) or {}).get("env_kwargs") or {}
    return {key: trained[key] for key in POLICY_INTERFACE if key in trained}


def _pps_train_config(run: SavedRun) -> dict[str, Any] | None:
    """The config a pps-train run saved (its ``config.yaml``); None for an rl-zoo3 folder and without one."""
    from .config import saved_run_config

    saved = run.folder / "config.yaml"
    if run.model.name == f"{ENV_ID}.zip" or not saved.exists():
        return None
    return saved_run_config(saved)[1]


#: rl-zoo3 names a residual run's env wrapper so in its ``env_wrapper`` hyperparameter
RESIDUAL_WRAPPER = "pps_agents.residual.ResidualWrapper"


class _ZooConfigLoader(yaml.SafeLoader):
    """Reads rl-zoo3's saved ``config.yml``, an OrderedDict in PyYAML's Python tag, as a plain dict (and
    nothing else of Python's tags)."""


_ZooConfigLoader.add_constructor(
    "tag:yaml.org,2002:python/object/apply:collections.OrderedDict",
    lambda loader, node: dict(loader.construct_sequence(node.value[0], deep=True)),  # type: ignore[arg-type]
)


def _zoo_residual(stats_folder: Path) -> dict[str, Any] | None:
    """The residual wrapper's kwargs in an rl-zoo3 experiment's ``config.yml`` (its ``env_wrapper``), or None."""
    path = stats_folder / "config.yml"
    if not path.exists():
        return None
    wrappers = (yaml.load(path.read_text(), Loader=_ZooConfigLoader) or {}).get("env_wrapper") or []
    for wrapper in wrappers if isinstance(wrappers, list) else [wrappers]:
        if isinstance(wrapper, dict) and RESIDUAL_WRAPPER in wrapper:
            return dict(wrapper[RESIDUAL_WRAPPER])
    return None


def trained_residual(spec: str) -> dict[str, Any] | None:
    """The ``residual`` section ({policy, scale}, ``pps_agents.residual``) a trained-policy spec was trained
    with: from its pps-train ``config.yaml``, or for an rl-zoo3 folder from its ``config.yml``'s
    ``env_wrapper``; None when it acts alone."""
    return _run_residual(find_run(spec))


def _run_residual(run: SavedRun) -> dict[str, Any] | None:
    """:func:`trained_residual` of a run already found."""
    if run.model.name == f"{ENV_ID}.zip":
        return _zoo_residual(run.folder / ENV_ID)
    return (_pps_train_config(run) or {}).get("residual")


class TrainedPolicy:
    """A saved PPO run used as ``policy(obs) -> action`` on observations normalised by the run's own
    ``VecNormalize`` (loaded through SB3's API, frozen: no statistics updates). Its actions are the mean of
    its Gaussian (SB3's ``deterministic=True``) or, with ``stochastic``, a sample of it clipped to the
    action space as SB3 clips, drawn from a generator that :meth:`reset` seeds per episode. An asymmetric
    policy (``pps_agents.asymmetric``) acts in an env with the critic's entries as in training and, in one
    without them (``critic_observation=False``: what a robot senses), on its actor's entries alone, with the
    same actions."""

    def __init__(self, run: SavedRun, env: Any, stochastic: bool = False) -> None:
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        self.model = PPO.load(str(run.model), device="cpu")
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
            return norm.normalize_obs(obs).astype(np.float32)
        n = obs.shape[-1]
        scaled = (obs - norm.obs_rms.mean[:n]) / np.sqrt(norm.obs_rms.var[:n] + norm.epsilon)
        return np.clip(scaled, -norm.clip_obs, norm.clip_obs).astype(np.float32)

    def _gaussian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The mean and standard deviation of the policy's action Gaussian at the normalised ``x``."""
        import torch

        policy = self.model.policy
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
    from .asymmetric import AsymmetricActorCriticPolicy

    size = env.observation_space.shape[0]
    return isinstance(policy, AsymmetricActorCriticPolicy) and size == policy.actor_inputs


def start_episode(policy: Any, obs: np.ndarray, seed: int) -> None:
    """Reset ``policy`` for the episode of ``seed`` whose first observation is ``obs``; a trained policy
    also seeds its sampling from it, so that an episode's actions do not depend on the episodes before it."""
    if isinstance(policy, TrainedPolicy):
        policy.reset(obs, seed)
    else:
        policy.reset(obs)


def make_policy(spec: str, env: Any, env_id: str = ENV_ID) -> Any:
    """A scripted policy of task ``env_id`` (:data:`~pps_agents.tasks.TASKS`) or a saved run (see
    :func:`find_run`) acting in ``env``."""
    from .tasks import task

    scripted = task(env_id)
    if spec in scripted.policies:
        return scripted.scripted(spec, env)
    run, stochastic = find_run(spec), parse_spec(spec)[1]
    residual = _run_residual(run)
    if residual is None:
        return TrainedPolicy(run, env, stochastic=stochastic)
    from .residual import ResidualPolicy, ResidualSpec

    return ResidualPolicy(run, env, ResidualSpec.from_config(residual), stochastic=stochastic)

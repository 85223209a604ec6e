"""Policies that pps-eval runs: the scripted shape policies and saved PPO runs (pps-train or rl-zoo3).

A saved run is found from a spec: ``pretrained`` (the shipped policy, package data), a pps-train run
directory (``model.zip``, ``vecnormalize.pkl``) or an rl-zoo3 experiment folder
(``ppo/PPS-Insert-v0_1``: ``PPS-Insert-v0.zip`` and ``PPS-Insert-v0/vecnormalize.pkl``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .baselines import POLICIES
from .resources import package_path
from .train import ENV_ID

__all__ = [
    "EXPLORATION_ENV_KWARGS",
    "POLICY_INTERFACE",
    "PRETRAINED",
    "SavedRun",
    "TrainedPolicy",
    "find_run",
    "make_policy",
    "trained_env_kwargs",
]

#: the shipped policy, a pps-train run directory; spec "pretrained"
PRETRAINED = package_path("pretrained")


@dataclass(frozen=True)
class SavedRun:
    """The files of a saved PPO policy: the SB3 model and, if it was trained normalised, its
    ``VecNormalize`` statistics. ``folder`` is the run directory (pps-train) or experiment folder (rl-zoo3)."""

    folder: Path
    model: Path
    vecnormalize: Path | None


def find_run(spec: str) -> SavedRun:
    """The saved run of a trained-policy spec: ``pretrained``, a pps-train run or an rl-zoo3 folder."""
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


#: the env kwargs that say what a trained policy's actions mean (its interface to the robot); a trained
#: policy is evaluated with its own, and under the evaluation's conditions in everything else: the
#: randomisation and the rewards it was trained with are not the task it is measured on
POLICY_INTERFACE = ("control_mode", "shape_action", "fixed_shape")
#: env kwargs that only widen what training explores (random start shapes): the training evaluations
#: leave them out, as every evaluation does, so that they measure the task's own start state
EXPLORATION_ENV_KWARGS = ("start_shapes",)


def trained_env_kwargs(spec: str) -> dict[str, Any]:
    """The :data:`POLICY_INTERFACE` env kwargs a trained-policy spec was trained with (from its pps-train
    ``config.yaml``; {} for an rl-zoo3 folder or a scripted policy): an evaluation builds its env with
    them, so that, for example, a policy trained in pose control acts in pose control."""
    from .config import saved_run_config

    try:
        run = find_run(spec)
    except ValueError:
        return {}
    saved = run.folder / "config.yaml"
    if run.model.name != "model.zip" or not saved.exists():
        return {}
    trained = saved_run_config(saved)[1].get("env_kwargs") or {}
    return {key: trained[key] for key in POLICY_INTERFACE if key in trained}


class TrainedPolicy:
    """A saved PPO run used as ``policy(obs) -> action``: deterministic actions on observations normalised
    by the run's own ``VecNormalize`` (loaded through SB3's API, frozen: no statistics updates)."""

    def __init__(self, run: SavedRun, env: Any) -> None:
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        self.model = PPO.load(str(run.model), device="cpu")
        self.normalisation: VecNormalize | None = None
        if run.vecnormalize is not None:
            # VecNormalize.load checks the statistics against the env's spaces; the env is not stepped here
            self.normalisation = VecNormalize.load(str(run.vecnormalize), DummyVecEnv([lambda: env]))
            self.normalisation.training = False
            self.normalisation.norm_reward = False

    def reset(self, obs: np.ndarray) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = obs if self.normalisation is None else self.normalisation.normalize_obs(obs).astype(np.float32)
        action, _ = self.model.predict(x, deterministic=True)
        return action


def make_policy(spec: str, env: Any, env_id: str = ENV_ID) -> Any:
    """A scripted policy of task ``env_id`` (:data:`~pps_agents.tasks.TASKS`) or a saved run (see
    :func:`find_run`) acting in ``env``."""
    from .tasks import task

    scripted = task(env_id)
    if spec in scripted.policies:
        return scripted.scripted(spec, env)
    return TrainedPolicy(find_run(spec), env)

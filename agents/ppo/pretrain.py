"""Behaviour-cloning warm start of a PPO policy from a scripted shape policy.

PPO from a random policy on PPS-Insert-v0, for example, learns to stay clear of the hole (contact costs force
penalties long before an insertion is ever seen). The warm start fits the actor's mean action to
demonstrations of a scripted policy (``pps_agents.scripted``) and the critic to their discounted returns,
with the observation and reward normalisation of the training ``VecNormalize`` initialised from the
same data; PPO then improves on it with the environment's reward. The log-std is left at its initial
value, so PPO still explores. Demonstration steps count towards the run's environment steps.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.vec_env import VecNormalize

from pps_gym.envs.vector import available_cpus
from pps_gym.workers import can_start_workers, spawn_pool

from ..datasets import Demonstrations
from ..tasks import task

__all__ = ["DEMO_SEED", "Demonstrations", "collect_demonstrations", "warm_start"]

#: demonstration episodes use seeds from here: disjoint from evaluation seeds
DEMO_SEED = 2_000_000


def collect_demonstrations(
    env_id: str,
    kind: str,
    episodes: int,
    seed: int = DEMO_SEED,
    env_kwargs: dict[str, Any] | None = None,
    workers: int | None = None,
) -> Demonstrations:
    """Run ``episodes`` episodes (seeds ``seed``, ``seed + 1``, ...) of task ``env_id``'s scripted policy ``kind``.

    ``workers`` processes (default: one per available CPU, at most one per 10 episodes) each run a
    contiguous block of the seeds; the blocks are joined in seed order, so the result does not depend
    on ``workers`` (every episode is fully determined by its seed).
    """
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if workers is None:
        workers = max(1, min(len(available_cpus()), episodes // 10))
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if workers > 1 and not can_start_workers("the warm start"):
        workers = 1
    blocks = np.array_split(np.arange(episodes), min(workers, episodes))
    jobs = [(env_id, kind, seed + int(b[0]), len(b), env_kwargs) for b in blocks]
    if len(jobs) == 1:
        return _run_block(jobs[0])
    with spawn_pool(len(jobs)) as pool:
        parts = list(pool.map(_run_block, jobs))
    return Demonstrations(*(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(Demonstrations)))


def _run_block(job: tuple[str, str, int, int, dict[str, Any] | None]) -> Demonstrations:
    """Episodes ``first_seed`` .. ``first_seed + episodes - 1`` of a scripted policy, in one process."""
    env_id, kind, first_seed, episodes, env_kwargs = job
    env = gym.make(env_id, **(env_kwargs or {}))
    policy = task(env_id).scripted_policy(kind, env)
    obs_l, act_l, rew_l, start_l, succ_l = [], [], [], [], []
    try:
        for ep in range(episodes):
            obs, _ = env.reset(seed=first_seed + ep)
            policy.reset(obs)
            first, done = True, False
            info: dict[str, Any] = {}
            while not done:
                action = policy(obs)
                obs_l.append(obs)
                act_l.append(action)
                start_l.append(first)
                obs, reward, terminated, truncated, info = env.step(action)
                rew_l.append(float(reward))
                first, done = False, terminated or truncated
            succ_l.append(bool(info.get("is_success", False)))
    finally:
        env.close()
    return Demonstrations(
        np.asarray(obs_l, np.float32),
        np.asarray(act_l, np.float32),
        np.asarray(rew_l),
        np.asarray(start_l),
        np.asarray(succ_l),
    )


def _targets(venv: Any, demos: Demonstrations, gamma: float) -> tuple[Any, np.ndarray]:
    """The demonstrations' observations and discounted returns as the policy sees them: normalised by ``venv``
    (a ``VecNormalize``, whose statistics they update first) or as they are."""
    obs: Any = demos.obs
    rewards = demos.rewards.copy()
    if isinstance(venv, VecNormalize):
        if venv.norm_obs:
            venv.obs_rms.update(obs.astype(np.float64))
            obs = venv.normalize_obs(obs)
        if venv.norm_reward:
            running = np.empty_like(rewards)  # the running discounted return VecNormalize tracks
            for sl in demos.episode_slices():
                acc = 0.0
                for k, r in enumerate(rewards[sl]):
                    acc = acc * venv.gamma + r
                    running[sl.start + k] = acc
            venv.ret_rms.update(running)
            rewards = np.clip(rewards / np.sqrt(venv.ret_rms.var + venv.epsilon), -venv.clip_reward, venv.clip_reward)
    returns = np.empty_like(rewards)
    for sl in demos.episode_slices():
        acc = 0.0
        for k in range(sl.stop - 1, sl.start - 1, -1):
            acc = rewards[k] + gamma * acc
            returns[k] = acc
    return obs, returns


def _fit(
    policy: Any, tensors: tuple[Any, ...], epochs: int, learning_rate: float, batch_size: int, seed: int
) -> tuple[float, float]:
    """Fit the policy's mean to the actions and its value to the returns, ``epochs`` passes of Adam; returns
    the last pass's mean actor and critic losses."""
    obs_t, act_t, ret_t = tensors
    params = [p for name, p in policy.named_parameters() if name != "log_std"]
    optimiser = torch.optim.Adam(params, lr=learning_rate)
    gen = torch.Generator().manual_seed(seed)
    actor_loss = critic_loss = float("nan")
    for _ in range(epochs):
        perm = torch.randperm(len(obs_t), generator=gen)
        a_sum = c_sum = 0.0
        for i in range(0, len(perm), batch_size):
            b = perm[i : i + batch_size]
            latent_pi, latent_vf = policy.mlp_extractor(policy.extract_features(obs_t[b]))
            la = torch.mean((policy.action_net(latent_pi) - act_t[b]) ** 2)
            lc = torch.mean((policy.value_net(latent_vf).squeeze(-1) - ret_t[b]) ** 2)
            optimiser.zero_grad()
            (la + 0.5 * lc).backward()
            optimiser.step()
            la, lc = la.detach(), lc.detach()
            a_sum += la.item() * len(b)
            c_sum += lc.item() * len(b)
        actor_loss, critic_loss = a_sum / len(perm), c_sum / len(perm)
    return actor_loss, critic_loss


def warm_start(
    model: Any,
    venv: Any,
    demos: Demonstrations,
    epochs: int,
    learning_rate: float,
    batch_size: int = 256,
    seed: int = 0,
) -> dict[str, float]:
    """Fit ``model.policy`` (SB3 PPO) to ``demos``; returns the final actor and critic losses.

    ``venv`` is the training ``VecNormalize`` (or a plain VecEnv, then no normalisation is set up).
    """
    obs, returns = _targets(venv, demos, float(model.gamma))
    tensors = tuple(torch.as_tensor(x, dtype=torch.float32) for x in (obs, demos.actions, returns))
    policy = model.policy
    policy.set_training_mode(True)
    actor_loss, critic_loss = _fit(policy, tensors, epochs, learning_rate, batch_size, seed)
    policy.set_training_mode(False)
    return {"actor_mse": actor_loss, "critic_mse": critic_loss}

"""``pps-collect``: episodes of a scripted or trained policy recorded into a Minari dataset.

``pps-collect early_switch --env-id PPS-Insert-v0 --episodes 200 --seed 8000000 --dataset
pps/insert-early_switch-v0`` runs the policy (a name ``pps-eval`` takes) on the seeds ``seed`` ..
``seed + episodes - 1`` in worker processes and writes, per episode, the observations, actions, rewards,
terminations and truncations, the step infos of :func:`~pps_agents.datasets.info_keys` and the episode's
seed, with the env's spec (``dataset.recover_environment()`` builds the same env id and kwargs) and, in the
metadata, the policy, the seeds and the code version. The env is the one the policy acts in (its policy
interface, as in ``pps-eval``) without the privileged entries a critic reads: a dataset records what the
robot senses. An existing dataset is refused unless ``--force``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import pps_gym
from pps_gym.envs import env_class
from pps_gym.extras import require
from pps_gym.workers import can_start_workers, spawn_pool

from .datasets import check_dataset_name, dataset_exists, info_keys
from .evaluation.policies import ResolvedPolicy, load_policy, policy_env_kwargs, resolve_policy, start_episode
from .tasks import task

if TYPE_CHECKING:
    from minari import MinariDataset
    from minari.data_collector.episode_buffer import EpisodeBuffer

__all__ = ["CHUNK", "collect", "dataset_env_kwargs", "main"]

minari = require("minari", "recording a dataset")
_episode_buffer = require("minari.data_collector.episode_buffer", "recording a dataset").EpisodeBuffer

#: episodes per job: the progress bar advances by one job
CHUNK = 10


def dataset_env_kwargs(policy: str | ResolvedPolicy, env_id: str) -> dict[str, Any]:
    """The env kwargs a dataset of ``policy`` records: its policy interface (a trained policy acts in the env
    it was trained in) without the privileged observation entries (``PRIVILEGED``)."""
    privileged = env_class(env_id.rpartition(":")[2]).PRIVILEGED
    return {k: v for k, v in policy_env_kwargs(policy, {}).items() if k not in privileged}


def _episode(env: gym.Env, policy: Any, seed: int, keys: tuple[str, ...]) -> EpisodeBuffer:
    """One seeded episode as Minari's buffer: observations (T + 1), actions, rewards, ends and infos (T + 1)."""
    obs, info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    observations, actions, rewards, terminations, truncations = [obs], [], [], [], []
    infos = [info]
    while True:
        action = np.asarray(policy(obs), dtype=np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        actions.append(action)
        rewards.append(float(reward))
        terminations.append(bool(terminated))
        truncations.append(bool(truncated))
        infos.append(info)
        if terminated or truncated:
            break
    return _episode_buffer(
        seed=seed,
        observations=np.asarray(observations),
        actions=np.asarray(actions),
        rewards=rewards,
        terminations=terminations,
        truncations=truncations,
        infos={key: np.asarray([float(i[key]) for i in infos]) for key in keys},
    )


def _collect_block(job: tuple[ResolvedPolicy, str, dict[str, Any], tuple[int, ...]]) -> list[EpisodeBuffer]:
    """The episodes of one job (a block of seeds), in one process."""
    resolved, env_id, env_kwargs, seeds = job
    env = gym.make(env_id, **env_kwargs)
    try:
        policy = load_policy(resolved, env)
        keys = info_keys(env_id.rpartition(":")[2])
        return [_episode(env, policy, seed, keys) for seed in seeds]
    finally:
        env.close()


def _code_version() -> str:
    """The package version and, in a git checkout, its commit (with ``-dirty`` for uncommitted changes)."""
    root = Path(__file__).resolve().parents[1]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "describe", "--always", "--dirty"], capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return f"pps_gym {pps_gym.__version__}"
    return f"pps_gym {pps_gym.__version__} (git {commit})"


def collect(
    spec: str,
    env_id: str,
    episodes: int,
    seed: int,
    dataset: str,
    workers: int = 2,
    force: bool = False,
    progress: bool = False,
) -> MinariDataset:
    """Record ``episodes`` episodes of policy ``spec`` on task ``env_id`` (seeds ``seed`` ..) into the Minari
    dataset ``dataset``, in ``workers`` processes; every argument is checked before anything is written."""
    check_dataset_name(dataset)
    policy = resolve_policy(spec, task(env_id).policies)  # named and looked up once, here
    if episodes < 1 or workers < 1:
        raise ValueError(f"episodes and workers must be >= 1, got {episodes} and {workers}")
    if dataset_exists(dataset) and not force:
        raise ValueError(f"dataset {dataset!r} exists already: choose another name, or pass --force to replace it")
    env_kwargs = dataset_env_kwargs(policy, env_id)
    env = gym.make(env_id, **env_kwargs)  # the spec the dataset records; a bad kwarg fails here
    seeds = list(range(seed, seed + episodes))
    jobs = [(policy, env_id, env_kwargs, tuple(seeds[i : i + CHUNK])) for i in range(0, episodes, CHUNK)]
    if workers > 1 and not can_start_workers("pps_agents.collect.collect"):
        workers = 1
    buffers: list[EpisodeBuffer] = []
    with tqdm(total=episodes, unit="episode", disable=not progress, desc="pps-collect") as bar:
        if workers == 1:
            for job in jobs:
                buffers += _collect_block(job)
                bar.update(len(job[3]))
        else:
            with spawn_pool(workers) as pool:
                for part in pool.map(_collect_block, jobs):
                    buffers += part
                    bar.update(len(part))
    if force and dataset_exists(dataset):
        minari.delete_dataset(dataset)
    version = _code_version()
    with warnings.catch_warnings():  # an author's e-mail: none
        warnings.filterwarnings("ignore", message="`author_email` is set to None")
        written = minari.create_dataset_from_buffers(
            dataset,
            [replace(b, id=i) for i, b in enumerate(buffers)],
            env=env,
            eval_env=env,  # a dataset's policy is measured on the task it ran in
            algorithm_name=spec,
            author="pps_gym",
            code_permalink=version,
            description=f"{episodes} episodes of {spec} on {env_id}, seeds {seed}-{seed + episodes - 1}",
        )
    written.storage.update_metadata({"policy": spec, "first_seed": seed, "code_version": version})
    env.close()
    return written


def _parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="pps-collect", description="record a policy's episodes as a Minari dataset")
    parser.add_argument("policy", help="a scripted policy of the task, 'pretrained', a run folder, RUN@STEPS, ...")
    parser.add_argument("--env-id", required=True, help="the task, e.g. PPS-Insert-v0 (MODULE:ID imports MODULE)")
    parser.add_argument("--episodes", type=int, required=True)
    parser.add_argument("--seed", type=int, required=True, help="first seed: use a block no evaluation uses")
    parser.add_argument("--dataset", required=True, help="Minari dataset id, e.g. pps/insert-early_switch-v0")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--force", action="store_true", help="replace a dataset of that name")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--log", type=Path, help="append the dataset's size and collection rate to this file")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-collect``."""
    args = _parse(argv)
    t0 = time.perf_counter()
    try:
        written = collect(
            args.policy, args.env_id, args.episodes, args.seed, args.dataset, args.workers, args.force,
            not args.no_progress,
        )  # fmt: skip
    except ValueError as exc:
        print(f"pps-collect: error: {exc}", file=sys.stderr)
        return 2
    seconds = time.perf_counter() - t0
    size = sum(p.stat().st_size for p in Path(written.storage.data_path).rglob("*") if p.is_file())
    line = (
        f"{args.dataset}: {args.policy} on {args.env_id}, seeds {args.seed}-{args.seed + args.episodes - 1}: "
        f"{written.total_episodes} episodes, {written.total_steps} steps, {size / 1e6:.1f} MB, {seconds:.0f} s with "
        f"{args.workers} workers ({written.total_steps / seconds:.0f} steps/s)"
    )
    print(f"wrote {line} at {written.storage.data_path}")
    if args.log is not None:
        with args.log.open("a") as log:
            log.write(line + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

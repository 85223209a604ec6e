"""Seeded evaluation rollouts: every policy on the same seeded episodes of a task, in worker processes.

Seeds start at ``seed`` (pps-eval's default 500000), disjoint from the training seeds (0 + worker index),
the training evaluation seeds (900000) and the demonstration seeds of the warm start (2000000 + 100000 x
seed). Each row is one episode; a contact task's rows (:class:`~pps_agents.tasks.ContactReport`) also
describe the contact phase.
"""

from __future__ import annotations

import csv
import math
from concurrent.futures import as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm import tqdm

from pps_gym.envs import env_class
from pps_gym.envs.thresholds import COMPLIANT_SHAPE, CONTACT_FORCE, STIFF_SHAPE
from pps_gym.workers import can_start_workers, spawn_pool

from ..runs import PolicySpec
from ..tasks import has_touched, shape_by_phase, task
from .policies import ResolvedPolicy, load_policy, policy_env_kwargs, resolve_policy, start_episode

__all__ = ["CHUNK", "OUTCOMES", "check_env_kwargs", "evaluate", "read_episodes", "run_episode", "write_episodes"]

#: episodes per job: the progress bar advances by one job
CHUNK = 10


@dataclass(frozen=True)
class Job:
    """Episodes of one policy on the given seeds of task ``env_id``; the first ``keep_traces`` keep their
    force/delta traces (contact tasks)."""

    policy: ResolvedPolicy
    seeds: tuple[int, ...]
    env_kwargs: dict[str, Any]
    keep_traces: int
    env_id: str


#: the env and policy of this process's last job: a worker reuses them for the next job of the same policy
_CACHED: dict[str, Any] = {}


def _env_and_policy(policy: ResolvedPolicy, env_kwargs: dict[str, Any], env_id: str) -> tuple[Any, Any]:
    # a trained policy acts in the env it was trained in (its control mode, ...), under these conditions
    env_kwargs = policy_env_kwargs(policy, env_kwargs)
    key = repr((env_id, policy.label, sorted(env_kwargs.items())))
    if _CACHED.get("key") != key:
        _close_cached()
        env = gym.make(env_id, **env_kwargs)
        _CACHED.update(key=key, env=env, policy=load_policy(policy, env))
    return _CACHED["env"], _CACHED["policy"]


def _close_cached() -> None:
    if "env" in _CACHED:
        _CACHED["env"].close()
    _CACHED.clear()


def _switches(deltas: np.ndarray) -> int:
    """Changes between stiff (delta >= STIFF_SHAPE, 40 deg) and compliant (<= COMPLIANT_SHAPE, 20 deg)
    shapes in a delta trace (rad)."""
    state = 0  # 1 stiff, -1 compliant, 0 not yet either
    switches = 0
    for value in deltas:
        new = 1 if value >= STIFF_SHAPE else (-1 if value <= COMPLIANT_SHAPE else state)
        switches += int(state != 0 and new != state)
        state = new
    return switches


#: how a contact task's episode ended (``outcome`` in episodes.csv): a success; a physics fault; a contact
#: force above the damage limit; the time limit after touching the fixture (stuck), or without touching it
OUTCOMES = ("success", "physics", "damage", "stuck", "no_contact")


def _outcome(info: dict[str, Any], touched: bool, damage_force: float) -> str:
    if info["is_success"]:
        return "success"
    if not info["physics_ok"]:
        return "physics"
    if info["peak_contact_force"] > damage_force:
        return "damage"
    return "stuck" if touched else "no_contact"


def _contact_episode(env: Any, policy: Any, spec: str, seed: int, keep_trace: bool, env_id: str) -> dict[str, Any]:
    """One seeded episode of a contact task: its contact phase (forces N, time s, deltas deg) and the
    task's metrics (unscaled, as in the info: the positioning error of PPS-Insert-v0 in m)."""
    obs, info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    forces, deltas, touched = [], [], []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        forces.append(info["contact_force"])
        deltas.append(info["delta"])
        touched.append(has_touched(info))
        if terminated or truncated:
            break
    f, d, t = np.array(forces), np.array(deltas), np.array(touched, dtype=bool)
    delta_free, delta_contact = shape_by_phase(d, t)
    return {
        "policy": spec,
        "seed": seed,
        "success": bool(info["is_success"]),
        "outcome": _outcome(info, bool(t.any()), env.unwrapped.damage_force),
        "peak_force": float(f.max()),
        "mean_contact_force": float(f[f >= CONTACT_FORCE].mean()) if (f >= CONTACT_FORCE).any() else 0.0,
        "rms_contact_force": float(np.sqrt(np.mean(f[f >= CONTACT_FORCE] ** 2))) if (f >= CONTACT_FORCE).any() else 0.0,
        **{m.key: float(info[m.key]) for m in task(env_id).metrics if m.key != "peak_contact_force"},
        "time_to_success": len(f) * env.unwrapped.dt if info["is_success"] else float("nan"),
        "delta_free": delta_free,
        "delta_contact": delta_contact,
        "switches": _switches(d),
        "trace": (f.tolist(), np.degrees(d).tolist()) if keep_trace else None,
    }


def _metric_episode(env: Any, policy: Any, spec: str, seed: int, env_id: str) -> dict[str, Any]:
    """One seeded episode: success, steps, mean delta (deg) and the task's metrics
    (:class:`~pps_gym.envs.EpisodeMetric`, scaled) from the final info."""
    obs, info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    deltas = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        deltas.append(info["delta"])
        if terminated or truncated:
            break
    row: dict[str, Any] = {"policy": spec, "seed": seed, "success": bool(info["is_success"]), "steps": len(deltas)}
    row.update({m.key: float(info[m.key]) * m.scale for m in task(env_id).metrics})
    row["mean_delta"] = float(np.degrees(np.mean(deltas)))
    row["physics_ok"] = bool(info["physics_ok"])
    row["trace"] = None
    return row


def run_episode(env: Any, policy: Any, label: str, seed: int, env_id: str, keep_trace: bool = False) -> dict[str, Any]:
    """One seeded episode of ``policy`` in ``env`` (task ``env_id``) as an episodes.csv row labelled ``label``:
    a contact task's row describes its contact phase too."""
    if task(env_id).contact_report is None:
        return _metric_episode(env, policy, label, seed, env_id)
    return _contact_episode(env, policy, label, seed, keep_trace, env_id)


def _run_job(job: Job) -> list[dict[str, Any]]:
    env, policy = _env_and_policy(job.policy, job.env_kwargs, job.env_id)
    label, seeds = job.policy.label, enumerate(job.seeds)
    return [run_episode(env, policy, label, seed, job.env_id, i < job.keep_traces) for i, seed in seeds]


def _jobs(
    policies: list[ResolvedPolicy], seeds: list[int], env_kwargs: dict[str, Any], keep_traces: int, env_id: str
) -> list[Job]:
    return [
        Job(policy, tuple(seeds[i : i + CHUNK]), env_kwargs, keep_traces if i == 0 else 0, env_id)
        for policy in policies
        for i in range(0, len(seeds), CHUNK)
    ]


def evaluate(
    env_id: str,
    specs: list[str | PolicySpec | ResolvedPolicy],
    episodes: int,
    seed: int = 500_000,
    workers: int = 2,
    env_kwargs: dict[str, Any] | None = None,
    keep_traces: int = 3,
    progress: bool = False,
) -> list[dict[str, Any]]:
    """Run every policy on the seeds ``seed .. seed + episodes - 1`` of task ``env_id`` in ``workers``
    processes, under the env kwargs ``env_kwargs`` (default conditions when None); ``progress`` shows a
    bar with an ETA. Each policy is named once (a spec: a scripted policy's name, ``pretrained``, a run folder,
    ``RUN@STEPS``, with ``:stochastic``) and looked up once, here, before any worker starts."""
    seeds = list(range(seed, seed + episodes))
    scripted = task(env_id).policies
    policies = [resolve_policy(spec, scripted) for spec in specs]
    jobs = _jobs(policies, seeds, dict(env_kwargs or {}), keep_traces, env_id)
    if workers > 1 and not can_start_workers("pps_agents.evaluate"):
        workers = 1
    rows: list[dict[str, Any]] = []
    with tqdm(total=len(policies) * episodes, unit="episode", disable=not progress, desc="pps-eval") as bar:
        if workers <= 1:
            try:
                for job in jobs:
                    rows += _run_job(job)
                    bar.update(len(job.seeds))
            finally:
                _close_cached()
        else:
            with spawn_pool(workers) as pool:
                for done in as_completed([pool.submit(_run_job, job) for job in jobs]):
                    part = done.result()
                    rows += part
                    bar.update(len(part))
    labels = [policy.label for policy in policies]
    return sorted(rows, key=lambda r: (labels.index(r["policy"]), r["seed"]))


def check_env_kwargs(env_kwargs: dict[str, Any], env_id: str) -> None:
    """Build the env once here so that a bad value is reported before any worker starts; a setting the task
    does not take is named, with the settings it takes."""
    settings = env_class(task(env_id).env_id).kwarg_names()
    unknown = [key for key in env_kwargs if key not in settings]
    if unknown:
        raise ValueError(
            f"{env_id} takes no setting {', '.join(map(repr, unknown))}; its settings: {', '.join(settings)}"
        )
    try:
        gym.make(env_id, **env_kwargs).close()
    except TypeError as exc:  # a keyword the task does not take
        raise ValueError(f"{env_id}: {exc}") from None


def write_episodes(rows: list[dict[str, Any]], path: Path) -> None:
    """The rows of :func:`evaluate` as a CSV file, one episode per line (without the traces)."""
    fields = [k for k in rows[0] if k != "trace"]
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: r[k] for k in fields})


#: the text columns of an episodes CSV; "True"/"False" columns (``success``, ...) are bools, the rest numbers
_TEXT_COLUMNS = ("policy", "outcome")
#: old column names of episodes CSVs written before, read under today's
_RENAMED_COLUMNS = {"time_to_insertion": "time_to_success"}


def read_episodes(path: Path) -> list[dict[str, Any]]:
    """The rows :func:`write_episodes` wrote, typed again: ``policy`` and ``outcome`` as text, ``success``
    and ``physics_ok`` as bools, the rest as floats (NaN where a column was empty, e.g. no contact)."""

    def typed(key: str, value: str) -> Any:
        if key in _TEXT_COLUMNS:
            return value
        if value in ("True", "False"):
            return value == "True"
        return float(value) if value != "" else math.nan

    with open(path, newline="") as fh:
        return [{_RENAMED_COLUMNS.get(k, k): typed(k, v) for k, v in row.items()} for row in csv.DictReader(fh)]

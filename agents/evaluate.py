"""Evaluate trained runs and scripted baselines on the same seeded episodes: ``pps-eval``.

``pps-eval stiff switch runs/ppo_insert_... --episodes 200 --out out/eval`` writes ``episodes.csv``,
``summary.md`` and plots (contact force and delta over time for a representative episode of each
policy; success against peak force). Seeds start at ``--seed`` (default 500000), disjoint from the
training seeds (0 + worker index), the training evaluation seeds (900000) and the demonstration seeds of
the warm start (2000000 + 100000 x seed). ``pretrained`` names the shipped policy (``pretrained/`` in this package).
"""

from __future__ import annotations

import argparse
import csv
import math
import multiprocessing as mp
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pps_gym.envs.config_io import env_overrides
from pps_gym.envs.thresholds import COMPLIANT_SHAPE, CONTACT_FORCE, STIFF_SHAPE

from .policies import PRETRAINED, TrainedPolicy, find_run, make_policy, start_episode, trained_env_kwargs
from .tasks import INSERT_ID, task

__all__ = [
    "PRETRAINED",
    "TrainedPolicy",
    "evaluate",
    "main",
    "summary",
    "check_env_kwargs",
    "targets",
    "training_steps",
    "wilson_interval",
    "write_episodes",
]

CHUNK = 10  # episodes per job: the progress bar advances by one job


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate; exactly 1 above all successes and 0 below none (the
    formula's rounding would put them a few ulps inside, so 100 % would count as below 100 %)."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return (low, high)


@dataclass(frozen=True)
class Job:
    """Episodes of one policy on the given seeds; the first ``keep_traces`` keep their force/delta traces."""

    spec: str
    seeds: tuple[int, ...]
    env_kwargs: dict[str, Any]
    keep_traces: int
    env_id: str = INSERT_ID


#: the env and policy of this process's last job: a worker reuses them for the next job of the same policy
_CACHED: dict[str, Any] = {}


def merge_env_kwargs(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` env kwargs with ``changes`` on top; a section given in both (``randomisation``, ...)
    keeps the fields ``changes`` does not set."""
    merged = dict(base)
    for key, value in changes.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = {**merged[key], **value}
        else:
            merged[key] = value
    return merged


def _env_and_policy(spec: str, env_kwargs: dict[str, Any], env_id: str) -> tuple[Any, Any]:
    # a trained policy acts in the env it was trained in (its control mode, ...), under these conditions
    env_kwargs = merge_env_kwargs(trained_env_kwargs(spec), env_kwargs)
    key = repr((env_id, spec, sorted(env_kwargs.items())))
    if _CACHED.get("key") != key:
        _close_cached()
        import gymnasium as gym

        import pps_gym  # noqa: F401

        env = gym.make(env_id, **env_kwargs)
        _CACHED.update(key=key, env=env, policy=make_policy(spec, env, env_id))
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


#: how a PPS-Insert-v0 episode ended (``outcome`` in episodes.csv): inserted; a physics fault; a contact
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


def _episode(env: Any, policy: Any, spec: str, seed: int, keep_trace: bool) -> dict[str, Any]:
    """One seeded episode's metrics (forces N, positioning error m, time s, deltas deg)."""
    obs, info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    forces, deltas, touched = [], [], []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        forces.append(info["contact_force"])
        deltas.append(info["delta"])
        touched.append(info["peak_contact_force"] >= CONTACT_FORCE)
        if terminated or truncated:
            break
    f, d, t = np.array(forces), np.array(deltas), np.array(touched)
    return {
        "policy": spec,
        "seed": seed,
        "success": bool(info["is_success"]),
        "outcome": _outcome(info, bool(t.any()), env.unwrapped.damage_force),
        "peak_force": float(f.max()),
        "mean_contact_force": float(f[f >= CONTACT_FORCE].mean()) if (f >= CONTACT_FORCE).any() else 0.0,
        "positioning_error": float(info["positioning_error"]),
        "time_to_insertion": len(f) * env.unwrapped.dt if info["is_success"] else float("nan"),
        "delta_free": float(np.degrees(d[~t].mean())) if (~t).any() else float("nan"),
        "delta_contact": float(np.degrees(d[t].mean())) if t.any() else float("nan"),
        "switches": _switches(d),
        "trace": (f.tolist(), np.degrees(d).tolist()) if keep_trace else None,
    }


def _task_episode(env: Any, policy: Any, spec: str, seed: int, env_id: str) -> dict[str, Any]:
    """One seeded episode of a task other than PPS-Insert-v0: success, steps, mean delta (deg) and the
    task's metrics (:class:`~pps_agents.tasks.Metric`) from the final info."""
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


def _run_job(job: Job) -> list[dict[str, Any]]:
    env, policy = _env_and_policy(job.spec, job.env_kwargs, job.env_id)
    if job.env_id != INSERT_ID:
        return [_task_episode(env, policy, job.spec, seed, job.env_id) for seed in job.seeds]
    return [_episode(env, policy, job.spec, seed, i < job.keep_traces) for i, seed in enumerate(job.seeds)]


def _jobs(
    specs: list[str], seeds: list[int], env_kwargs: dict[str, Any], keep_traces: int, env_id: str = INSERT_ID
) -> list[Job]:
    return [
        Job(spec, tuple(seeds[i : i + CHUNK]), env_kwargs, keep_traces if i == 0 else 0, env_id)
        for spec in specs
        for i in range(0, len(seeds), CHUNK)
    ]


def evaluate(
    specs: list[str],
    episodes: int,
    seed: int = 500_000,
    workers: int = 2,
    env_kwargs: dict[str, Any] | None = None,
    keep_traces: int = 3,
    progress: bool = False,
    env_id: str = INSERT_ID,
) -> list[dict[str, Any]]:
    """Run every policy on the seeds ``seed .. seed + episodes - 1`` of task ``env_id`` in ``workers``
    processes, under the env kwargs ``env_kwargs`` (default conditions when None); ``progress`` shows a
    bar with an ETA."""
    from tqdm import tqdm

    seeds = list(range(seed, seed + episodes))
    jobs = _jobs(specs, seeds, dict(env_kwargs or {}), keep_traces, env_id)
    rows: list[dict[str, Any]] = []
    with tqdm(total=len(specs) * episodes, unit="episode", disable=not progress, desc="pps-eval") as bar:
        if workers <= 1:
            try:
                for job in jobs:
                    rows += _run_job(job)
                    bar.update(len(job.seeds))
            finally:
                _close_cached()
        else:
            with mp.get_context("spawn").Pool(workers) as pool:
                for part in pool.imap_unordered(_run_job, jobs):
                    rows += part
                    bar.update(len(part))
    return sorted(rows, key=lambda r: (specs.index(r["policy"]), r["seed"]))


def _nanmean(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else float("nan")


def _name(spec: str, env_id: str) -> str:
    return spec if spec in task(env_id).policies else Path(spec).name


def task_summary(rows: list[dict[str, Any]], env_id: str) -> str:
    """Markdown table of a task's metrics per policy (mean over episodes), with success intervals."""
    metrics = task(env_id).metrics
    lines = [
        "| policy | episodes | success (95 % CI) | " + " | ".join(m.label for m in metrics) + " | mean delta (deg) "
        "| physics faults |",
        "|---|---|---|" + "---|" * (len(metrics) + 2),
    ]
    for spec in dict.fromkeys(r["policy"] for r in rows):
        sel = [r for r in rows if r["policy"] == spec]
        n, k = len(sel), sum(r["success"] for r in sel)
        lo, hi = wilson_interval(k, n)
        values = " | ".join(f"{np.mean([r[m.key] for r in sel]):.2f}" for m in metrics)
        faults = sum(not r["physics_ok"] for r in sel)
        lines.append(
            f"| {_name(spec, env_id)} | {n} | {k / n:.1%} ({lo:.1%}-{hi:.1%}) | {values} | "
            f"{np.mean([r['mean_delta'] for r in sel]):.1f} | {faults} |"
        )
    return "\n".join(lines)


def summary(rows: list[dict[str, Any]], env_id: str = INSERT_ID) -> str:
    """Markdown table of the metrics per policy."""
    if env_id != INSERT_ID:
        return task_summary(rows, env_id)
    lines = [
        "| policy | episodes | success (95 % CI) | mean / peak contact force (N) | free-space positioning error (mm) "
        "| time to insertion (s) | mean delta free / contact (deg) | switches | failures |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for spec in dict.fromkeys(r["policy"] for r in rows):
        sel = [r for r in rows if r["policy"] == spec]
        n, k = len(sel), sum(r["success"] for r in sel)
        lo, hi = wilson_interval(k, n)
        col = {k: np.array([r[k] for r in sel], dtype=float) for k in sel[0] if k not in ("policy", "trace", "outcome")}
        name = _name(spec, env_id)
        lines.append(
            f"| {name} | {n} | {k / n:.1%} ({lo:.1%}-{hi:.1%}) | {np.mean(col['mean_contact_force']):.1f} / "
            f"{np.mean(col['peak_force']):.1f} | {np.mean(col['positioning_error']) * 1e3:.2f} | "
            f"{_nanmean(col['time_to_insertion']):.2f} | {_nanmean(col['delta_free']):.1f} / "
            f"{_nanmean(col['delta_contact']):.1f} | {np.mean(col['switches']):.1f} | {_failures(sel)} |"
        )
    return "\n".join(lines) + "\n\n" + FAILURES_NOTE


FAILURES_NOTE = (
    "Failures: how the failed episodes ended (stuck: the time limit after touching the fixture; "
    "no_contact: without touching it; damage: a contact force above the limit; physics: a physics fault)."
)


def _failures(rows: list[dict[str, Any]]) -> str:
    """The failed episodes' outcomes, e.g. ``stuck 5, damage 1`` (``-`` when none failed)."""
    counts = {o: sum(r.get("outcome") == o for r in rows) for o in OUTCOMES[1:]}
    return ", ".join(f"{o} {n}" for o, n in counts.items() if n) or "-"


def training_steps(spec: str) -> tuple[int, int]:
    """(demonstration steps, PPO steps) a saved run (a trained-policy spec) was trained with."""
    import json
    import zipfile

    from .pretrain import demo_steps

    run = find_run(spec)
    with zipfile.ZipFile(run.model) as z:  # SB3's "data" entry holds num_timesteps
        ppo = int(json.loads(z.read("data"))["num_timesteps"])
    return demo_steps(run.folder), ppo


def _policy_stats(rows: list[dict[str, Any]], spec: str) -> dict[str, float]:
    sel = [r for r in rows if r["policy"] == spec]
    return {
        "n": len(sel),
        "success": float(np.mean([r["success"] for r in sel])),
        "peak": float(np.mean([r["peak_force"] for r in sel])),
        "free": _nanmean(np.array([r["delta_free"] for r in sel], dtype=float)),
        "contact": _nanmean(np.array([r["delta_contact"] for r in sel], dtype=float)),
    }


#: the shipped-policy targets of the learning issue
TARGET_SUCCESS = 0.97
TARGET_FORCE_RATIO = 0.5  # of stiff's mean peak contact force
TARGET_DELTA_FREE = 40.0  # deg, at least
TARGET_DELTA_CONTACT = 15.0  # deg, at most


TARGET_BUDGET = 2_000_000  # environment steps, demonstrations and a fine-tuned policy's source included


def source_steps(spec: str) -> int | None:
    """The environment steps of the policy a fine-tuned run started from (its ``init_from.yaml``): 0 for
    a run that was not fine-tuned, None when the record does not say."""
    from .train import INIT_RECORD

    record = find_run(spec).folder / INIT_RECORD
    if not record.exists():
        return 0
    import yaml

    steps = (yaml.safe_load(record.read_text()) or {}).get("source_env_steps")
    return None if steps is None else int(steps)


def _budget_check(trained: str, demo: int, ppo: int) -> tuple[str, bool]:
    source = source_steps(trained)
    text = f"trained within {TARGET_BUDGET / 1e6:g} M environment steps: {demo:,} demonstration + {ppo:,} PPO"
    if source is None:
        return text + ", fine-tuned from a policy whose steps init_from.yaml does not record", False
    if source:
        text += f" + {source:,} of the policy it was fine-tuned from"
    return text, demo + ppo + source <= TARGET_BUDGET


def targets(rows: list[dict[str, Any]], trained: str) -> str:
    """Markdown checklist of the shipped-policy targets for ``trained``: success, peak force against
    ``stiff``'s, at least as good as the best scripted policy in ``rows`` on success and on peak force
    (each against the best on that measure), and visible shape switching."""
    t, stiff = _policy_stats(rows, trained), _policy_stats(rows, "stiff")
    scripted = {p: _policy_stats(rows, p) for p in task(INSERT_ID).policies if any(r["policy"] == p for r in rows)}
    best_success = max(scripted, key=lambda p: scripted[p]["success"])
    best_force = min(scripted, key=lambda p: scripted[p]["peak"])
    demo, ppo = training_steps(trained)
    checks = [
        (f"success >= {TARGET_SUCCESS:.0%}: {t['success']:.1%}", t["success"] >= TARGET_SUCCESS),
        (
            f"mean peak contact force <= {TARGET_FORCE_RATIO:.0%} of stiff's: {t['peak']:.1f} N vs "
            f"{TARGET_FORCE_RATIO * stiff['peak']:.1f} N ({t['peak'] / stiff['peak']:.0%} of {stiff['peak']:.1f} N)",
            t["peak"] <= TARGET_FORCE_RATIO * stiff["peak"],
        ),
        (
            f"success at least the best scripted policy's ({best_success}): {t['success']:.1%} vs "
            f"{scripted[best_success]['success']:.1%}",
            t["success"] >= scripted[best_success]["success"],
        ),
        (
            f"peak force at most the best scripted policy's ({best_force}): {t['peak']:.1f} N vs "
            f"{scripted[best_force]['peak']:.1f} N",
            t["peak"] <= scripted[best_force]["peak"],
        ),
        (f"free-space mean delta >= {TARGET_DELTA_FREE:.0f} deg: {t['free']:.1f} deg", t["free"] >= TARGET_DELTA_FREE),
        (
            f"contact mean delta <= {TARGET_DELTA_CONTACT:.0f} deg: {t['contact']:.1f} deg",
            t["contact"] <= TARGET_DELTA_CONTACT,
        ),
        _budget_check(trained, demo, ppo),
    ]
    lines = [f"Targets for `{trained}` on {int(t['n'])} episodes:", ""]
    lines += [f"- [{'x' if ok else ' '}] {text}{'' if ok else ' (missed)'}" for text, ok in checks]
    return "\n".join(lines)


def _plots(rows: list[dict[str, Any]], out: Path, dt: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    specs = list(dict.fromkeys(r["policy"] for r in rows))
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), dpi=100, sharex=True)
    for i, spec in enumerate(specs):
        traced = [r for r in rows if r["policy"] == spec and r["trace"] is not None]
        rep = next((r for r in traced if r["success"]), traced[0] if traced else None)
        if rep is None:
            continue
        force, delta = rep["trace"]
        t = np.arange(1, len(force) + 1) * dt
        label = _name(spec, INSERT_ID)
        axes[0].plot(t, force, color=f"C{i}", label=f"{label} (seed {rep['seed']})")
        axes[1].plot(t, delta, color=f"C{i}")
    axes[0].set_ylabel("contact force (N)")
    axes[1].set_ylabel("delta (deg)")
    axes[1].set_xlabel("time (s)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "traces.png")
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(5.5, 4), dpi=100)
    for i, spec in enumerate(specs):
        sel = [r for r in rows if r["policy"] == spec]
        rate = np.mean([r["success"] for r in sel])
        force = np.mean([r["peak_force"] for r in sel])
        ax.scatter(force, rate, color=f"C{i}", s=40, label=_name(spec, INSERT_ID))
    ax.set_xlabel("mean peak contact force (N)")
    ax.set_ylabel("success rate")
    ax.set_ylim(0, 1.05)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "success_vs_force.png")
    plt.close(fig)


def conditions(env_kwargs: dict[str, Any]) -> str:
    """One line naming the conditions an evaluation ran under (its ``--env-set`` items)."""
    if not env_kwargs:
        return "default conditions"
    items = []
    for key, value in env_kwargs.items():
        if isinstance(value, dict):
            items += [f"{key}.{field}={v!r}" for field, v in value.items()]
        else:
            items.append(f"{key}={value!r}")
    return "conditions changed from the defaults: " + ", ".join(items)


def _parse(argv: list[str] | None) -> tuple[argparse.Namespace, dict[str, Any]]:
    parser = argparse.ArgumentParser(prog="pps-eval", description="evaluate shape policies on a PPS task")
    parser.add_argument(
        "policies",
        nargs="+",
        help="the task's scripted policies (PPS-Insert-v0: stiff, compliant, switch, early_switch; PPS-Flush-v0: "
        "stiff, compliant, switch, stiff_active; PPS-Track-v0: stiff, compliant), 'pretrained' (the shipped "
        "PPS-Insert-v0 policy), pps-train "
        "run directories, their checkpoints (RUN@STEPS, e.g. runs/ppo_insert@300000) and rl-zoo3 experiment folders; "
        "any trained policy with ':stochastic' samples its actions",
    )
    parser.add_argument("--env-id", default=INSERT_ID, help=f"the task (default {INSERT_ID})")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=500_000, help="first seed (default 500000)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/eval"))
    parser.add_argument(
        "--env-set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change a condition: an env kwarg or section field, e.g. clearance=3e-4, randomisation.friction=[0.4,0.6]",
    )
    parser.add_argument("--video", action="store_true", help="record one episode per policy (640x480, mp4)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.workers < 1:
        parser.error("--episodes and --workers must be >= 1")
    try:
        spec_of_task = task(args.env_id)
        for spec in args.policies:
            if spec not in spec_of_task.policies:
                find_run(spec)
        env_kwargs = env_overrides(args.env_set)
        check_env_kwargs(env_kwargs, args.env_id)
    except ValueError as exc:
        parser.error(str(exc))
    return args, env_kwargs


def check_env_kwargs(env_kwargs: dict[str, Any], env_id: str) -> None:
    """Build the env once here so that a bad value is reported before any worker starts."""
    import gymnasium as gym

    import pps_gym  # noqa: F401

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


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-eval``."""
    args, env_kwargs = _parse(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    env_id = args.env_id
    rows = evaluate(
        args.policies,
        args.episodes,
        args.seed,
        args.workers,
        env_kwargs=env_kwargs,
        progress=not args.no_progress,
        env_id=env_id,
    )
    write_episodes(rows, args.out / "episodes.csv")
    table = f"{env_id}: {args.episodes} episodes per policy, seeds {args.seed}-{args.seed + args.episodes - 1}; "
    table += conditions(env_kwargs) + ".\n\n" + summary(rows, env_id)
    trained = [p for p in args.policies if p not in task(env_id).policies]
    if env_id == INSERT_ID and trained and {"stiff", "switch"} <= set(args.policies):
        table += "\n\n" + "\n\n".join(targets(rows, spec) for spec in trained)
    command = " ".join(["pps-eval", *(argv if argv is not None else sys.argv[1:])])
    figures = "![traces](traces.png) ![success vs force](success_vs_force.png)\n" if env_id == INSERT_ID else ""
    (args.out / "summary.md").write_text(f"# {env_id} evaluation\n\n`{command}`\n\n{table}\n\n{figures}")
    if env_id == INSERT_ID:
        _plots(rows, args.out, 0.04)
    if args.video and env_id == INSERT_ID:
        from .media import record_video

        for spec in args.policies:
            record_video(spec, args.seed, args.out / "videos", env_kwargs)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Evaluate trained runs and scripted baselines on the same seeded episodes: ``pps-eval``.

``pps-eval stiff switch runs/ppo_insert_... --episodes 200 --out out/eval`` writes ``episodes.csv``,
``summary.md`` and plots (contact force and delta over time for a representative episode of each
policy; success against peak force). Seeds start at ``--seed`` (default 500000), disjoint from the
training seeds (0 + worker index), the training evaluation seeds (900000) and the demonstration seeds of
the warm start (2000000 + 100000 x seed). ``pretrained`` names the shipped policy (``agents/pretrained``).
"""

from __future__ import annotations

import argparse
import csv
import math
import multiprocessing as mp
import pickle
import sys
from pathlib import Path
from typing import Any

import numpy as np

from .baselines import POLICIES, ScriptedPolicy

__all__ = ["evaluate", "main", "wilson_interval", "TrainedPolicy", "targets", "training_steps"]

#: the shipped policy, a run directory (model.zip, vecnormalize.pkl, config.yaml, ...); spec "pretrained"
PRETRAINED = Path(__file__).resolve().parent / "pretrained"
FREE_MAX_DELTA = math.radians(40.0)  # a shape above this counts as stiff, below COMPLIANT_MAX as compliant
COMPLIANT_MAX = math.radians(20.0)


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


class TrainedPolicy:
    """A saved PPO run used as ``policy(obs) -> action`` (deterministic, with its normalisation)."""

    def __init__(self, run: Path) -> None:
        from stable_baselines3 import PPO

        self.model = PPO.load(str(run / "model.zip"), device="cpu")
        self.norm = None
        stats = run / "vecnormalize.pkl"
        if stats.exists():
            with open(stats, "rb") as fh:
                vn = pickle.load(fh)
            self.norm = (vn.obs_rms.mean, np.sqrt(vn.obs_rms.var + vn.epsilon), vn.clip_obs) if vn.norm_obs else None

    def reset(self, obs: np.ndarray) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = obs
        if self.norm is not None:
            mean, std, clip = self.norm
            x = np.clip((obs - mean) / std, -clip, clip).astype(np.float32)
        action, _ = self.model.predict(x, deterministic=True)
        return action


def run_dir(spec: str) -> Path:
    """The run directory of a trained-policy spec: ``pretrained`` (the shipped policy) or a path."""
    run = PRETRAINED if spec == "pretrained" else Path(spec)
    if not (run / "model.zip").exists():
        raise ValueError(
            f"policy {spec!r} is neither one of {POLICIES}, nor 'pretrained', nor a run directory with model.zip"
        )
    return run


def _make_policy(spec: str, env: Any) -> Any:
    if spec in POLICIES:
        return ScriptedPolicy(spec, env)
    return TrainedPolicy(run_dir(spec))


def _episodes(job: tuple[str, list[int], dict[str, Any], int]) -> list[dict[str, Any]]:
    spec, seeds, env_kwargs, keep_traces = job
    import gymnasium as gym

    import pps_gym  # noqa: F401

    env = gym.make("PPS-Insert-v0", **env_kwargs)
    policy = _make_policy(spec, env)
    dt = env.unwrapped.robot.dt
    rows = []
    for i, seed in enumerate(seeds):
        obs, info = env.reset(seed=seed)
        policy.reset(obs)
        forces, deltas, touched = [], [], []
        while True:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            forces.append(info["contact_force"])
            deltas.append(info["delta"])
            touched.append(info["peak_contact_force"] >= 0.5)
            if terminated or truncated:
                break
        f, d, t = np.array(forces), np.array(deltas), np.array(touched)
        state = 0  # 1 stiff, -1 compliant: count the changes between the two
        switches = 0
        for value in d:
            new = 1 if value >= FREE_MAX_DELTA else (-1 if value <= COMPLIANT_MAX else state)
            switches += int(state != 0 and new != state)
            state = new
        rows.append(
            {
                "policy": spec,
                "seed": seed,
                "success": bool(info["is_success"]),
                "peak_force": float(f.max()),
                "mean_contact_force": float(f[f >= 0.5].mean()) if (f >= 0.5).any() else 0.0,
                "positioning_error": float(info["positioning_error"]),
                "time_to_insertion": len(f) * dt if info["is_success"] else float("nan"),
                "delta_free": float(np.degrees(d[~t].mean())) if (~t).any() else float("nan"),
                "delta_contact": float(np.degrees(d[t].mean())) if t.any() else float("nan"),
                "switches": switches,
                "trace": (f.tolist(), np.degrees(d).tolist()) if i < keep_traces else None,
            }
        )
    env.close()
    return rows


def evaluate(
    specs: list[str],
    episodes: int,
    seed: int = 500_000,
    workers: int = 2,
    env_kwargs: dict[str, Any] | None = None,
    keep_traces: int = 3,
) -> list[dict[str, Any]]:
    """Run every policy on the seeds ``seed .. seed + episodes - 1``, in ``workers`` processes."""
    seeds = list(range(seed, seed + episodes))
    chunks = max(1, workers)
    jobs = []
    for spec in specs:
        for k in range(chunks):
            part = seeds[k::chunks]
            if part:
                jobs.append((spec, part, env_kwargs or {}, keep_traces if k == 0 else 0))
    if workers <= 1:
        results = [_episodes(j) for j in jobs]
    else:
        with mp.get_context("spawn").Pool(workers) as pool:
            results = pool.map(_episodes, jobs)
    rows = [r for part in results for r in part]
    return sorted(rows, key=lambda r: (specs.index(r["policy"]), r["seed"]))


def _nanmean(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else float("nan")


def summary(rows: list[dict[str, Any]]) -> str:
    """Markdown table of the metrics per policy."""
    lines = [
        "| policy | episodes | success (95 % CI) | mean / peak contact force (N) | free-space positioning error (mm) "
        "| time to insertion (s) | mean delta free / contact (deg) | switches |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for spec in dict.fromkeys(r["policy"] for r in rows):
        sel = [r for r in rows if r["policy"] == spec]
        n, k = len(sel), sum(r["success"] for r in sel)
        lo, hi = wilson_interval(k, n)
        col = {key: np.array([r[key] for r in sel], dtype=float) for key in sel[0] if key not in ("policy", "trace")}
        name = Path(spec).name if spec not in POLICIES else spec
        lines.append(
            f"| {name} | {n} | {k / n:.1%} ({lo:.1%}-{hi:.1%}) | {np.mean(col['mean_contact_force']):.1f} / "
            f"{np.mean(col['peak_force']):.1f} | {np.mean(col['positioning_error']) * 1e3:.2f} | "
            f"{_nanmean(col['time_to_insertion']):.2f} | {_nanmean(col['delta_free']):.1f} / "
            f"{_nanmean(col['delta_contact']):.1f} | {np.mean(col['switches']):.1f} |"
        )
    return "\n".join(lines)


def training_steps(run: Path) -> tuple[int, int]:
    """(demonstration steps, PPO steps) a saved run was trained with."""
    import json
    import zipfile

    from .pretrain import demo_steps

    with zipfile.ZipFile(run / "model.zip") as z:  # SB3's "data" entry holds num_timesteps
        ppo = int(json.loads(z.read("data"))["num_timesteps"])
    return demo_steps(run), ppo


def targets(rows: list[dict[str, Any]], trained: str) -> str:
    """Markdown checklist of the shipped-policy targets for ``trained`` against ``stiff`` and ``switch``."""

    def stats(spec: str) -> dict[str, float]:
        sel = [r for r in rows if r["policy"] == spec]
        return {
            "n": len(sel),
            "success": float(np.mean([r["success"] for r in sel])),
            "peak": float(np.mean([r["peak_force"] for r in sel])),
            "free": _nanmean(np.array([r["delta_free"] for r in sel], dtype=float)),
            "contact": _nanmean(np.array([r["delta_contact"] for r in sel], dtype=float)),
        }

    t, stiff, switch = stats(trained), stats("stiff"), stats("switch")
    demo, ppo = training_steps(run_dir(trained))
    checks = [
        (f"success >= 90 %: {t['success']:.1%}", t["success"] >= 0.9),
        (
            f"mean peak contact force <= 50 % of stiff's: {t['peak']:.1f} N vs {0.5 * stiff['peak']:.1f} N "
            f"({t['peak'] / stiff['peak']:.0%} of {stiff['peak']:.1f} N)",
            t["peak"] <= 0.5 * stiff["peak"],
        ),
        (
            f"success at least switch's: {t['success']:.1%} vs {switch['success']:.1%}",
            t["success"] >= switch["success"],
        ),
        (f"peak force at most switch's: {t['peak']:.1f} N vs {switch['peak']:.1f} N", t["peak"] <= switch["peak"]),
        (f"free-space mean delta >= 40 deg: {t['free']:.1f} deg", t["free"] >= 40.0),
        (f"contact mean delta <= 15 deg: {t['contact']:.1f} deg", t["contact"] <= 15.0),
        (f"trained within 2 M environment steps: {demo:,} demonstration + {ppo:,} PPO", demo + ppo <= 2_000_000),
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
        label = Path(spec).name if spec not in POLICIES else spec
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
        ax.scatter(force, rate, color=f"C{i}", s=40, label=Path(spec).name if spec not in POLICIES else spec)
    ax.set_xlabel("mean peak contact force (N)")
    ax.set_ylabel("success rate")
    ax.set_ylim(0, 1.05)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "success_vs_force.png")
    plt.close(fig)


def _video(spec: str, seed: int, out: Path, env_kwargs: dict[str, Any]) -> None:
    import gymnasium as gym

    import pps_gym  # noqa: F401

    env = gym.wrappers.RecordVideo(
        gym.make("PPS-Insert-v0", render_mode="rgb_array", **env_kwargs),
        str(out / "videos"),
        name_prefix=Path(spec).name,
        disable_logger=True,
    )
    policy = _make_policy(spec, env)
    obs, _ = env.reset(seed=seed)
    policy.reset(obs)
    while True:
        obs, _, terminated, truncated, _ = env.step(policy(obs))
        if terminated or truncated:
            break
    env.close()


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-eval``."""
    parser = argparse.ArgumentParser(prog="pps-eval", description="evaluate shape policies on PPS-Insert-v0")
    parser.add_argument(
        "policies", nargs="+", help=f"any of {list(POLICIES)}, 'pretrained' (the shipped policy) and run directories"
    )
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=500_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/eval"))
    parser.add_argument("--video", action="store_true", help="record one episode per policy")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.workers < 1:
        parser.error("--episodes and --workers must be >= 1")
    for spec in args.policies:
        if spec not in POLICIES:
            try:
                run_dir(spec)
            except ValueError as exc:
                parser.error(str(exc))
    args.out.mkdir(parents=True, exist_ok=True)
    rows = evaluate(args.policies, args.episodes, args.seed, args.workers)
    fields = [k for k in rows[0] if k != "trace"]
    with open(args.out / "episodes.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: r[k] for k in fields})
    table = summary(rows)
    trained = [p for p in args.policies if p not in POLICIES]
    if trained and {"stiff", "switch"} <= set(args.policies):
        table += "\n\n" + "\n\n".join(targets(rows, spec) for spec in trained)
    (args.out / "summary.md").write_text(
        f"# PPS-Insert-v0 evaluation\n\n`pps-eval {' '.join(args.policies)} --episodes {args.episodes} "
        f"--seed {args.seed}`\n\n{table}\n\n![traces](traces.png) ![success vs force](success_vs_force.png)\n"
    )
    _plots(rows, args.out, 0.04)
    if args.video:
        for spec in args.policies:
            _video(spec, args.seed, args.out, {})
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())

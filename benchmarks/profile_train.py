"""Where the time of a PPO training run goes: ``python -m benchmarks.profile_train``.

Runs a short ``pps-train`` run (the default config with a short warm start of 30 demonstration
episodes, so that PPO collects insertion attempts as in ``make train``, not the hovering of a random
policy; 16 384 PPO steps, two evaluations) and splits its wall time into

- start-up: building the envs and workers, the model (and the warm start, if the config has one);
- env physics: ``PPSSim.step`` inside the training workers (per worker process: the mean over them
  of the time each spent on its envs);
- env overhead: the rest of the workers' ``step`` and ``reset`` (actions, sensing, task, Monitor);
- policy inference: the policy's forward pass during collection, in the main process;
- vector env: the rest of collection: pipes, waiting for the slower worker, VecNormalize, buffers;
- PPO updates: ``PPO.train`` between rollouts;
- evaluation: the evaluation callback (its own workers);
- other: checkpoints, logging and saving at the end.

Times come from clocks inside the workers (a wrapper around each env) and from callbacks in the main
process; nothing is sampled. The figures print as a table.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
from pps_agents.ppo.config import DEFAULT_CONFIG, apply_overrides, load_train_config
from pps_agents.ppo.train import learn, prepare
from stable_baselines3.common.callbacks import BaseCallback

from pps_gym.envs.vector import available_cpus

__all__ = ["PhaseClock", "StepClock", "TrainingProfile", "profile"]


class StepClock(gym.Wrapper):
    """Times ``step`` and ``reset`` of the wrapped env and the physics inside them (``PPSSim.step``).

    ``clock()`` returns (physics seconds, step-and-reset seconds, steps) since the env was made.
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.physics_s = self.env_s = 0.0
        self.steps = 0
        sim = env.unwrapped.robot.sim  # type: ignore[attr-defined]
        physics = sim.step

        def timed_physics(n: int = 1) -> None:
            t0 = time.perf_counter()
            physics(n)
            self.physics_s += time.perf_counter() - t0

        sim.step = timed_physics  # an instance attribute: control_step calls self.step

    def step(self, action: Any) -> Any:
        t0 = time.perf_counter()
        out = self.env.step(action)
        self.env_s += time.perf_counter() - t0
        self.steps += 1
        return out

    def reset(self, **kwargs: Any) -> Any:
        t0 = time.perf_counter()
        out = self.env.reset(**kwargs)
        self.env_s += time.perf_counter() - t0
        return out

    def clock(self) -> tuple[float, float, int]:
        return self.physics_s, self.env_s, self.steps


class PhaseClock(BaseCallback):
    """Wall time of rollout collection, of the PPO updates between rollouts, and of the policy's
    forward passes during collection (main process)."""

    def __init__(self) -> None:
        super().__init__()
        self.collection_s = self.update_s = self.inference_s = 0.0
        self._rollout_start = self._rollout_end = 0.0

    def _on_training_start(self) -> None:
        policy = self.model.policy
        forward = policy.forward

        def timed_forward(*args: Any, **kwargs: Any) -> Any:
            t0 = time.perf_counter()
            out = forward(*args, **kwargs)
            self.inference_s += time.perf_counter() - t0
            return out

        policy.forward = timed_forward  # nn.Module.__call__ looks forward up on the instance

    def _on_rollout_start(self) -> None:
        now = time.perf_counter()
        if self._rollout_end:
            self.update_s += now - self._rollout_end
        self._rollout_start = now

    def _on_rollout_end(self) -> None:
        self._rollout_end = time.perf_counter()
        self.collection_s += self._rollout_end - self._rollout_start

    def _on_training_end(self) -> None:
        self.update_s += time.perf_counter() - self._rollout_end

    def _on_step(self) -> bool:
        return True


@dataclass(frozen=True)
class TrainingProfile:
    """Seconds per phase of one training run (see the module docstring) and its env steps."""

    startup: float
    physics: float
    env_overhead: float
    inference: float
    vector_env: float
    updates: float
    evaluation: float
    other: float
    total: float
    env_steps: int

    @property
    def train_steps_per_s(self) -> float:
        """Env steps per second of collection plus updates (no start-up, evaluation or saving)."""
        return self.env_steps / (self.total - self.startup - self.evaluation - self.other)

    def table(self) -> str:
        rows = [
            ("start-up (envs, workers, model, warm start)", self.startup),
            ("env physics (PPSSim.step, per worker process)", self.physics),
            ("env overhead (rest of step and reset, per worker process)", self.env_overhead),
            ("policy inference during collection", self.inference),
            ("vector env (IPC, lockstep wait, VecNormalize, buffers)", self.vector_env),
            ("PPO updates", self.updates),
            ("evaluation", self.evaluation),
            ("other (checkpoints, logging, saving)", self.other),
        ]
        # a long run's start-up is a small part of it: the shares past it are what a long run spends
        running = self.total - self.startup
        lines = ["| phase | s | share | share past the start-up |", "|---|---|---|---|"]
        for i, (name, sec) in enumerate(rows):
            past = "-" if i == 0 else f"{100 * sec / running:.1f} %"
            lines.append(f"| {name} | {sec:.1f} | {100 * sec / self.total:.1f} % | {past} |")
        lines.append(f"| total | {self.total:.1f} | 100 % | 100 % |")
        return "\n".join(lines)


class _WorkerClocks(BaseCallback):
    """Reads every training worker's ``StepClock`` at the start and end of training (before the
    workers close); ``deltas`` are the differences, one (physics s, env s, steps) per worker."""

    def __init__(self) -> None:
        super().__init__()
        self.deltas: list[tuple[float, ...]] = []
        self._start: list[tuple[float, ...]] = []

    def _on_training_start(self) -> None:
        self._start = self.training_env.env_method("clock")

    def _on_training_end(self) -> None:
        end = self.training_env.env_method("clock")
        self.deltas = [
            tuple(b - a for a, b in zip(c0, c1, strict=True)) for c0, c1 in zip(self._start, end, strict=True)
        ]

    def _on_step(self) -> bool:
        return True


def _env_groups(venv: Any) -> list[list[int]]:
    """Env indices per stepping process: the groups of ``PinnedSubprocVecEnv``, one env per process
    for SB3's ``SubprocVecEnv``, all envs in the main process for ``DummyVecEnv``."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    base = venv.unwrapped
    if hasattr(base, "groups"):
        return base.groups
    if isinstance(base, DummyVecEnv):
        return [list(range(base.num_envs))]
    return [[i] for i in range(base.num_envs)]


def _per_process(deltas: list[tuple[float, ...]], groups: list[list[int]]) -> tuple[float, float]:
    """Mean over the stepping processes of their summed (physics s, env s)."""
    sums = [[sum(deltas[i][k] for i in group) for k in (0, 1)] for group in groups]
    return sum(s[0] for s in sums) / len(sums), sum(s[1] for s in sums) / len(sums)


def profile(overrides: list[str], seed: int = 0) -> TrainingProfile:
    """Train with the default config plus ``overrides`` in a temporary folder; where the time went."""
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        prepared = prepare(
            apply_overrides(load_train_config(DEFAULT_CONFIG), overrides), Path(tmp), seed, env_wrapper=StepClock
        )
        startup = time.perf_counter() - t0
        steps_before = prepared.model.num_timesteps
        phases, workers = PhaseClock(), _WorkerClocks()
        learn(prepared, progress_bar=False, extra_callbacks=[phases, workers])
        total = time.perf_counter() - t0
    physics, env_time = _per_process(workers.deltas, _env_groups(prepared.venv))
    evaluation = prepared.eval_callback.eval_seconds
    return TrainingProfile(
        startup=startup,
        physics=physics,
        env_overhead=env_time - physics,
        inference=phases.inference_s,
        vector_env=phases.collection_s - evaluation - env_time - phases.inference_s,
        updates=phases.update_s,
        evaluation=evaluation,
        other=total - startup - phases.collection_s - phases.update_s,
        total=total,
        env_steps=prepared.model.num_timesteps - steps_before,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.profile_train", description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=16384, help="PPO env steps (default 16384)")
    parser.add_argument("--demo-episodes", type=int, default=30, help="warm-start episodes (0: no warm start)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config key")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--out", type=Path, help="also write the report to this file (make profile-train: docs/benchmarks)"
    )
    args = parser.parse_args(argv)
    if args.steps < 2:
        parser.error(f"--steps must be at least 2 (two evaluations in the run), got {args.steps}")
    overrides = [f"n_timesteps={args.steps}", f"eval_freq={args.steps // 2}", "eval_episodes=10"]
    warm = [f"pretrain.episodes={args.demo_episodes}"] if args.demo_episodes > 0 else ["pretrain=null"]
    overrides += [f"checkpoint_freq={args.steps}", *warm, *args.set]
    prof = profile(overrides, args.seed)
    command = " ".join(["python -m benchmarks.profile_train", *(argv if argv is not None else sys.argv[1:])])
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    report = "\n".join(
        [
            f"{command}, {stamp}; {len(available_cpus())} CPUs",
            f"{prof.env_steps} PPO env steps; overrides: {' '.join(overrides)}\n",
            prof.table(),
            f"\ntraining env steps/s (collection + updates): {prof.train_steps_per_s:,.0f}",
            f"env steps/s over the whole run: {prof.env_steps / prof.total:,.0f}",
        ]
    )
    print(report)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(report + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

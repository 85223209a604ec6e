"""The env-step rate of each engine on the same episodes, as a ratio measured in the same run
(``python -m benchmarks.bench_engines``; in ``make bench``).

Target: MuJoCo at least 3x PyBullet's env steps/s on PPS-Insert-v0. Each round steps both engines' envs
through the same seeded episodes under the scripted ``switch`` policy (free space, then contact), one engine
after the other; the ratio is the median of the per-round ratios. The bare physics of one env step (the
engine's own steps, no env) is timed beside it, to show how much of the step is the env's Python.
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np
from pps_agents.tasks import task

import pps_gym  # noqa: F401

ENV_ID = "PPS-Insert-v0"
ENGINES = ("pybullet", "mujoco")
TARGET = 3.0


def episode_rate(env: gym.Env, seeds: range) -> float:
    """Env steps/s over the episodes ``seeds`` under the scripted ``switch`` policy (the time of ``env.step``
    alone: the policy's own computation is left out)."""
    policy = task(ENV_ID).scripted_policy("switch", env)
    steps, seconds = 0, 0.0
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        policy.reset(obs)
        done = False
        while not done:
            action = policy(obs)
            t0 = time.perf_counter()  # the env's step alone, not the policy's
            obs, _, terminated, truncated, _ = env.step(action)
            seconds += time.perf_counter() - t0
            steps += 1
            done = terminated or truncated
    return steps / seconds


def physics_rate(env: gym.Env, n: int = 200) -> float:
    """Env-step equivalents/s of the engine's bare physics (a control step, nothing else), at home."""
    env.reset(seed=0)
    sim = env.unwrapped.robot.sim
    t0 = time.perf_counter()
    for _ in range(n):
        sim.control_step()
    return n / (time.perf_counter() - t0)


def run(rounds: int = 5, episodes: int = 4) -> dict[str, float]:
    """Measure and print the figures."""
    envs = {engine: gym.make(ENV_ID, engine=engine) for engine in ENGINES}
    rates: dict[str, list[float]] = {engine: [] for engine in ENGINES}
    bare: dict[str, list[float]] = {engine: [] for engine in ENGINES}
    for r in range(rounds):
        seeds = range(10_000 + r * episodes, 10_000 + (r + 1) * episodes)
        for engine, env in envs.items():
            rates[engine].append(episode_rate(env, seeds))
            bare[engine].append(physics_rate(env))
    for env in envs.values():
        env.close()
    ratios = [m / b for m, b in zip(rates["mujoco"], rates["pybullet"], strict=True)]
    figures = {f"{engine}_steps_per_s": float(np.median(rates[engine])) for engine in ENGINES}
    figures |= {f"{engine}_physics_per_s": float(np.median(bare[engine])) for engine in ENGINES}
    figures["ratio"] = float(np.median(ratios))
    print(f"engines: {ENV_ID}, the switch policy on {episodes} episodes a round; medians of {rounds} rounds")
    for engine in ENGINES:
        env_us, physics_us = 1e6 / figures[f"{engine}_steps_per_s"], 1e6 / figures[f"{engine}_physics_per_s"]
        print(f"  {engine:9s}: {figures[f'{engine}_steps_per_s']:,.0f} env steps/s ({env_us:.0f} us a step, of which"
              f" its bare physics {physics_us:.0f} us)")  # fmt: skip
    spread = f"rounds {min(ratios):.2f}-{max(ratios):.2f}"
    print(f"  MuJoCo / PyBullet env steps/s: {figures['ratio']:.2f}  (target >= {TARGET:g}; {spread})")
    return figures


if __name__ == "__main__":
    run()

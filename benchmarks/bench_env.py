"""Throughput of PPS-Insert-v0, as ratios measured in the same run.

Targets (issue: PPS-Insert-v0): env steps with random actions at most 1.5x the time of the bare
physics of the same substeps; with 2 subprocess workers at least 1.6x the single-process throughput.
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np

import pps_gym  # noqa: F401


def _env_rate(n_steps: int, seed: int = 0) -> tuple[float, float, int]:
    """Env steps/s with random actions, and bare-physics steps/s of the same world."""
    env = gym.make("PPS-Insert-v0")
    base = env.unwrapped
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, (n_steps, 4)).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    t_env = time.perf_counter() - t0
    sub = base.robot.sim.config.substeps
    client = base.robot.sim._pb.client
    env.reset(seed=seed)
    t0 = time.perf_counter()
    for _ in range(n_steps * sub // 4):  # a quarter: bare stepping is the fast part
        client.stepSimulation()
    t_bare = (time.perf_counter() - t0) * 4
    env.close()
    return n_steps / t_env, n_steps / t_bare, sub


def _vector_rate(n_envs: int, n_steps: int) -> float:
    vec = gym.vector.AsyncVectorEnv([lambda: gym.make("PPS-Insert-v0") for _ in range(n_envs)])
    vec.reset(seed=0)
    rng = np.random.default_rng(1)
    vec.step(rng.uniform(-1, 1, (n_envs, 4)).astype(np.float32))
    t0 = time.perf_counter()
    for _ in range(n_steps):
        vec.step(rng.uniform(-1, 1, (n_envs, 4)).astype(np.float32))
    rate = n_envs * n_steps / (time.perf_counter() - t0)
    vec.close()
    return rate


def run(n_steps: int = 1500) -> dict[str, float]:
    """Measure and print the figures."""
    env_rate, bare_rate, sub = _env_rate(n_steps)
    single = _vector_rate(1, n_steps)
    double = _vector_rate(2, n_steps)
    figures = {
        "env_steps_per_s": env_rate,
        "bare_equivalent_per_s": bare_rate,
        "ratio": bare_rate / env_rate,
        "async1_steps_per_s": single,
        "async2_steps_per_s": double,
        "scaling": double / single,
    }
    print(f"env: PPS-Insert-v0, random actions, {sub} physics steps per env step")
    print(f"  single process          : {env_rate:,.0f} env steps/s")
    print(f"  bare physics, same steps: {bare_rate:,.0f} env-step equivalents/s")
    print(f"  ratio env / bare        : {bare_rate / env_rate:.2f}  (target <= 1.5)")
    print(f"  AsyncVectorEnv 1 worker : {single:,.0f} env steps/s")
    print(f"  AsyncVectorEnv 2 workers: {double:,.0f} env steps/s, {double / single:.2f}x  (target >= 1.6)")
    return figures


if __name__ == "__main__":
    run()

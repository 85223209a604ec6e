"""Throughput of PPS-Insert-v0, as ratios measured in the same run.

Targets: env steps with random actions at most 1.25x the time of the bare
physics of the same substeps; with 2 subprocess workers at least 1.6x the single-process throughput
(measured with ``pps_gym.envs.vector.make_vec``; Gymnasium's default ``AsyncVectorEnv`` is shown beside it).
The machine is shared and noisy, so each pair of figures is measured in short interleaved chunks
(env, bare, env, bare, ...) and the ratio is the median of the per-round ratios.
"""

from __future__ import annotations

import time

import gymnasium as gym
import numpy as np

import pps_gym  # noqa: F401
from benchmarks.bench_physics import StepTimer
from pps_gym.envs.vector import Worker, make_vec

ENV_ID = "PPS-Insert-v0"


def random_actions(rng: np.random.Generator, n: int, n_envs: int | None = None) -> np.ndarray:
    shape = (n, 4) if n_envs is None else (n, n_envs, 4)
    return rng.uniform(-1, 1, shape).astype(np.float32)


def single_rate(env: gym.Env, actions: np.ndarray) -> float:
    """Env steps/s of ``env`` over ``actions``, resetting when an episode ends."""
    t0 = time.perf_counter()
    for a in actions:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return len(actions) / (time.perf_counter() - t0)


def env_vs_bare(n_steps: int = 300, rounds: int = 5, seed: int = 0) -> dict[str, list[float]]:
    """Env steps/s with random actions and bare-physics env-step equivalents/s, per round.

    The bare physics runs on a second instance of the same world (same substeps, solver and bodies),
    held at the home pose, with the stepping function bound once as the simulator's own loop does.
    ``own_physics`` is the share of the env's time spent in its own ``stepSimulation`` calls (timed around
    each call): under random actions the peg moves and touches the hole, which costs more than the bare
    world at rest.
    """
    env, bare = gym.make(ENV_ID), gym.make(ENV_ID)
    env.reset(seed=seed)
    bare.reset(seed=seed)
    counter = StepTimer(env.unwrapped.robot.sim._pb.client)
    env.unwrapped.robot.sim._pb.client = counter
    sim = bare.unwrapped.robot.sim
    sub = sim.config.substeps
    step = sim._pb.client.stepSimulation
    rng = np.random.default_rng(seed)
    env_rates, bare_rates, own = [], [], []
    for _ in range(rounds):
        counter.seconds = 0.0
        env_rates.append(single_rate(env, random_actions(rng, n_steps)))
        own.append(counter.seconds * env_rates[-1] / n_steps)
        t0 = time.perf_counter()
        for _ in range(n_steps * sub):
            step()
        bare_rates.append(n_steps / (time.perf_counter() - t0))
    env.close()
    bare.close()
    return {"env": env_rates, "bare": bare_rates, "own_physics": own, "substeps": [float(sub)]}


def _vec_rate(vec: gym.vector.VectorEnv, actions: np.ndarray) -> float:
    """Env steps/s of a vector env over ``actions`` (one row per vector step; autoreset inside)."""
    t0 = time.perf_counter()
    for a in actions:
        vec.step(a)
    return actions.shape[0] * actions.shape[1] / (time.perf_counter() - t0)


def workers(n_steps: int = 300, rounds: int = 5, seed: int = 0) -> dict[str, list[float]]:
    """Env steps/s of one plain env and of 2 subprocess workers, per round.

    Two vector envs: Gymnasium's default ``AsyncVectorEnv`` and ``pps_gym.envs.vector.make_vec``
    (the same, with spin-then-block waits and pinned workers). Each round measures the single
    process, then both vector envs (their order alternating between rounds).
    """
    env = gym.make(ENV_ID)
    env.reset(seed=seed)
    vecs = {
        "default": gym.vector.AsyncVectorEnv([lambda: gym.make(ENV_ID) for _ in range(2)]),
        "pps_gym": make_vec(ENV_ID, 2),
    }
    rng = np.random.default_rng(seed)
    for vec in vecs.values():
        vec.reset(seed=seed)
        vec.step(random_actions(rng, 1, 2)[0])
    out: dict[str, list[float]] = {"single": [], "default": [], "pps_gym": []}
    for k in range(rounds):
        out["single"].append(single_rate(env, random_actions(rng, n_steps)))
        for name in list(vecs)[:: 1 if k % 2 == 0 else -1]:
            out[name].append(_vec_rate(vecs[name], random_actions(rng, n_steps, 2)))
    for vec in vecs.values():
        vec.close()
    env.close()
    return out


def _independent_job(args: tuple[int, int]) -> float:
    n_steps, seed = args
    env = gym.make(ENV_ID)
    env.reset(seed=seed)
    rate = single_rate(env, random_actions(np.random.default_rng(seed), n_steps))
    env.close()
    return rate


def independent(n_steps: int = 300, rounds: int = 5) -> list[float]:
    """Ceiling of the machine: total env steps/s of 2 independent processes over that of 1, per round.

    No vector env and no synchronisation: what two cores give this workload, measured in the same run.
    """
    import multiprocessing as mp

    out = []
    with mp.get_context("spawn").Pool(2) as pool:
        pool.map(_independent_job, [(10, 0), (10, 1)])  # import and build once in both workers
        for k in range(rounds):
            one = pool.map(_independent_job, [(n_steps, k)])[0]
            two = sum(pool.map(_independent_job, [(n_steps, k), (n_steps, k + 1)]))
            out.append(two / one)
    return out


class BusyEnv(gym.Env):
    """A reference env that only spins for ``work`` seconds per step: the vector env's own cost."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (33,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)

    def __init__(self, work: float) -> None:
        self.work = work

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        return np.zeros(33, np.float32), {}

    def step(self, action):
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < self.work:
            pass
        return np.zeros(33, np.float32), 0.0, False, False, {}


def busy_scaling(work: float, n_steps: int = 300, worker: Worker | None = None) -> float:
    """2-worker AsyncVectorEnv throughput over one in-process env, for a fixed ``work`` s per step.

    ``worker`` is the vector env's worker (None: Gymnasium's default).
    """
    env = BusyEnv(work)
    env.reset(seed=0)
    single = single_rate(env, np.zeros((n_steps, 4), np.float32))
    vec = gym.vector.AsyncVectorEnv([lambda: BusyEnv(work) for _ in range(2)], worker=worker)
    vec.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(n_steps):
        vec.step(np.zeros((2, 4), np.float32))
    double = 2 * n_steps / (time.perf_counter() - t0)
    vec.close()
    return double / single


def run(n_steps: int = 300, rounds: int = 9) -> dict[str, float]:
    """Measure and print the figures."""
    a = env_vs_bare(n_steps, rounds)
    ratios = [b / e for e, b in zip(a["env"], a["bare"], strict=True)]
    w = workers(n_steps, rounds)
    scalings = {name: [d / one for one, d in zip(w["single"], w[name], strict=True)] for name in ("default", "pps_gym")}
    ceiling = independent(n_steps, rounds)
    step_time = 1.0 / float(np.median(w["single"]))
    busy = float(np.median([busy_scaling(step_time, n_steps) for _ in range(rounds)]))
    worker = Worker.for_envs(2)
    busy_pps = float(np.median([busy_scaling(step_time, n_steps, worker) for _ in range(rounds)]))
    figures = {
        "env_steps_per_s": float(np.median(a["env"])),
        "bare_equivalent_per_s": float(np.median(a["bare"])),
        "ratio": float(np.median(ratios)),
        "own_physics_share": float(np.median(a["own_physics"])),
        "single_steps_per_s": float(np.median(w["single"])),
        "async2_default_steps_per_s": float(np.median(w["default"])),
        "scaling_default": float(np.median(scalings["default"])),
        "async2_steps_per_s": float(np.median(w["pps_gym"])),
        "scaling": float(np.median(scalings["pps_gym"])),
        "independent_scaling": float(np.median(ceiling)),
        "busy_env_scaling_default": busy,
        "busy_env_scaling": busy_pps,
    }
    sub = int(a["substeps"][0])
    print(f"env: {ENV_ID}, random actions, {sub} physics steps per env step; medians of {rounds} interleaved rounds")
    print(f"  single process          : {figures['env_steps_per_s']:,.0f} env steps/s")
    print(f"  bare physics, same steps: {figures['bare_equivalent_per_s']:,.0f} env-step equivalents/s")
    spread = f"rounds {min(ratios):.2f}-{max(ratios):.2f}"
    print(f"  ratio env / bare time   : {figures['ratio']:.2f}  (target <= 1.25; {spread})")
    share = figures["own_physics_share"]
    own = share / figures["env_steps_per_s"] * figures["bare_equivalent_per_s"]
    print(
        f"  the env's own physics   : {share:.0%} of its time, {own:.2f}x the bare time (moving, in contact); "
        f"env / own physics {1 / share:.2f}"
    )
    print(f"  single process (again)  : {figures['single_steps_per_s']:,.0f} env steps/s")
    vector_rows = (("default", "AsyncVectorEnv, default", ""), ("pps_gym", "pps_gym make_vec", "  (target >= 1.6)"))
    for name, label, target in vector_rows:
        r = scalings[name]
        print(
            f"  {label:<24}: {np.median(w[name]):,.0f} env steps/s with 2 workers, "
            f"{np.median(r):.2f}x the single process{target}; rounds {min(r):.2f}-{max(r):.2f}"
        )
    print(
        f"  2 independent processes : {figures['independent_scaling']:.2f}x one process, no vector env "
        f"(the machine's ceiling; rounds {min(ceiling):.2f}-{max(ceiling):.2f})"
    )
    print(
        f"  a spinning env, {step_time * 1e3:.2f} ms/step: {busy:.2f}x (default) and {busy_pps:.2f}x (pps_gym) "
        "with 2 workers: the vector env's own ceiling at this step time"
    )
    return figures


if __name__ == "__main__":
    run()

"""Speed and memory of the PyBullet model, as ratios measured in the same run.

Targets: the full mechanism with its control loop at most 1.5x the time of
bare ``stepSimulation`` of the same world; one million physics steps with periodic resets grow the
resident memory by less than 20 MB.
"""

from __future__ import annotations

import os
import time

import numpy as np

from pps_gym.core import Design
from pps_gym.sim import PPSSim


def rss_mb() -> float:
    """Current resident set size of this process, MB (Linux /proc)."""
    with open("/proc/self/statm") as fh:
        pages = int(fh.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 1e6


def run(control_steps: int = 2000, memory_steps: int = 1_000_000, reset_every: int = 5_000) -> dict[str, float]:
    """Measure and print the figures."""
    design = Design.from_degrees(0.125, 0.125, 60, 60)
    sim = PPSSim(design)
    client = sim._pb.client  # bare stepping of the very same world
    sub = sim.config.substeps
    n_phys = control_steps * sub
    rng = np.random.default_rng(0)
    deltas = rng.uniform(-1e-4, 1e-4, size=(control_steps, 3))

    def bare() -> float:
        sim.reset()
        t0 = time.perf_counter()
        for _ in range(n_phys):
            client.stepSimulation()
        return time.perf_counter() - t0

    def controlled() -> float:
        sim.reset()
        l = sim.home_inputs.copy()
        t0 = time.perf_counter()
        for k in range(control_steps):
            l = l + deltas[k]
            sim.set_actuator_targets(l)
            sim.control_step()
            sim.actuator_positions()
            sim.health()
        return time.perf_counter() - t0

    bare()
    t_bare = min(bare() for _ in range(3))
    t_ctrl = min(controlled() for _ in range(3))

    sim.reset()
    sim.step(10_000)
    before = rss_mb()
    t0 = time.perf_counter()
    done = 0
    while done < memory_steps:
        sim.step(reset_every)
        sim.reset()
        done += reset_every
    t_mem = time.perf_counter() - t0
    after = rss_mb()
    sim.close()

    figures = {
        "bare_steps_per_s": n_phys / t_bare,
        "controlled_steps_per_s": n_phys / t_ctrl,
        "overhead_ratio": t_ctrl / t_bare,
        "memory_steps": float(memory_steps),
        "rss_growth_mb": after - before,
    }
    print(f"sim: full mechanism, dt = {sim.config.dt * 1e3:g} ms, control every {sub} physics steps, best of 3")
    print(f"  bare stepSimulation             : {figures['bare_steps_per_s']:,.0f} physics steps/s")
    print(f"  with the control loop and guard : {figures['controlled_steps_per_s']:,.0f} physics steps/s")
    print(f"  overhead ratio                  : {figures['overhead_ratio']:.2f}  (target <= 1.5)")
    print(
        f"  {memory_steps:,} steps, reset every {reset_every:,} ({t_mem:.0f} s): RSS {before:.1f} -> {after:.1f} MB,"
        f" growth {figures['rss_growth_mb']:.2f} MB (target < 20)"
    )
    return figures


if __name__ == "__main__":
    run()

"""Sweep throughput: 2 trials at once on the 2 cores (one CPU each) against the same 2 trials one after
the other, in the same run, on embedded Ray (``python -m benchmarks.bench_sweep``; part of ``make bench``).

Each trial is an ordinary pps-train run of the default config with ``N_TIMESTEPS`` env steps (no warm
start, so that PPO's collection and updates dominate) and a short final evaluation. The time is Tune's
``fit`` (Ray's start-up excluded, the trials' own start-up included).
"""

from __future__ import annotations

import contextlib
import io
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from pps_agents.resources import package_path
from pps_agents.sweep.driver import FinalEvaluation, _tuner, load_sweep, run_trial

__all__ = ["run", "sweep_seconds"]

N_TIMESTEPS = 16_384
TARGET = 1.7


def _spec():
    base = load_sweep(package_path("configs", "sweeps", "tiny.yaml"))  # a one-stage config: its budget is set here
    return replace(
        base,
        n_timesteps=N_TIMESTEPS,
        seeds=(0, 1),
        variants={"default": {"pretrain": None, "eval_freq": 10**9, "checkpoint_freq": 10**9}},
        evaluation=FinalEvaluation(episodes=4, seed=3_000_000),
        cpus_per_trial=1,
    )


def sweep_seconds(concurrent: bool) -> float:
    """Wall time of Tune's fit for the 2 trials, on a Ray with 2 CPUs (concurrent) or 1 (one after the other)."""
    import ray

    spec = _spec()
    with tempfile.TemporaryDirectory() as tmp:
        ray.init(num_cpus=2 if concurrent else 1, include_dashboard=False, log_to_driver=False)
        try:
            tuner = _tuner(spec, Path(tmp), resume=False, trainable=run_trial)
            start = time.perf_counter()
            with contextlib.redirect_stdout(io.StringIO()):  # Tune's progress tables stay out of the report
                results = tuner.fit()
            seconds = time.perf_counter() - start
        finally:
            ray.shutdown()
    if results.errors:
        raise RuntimeError(f"a benchmark trial failed: {results.errors}")
    return seconds


def run() -> dict[str, float]:
    sequential = sweep_seconds(concurrent=False)
    concurrent = sweep_seconds(concurrent=True)
    ratio = sequential / concurrent
    print("sweep throughput (embedded Ray Tune, 2 trials of the default config without warm start)")
    print(
        f"  2 trials of {N_TIMESTEPS:,} env steps at once (1 CPU each): {concurrent:.0f} s; one after the other: "
        f"{sequential:.0f} s; {ratio:.2f}x (target >= {TARGET})"
    )
    return {"sequential_s": sequential, "concurrent_s": concurrent, "sweep_speedup": ratio}


if __name__ == "__main__":
    run()

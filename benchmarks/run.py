"""Run every benchmark and print its figures: ``make bench`` or ``python -m benchmarks.run``."""

from __future__ import annotations

from benchmarks import bench_core, bench_env, bench_sim, bench_sweep, bench_train


def main() -> None:
    bench_core.run()
    bench_sim.run()
    bench_env.run()
    bench_train.run()
    bench_sweep.run()


if __name__ == "__main__":
    main()

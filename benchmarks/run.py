"""Run every benchmark, print its figures and keep them: ``make bench`` or ``python -m benchmarks.run``.

What the benchmarks print also goes to ``--out`` (default ``docs/benchmarks/report.txt``, which the docs'
benchmarks page shows), headed by the date, the CPU count and the versions that set the figures.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import platform
import sys
import time
from pathlib import Path
from typing import TextIO

import pybullet

from benchmarks import (
    bench_core,
    bench_engines,
    bench_env,
    bench_physics,
    bench_sim,
    bench_sweep,
    bench_train,
    mujoco_probe,
    profile_env,
)

REPORT = Path("docs/benchmarks/report.txt")


class _Tee:
    """Writes to the terminal and to the report at once."""

    def __init__(self, *streams: TextIO) -> None:
        self.streams = streams

    def write(self, text: str) -> int:
        for stream in self.streams:
            stream.write(text)
        return len(text)

    def flush(self) -> None:
        for stream in self.streams:
            stream.flush()

    def __getattr__(self, name: str) -> object:  # encoding, isatty, ...: the terminal's (Ray Tune reads them)
        return getattr(self.streams[0], name)


def _header() -> str:
    return (
        f"make bench, {time.strftime('%Y-%m-%d %H:%M')} UTC; {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}, PyBullet API {pybullet.getAPIVersion()}, {platform.machine()}\n\n"
    )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPORT, help="the report file (default %(default)s)")
    args = parser.parse_args(argv)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with args.out.open("w") as report, contextlib.redirect_stdout(_Tee(sys.stdout, report)):
        print(_header(), end="")
        engines = (bench_physics, mujoco_probe, bench_engines)
        benches = (bench_core, bench_sim, *engines, bench_env, profile_env, bench_train, bench_sweep)
        for bench in benches:
            bench.run()
            print()
        print(f"all benchmarks: {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()

"""Speed of the analytic index maps against a batched SVD measured in the same run.

Target: the full 91 x 91 (delta, gamma) map on an 11 x 11 workspace grid,
about one million Jacobians with all three indices, in at most 2x the time of
``numpy.linalg.svd`` on the same number of random 3x3 matrices.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from pps_gym.core import Design, index_maps, jacobian, local_indices


def best_of(fn: Callable[[], object], repeats: int = 5) -> float:
    """Smallest wall time of ``repeats`` calls, seconds (the least disturbed by other load)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run(repeats: int = 5, loop_points: int = 400) -> dict[str, float]:
    """Measure and return the figures (also printed)."""
    n = 91 * 91 * 11 * 11
    mats = np.random.default_rng(0).normal(size=(n, 3, 3))
    index_maps(characteristic_length=1e-3)  # warm up caches and allocator
    t_svd = best_of(lambda: np.linalg.svd(mats, compute_uv=False), repeats)
    t_map = best_of(lambda: index_maps(characteristic_length=1e-3), repeats)

    rng = np.random.default_rng(1)
    designs = [Design(0.125, 0.125, d, g) for d, g in rng.uniform(0.05, np.pi / 2, size=(loop_points, 2))]
    tilts = rng.uniform(-0.035, 0.035, size=(loop_points, 2))

    def loop() -> None:
        for design, (psi, theta) in zip(designs, tilts, strict=True):
            local_indices(jacobian(design, 0.3, psi, theta), characteristic_length=1e-3)

    t_loop = best_of(loop, 3) / loop_points * n
    figures = {
        "jacobians": float(n),
        "svd_s": t_svd,
        "maps_s": t_map,
        "ratio_maps_over_svd": t_map / t_svd,
        "loop_extrapolated_s": t_loop,
        "speedup_over_loop": t_loop / t_map,
    }
    print(f"core: {n} Jacobians (91 x 91 shapes x 11 x 11 workspace), best of {repeats}")
    print(f"  numpy.linalg.svd of {n} random 3x3 : {t_svd:.3f} s")
    print(f"  index_maps (J + LCI, P_min, S_max) : {t_map:.3f} s")
    print(f"  ratio maps / svd                  : {t_map / t_svd:.2f}  (target <= 2)")
    print(f"  per-point Python loop ({loop_points} points, extrapolated): {t_loop:.1f} s")
    print(f"  speed-up over the loop            : {t_loop / t_map:.0f}x")
    return figures


if __name__ == "__main__":
    run()

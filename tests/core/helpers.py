"""Random designs and poses shared by the core tests."""

import numpy as np

from pps_gym.core import Design, complete_pose


def random_cases(rng: np.random.Generator, n: int) -> list[tuple[Design, np.ndarray]]:
    """``n`` feasible (design, q = (z, psi, theta)) pairs: all shapes (delta = pi/2 included), tilts up to 0.1 rad."""
    cases: list[tuple[Design, np.ndarray]] = []
    while len(cases) < n:
        b = rng.uniform(0.05, 0.3)
        a = b * rng.uniform(0.7, 1.3)
        delta = np.pi / 2 if rng.random() < 0.1 else rng.uniform(np.radians(3), np.pi / 2)
        gamma = rng.uniform(np.radians(5), np.pi / 2)
        q = np.array([rng.uniform(0.1, 0.5), *rng.uniform(-0.1, 0.1, 2)])
        design = Design(a, b, delta, gamma)
        _, ok = complete_pose(design, q[:1], q[1:2], q[2:], return_mask=True)
        if ok[0]:
            cases.append((design, q))
    return cases

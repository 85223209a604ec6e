"""PPS-Insert-v0 keeps its behaviour: seeded rollouts equal those recorded before a refactor.

On the machine that recorded them they are equal bit for bit. On another CPU the math libraries
(numpy, the C library, torch) pick other kernels for its instruction set and round the last bits
differently: on 2026-12-17 (an AMD EPYC) the scripted and random cases differed by at most 1.4e-11 of
each array's largest magnitude, and the shipped policy's, whose float32 network carries such
differences on through its actions, by 9.5e-7. So floats are compared to a
tolerance relative to the array's scale, 70x and 10x those; episode lengths, ends and flags exactly.
"""

import numpy as np
import pytest

from tests.envs.rollouts import CASES, DATA, INFO_BOOLS, rollout

SCALE_TOLERANCE = 1e-9  # of the recorded array's largest magnitude
POLICY_SCALE_TOLERANCE = 1e-5  # the same, for a case driven by a trained network


@pytest.fixture(scope="module")
def recorded():
    with np.load(DATA) as data:
        return {k: data[k] for k in data.files}


def assert_matches(now: np.ndarray, then: np.ndarray, tolerance: float, what: str) -> None:
    """``now`` equals ``then`` in shape and, element by element, within ``tolerance`` x max|then|."""
    assert now.shape == then.shape, f"{what}: shape {now.shape}, recorded {then.shape}"
    atol = tolerance * float(np.max(np.abs(then), initial=0.0))
    np.testing.assert_allclose(now, then, rtol=0.0, atol=atol, err_msg=what)


@pytest.mark.parametrize(("name", "policy", "control_mode", "seed"), CASES, ids=[c[0] for c in CASES])
def test_rollout_matches_the_recorded_one(recorded, name, policy, control_mode, seed):
    now = rollout(policy, control_mode, seed)
    tolerance = POLICY_SCALE_TOLERANCE if policy == "pretrained" else SCALE_TOLERANCE
    for key, value in now.items():
        assert_matches(value, recorded[f"{name}/{key}"], 0.0 if key == "done" else tolerance, f"{name}/{key}")
    flags = slice(-len(INFO_BOOLS), None)  # the info columns of INFO_BOOLS, last in each row: exactly
    then = recorded[f"{name}/info"]
    np.testing.assert_array_equal(now["info"][:, flags], then[:, flags], err_msg=f"{name}/info flags")


def test_the_tolerance_still_sees_a_change(recorded):
    """A change well below any behavioural one (1e-6 of the scale in one element) fails the comparison."""
    then = recorded["stiff/obs"]
    changed = then.copy()
    changed[5, 3] += 1e-6 * np.max(np.abs(then))
    assert_matches(then.copy(), then, SCALE_TOLERANCE, "unchanged")
    with pytest.raises(AssertionError):
        assert_matches(changed, then, SCALE_TOLERANCE, "changed")

"""PPS-Insert-v0 keeps its behaviour: seeded rollouts equal, bit for bit, those recorded before a refactor."""

import numpy as np
import pytest

from tests.envs.rollouts import CASES, DATA, rollout


@pytest.fixture(scope="module")
def recorded():
    with np.load(DATA) as data:
        return {k: data[k] for k in data.files}


@pytest.mark.parametrize(("name", "policy", "control_mode", "seed"), CASES, ids=[c[0] for c in CASES])
def test_rollout_is_identical_to_the_recorded_one(recorded, name, policy, control_mode, seed):
    now = rollout(policy, control_mode, seed)
    for key, value in now.items():
        np.testing.assert_array_equal(value, recorded[f"{name}/{key}"], err_msg=f"{name}/{key}")

import math

import numpy as np
import pytest

from pps_gym.envs.config import Randomisation, RewardWeights
from pps_gym.envs.task import SUCCESS_DEPTH, InsertRules, StepState

STIFF, COMPLIANT = math.radians(60.0), math.radians(3.0)


def state(lateral, depth, delta=STIFF, force=0.0):
    return StepState(lateral, depth, force, delta, np.zeros(4), True)


def run(task, states):
    task.start(states[0].depth, states[0].tip_lateral)
    total = {}
    for s in states[1:]:
        _, terms = task.reward(s, False, False)
        for k, v in terms.items():
            total[k] = total.get(k, 0.0) + v
    return total


@pytest.fixture
def task():
    return InsertRules(Randomisation(), RewardWeights(), 5e-4, 50.0)


def test_hovering_earns_nothing(task, rng):
    # any wandering that ends where it started nets no positioning or insertion reward
    path = [state(0.002 + 1e-3 * rng.uniform(-1, 1), -0.01 + 1e-3 * rng.uniform(-1, 1)) for _ in range(50)]
    path.append(path[0])
    total = run(task, path)
    assert total["insertion"] == pytest.approx(0.0, abs=1e-12)
    assert total["positioning"] <= 1e-12  # zero for a stiff shape, negative if any of it was compliant


def test_positioning_is_credited_while_stiff_only(task):
    w = RewardWeights().positioning
    approach = [state(0.004 - 1e-3 * k, -0.01) for k in range(5)]
    assert run(task, approach)["positioning"] == pytest.approx(4 * w)
    assert run(task, [state(s.tip_lateral, s.depth, COMPLIANT) for s in approach])["positioning"] == 0.0
    # drifting away costs whatever the shape
    away = [state(1e-3 * k, -0.01, COMPLIANT) for k in range(3)]
    assert run(task, away)["positioning"] == pytest.approx(-2 * w)


def test_insertion_is_a_depth_potential_to_the_success_depth(task):
    path = [state(0.0, d) for d in np.linspace(-0.05, SUCCESS_DEPTH + 0.005, 30)]
    assert run(task, path)["insertion"] == pytest.approx(
        RewardWeights().insertion * (0.03 + SUCCESS_DEPTH) / SUCCESS_DEPTH
    )


def test_force_penalty_above_the_free_force(task):
    task.start(0.0, 0.0)
    _, terms = task.reward(state(0.0, 0.005, COMPLIANT, force=4.0), False, False)
    assert terms["force"] == 0.0
    _, terms = task.reward(state(0.0, 0.005, COMPLIANT, force=25.0), False, False)
    assert terms["force"] == pytest.approx(-RewardWeights().force * 2.0)

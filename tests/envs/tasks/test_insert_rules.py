import math

import numpy as np
import pytest

from pps_gym.envs.tasks.insert import (
    SUCCESS_DEPTH,
    InsertRandomisation,
    InsertRewardWeights,
    InsertRules,
    InsertStepState,
)

STIFF, COMPLIANT = math.radians(60.0), math.radians(3.0)


def state(lateral, depth, delta=STIFF, force=0.0):
    return InsertStepState(lateral, depth, force, delta, np.zeros(4), True)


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
    return InsertRules(InsertRandomisation(), InsertRewardWeights(), 50.0)


def test_hovering_earns_nothing(task, rng):
    # any wandering that ends where it started nets no positioning or insertion reward
    path = [state(0.002 + 1e-3 * rng.uniform(-1, 1), -0.01 + 1e-3 * rng.uniform(-1, 1)) for _ in range(50)]
    path.append(path[0])
    total = run(task, path)
    assert total["insertion"] == pytest.approx(0.0, abs=1e-12)
    assert total["positioning"] <= 1e-12  # zero for a stiff shape, negative if any of it was compliant


def test_positioning_is_credited_while_stiff_only(task):
    w = InsertRewardWeights().positioning
    approach = [state(0.004 - 1e-3 * k, -0.01) for k in range(5)]
    assert run(task, approach)["positioning"] == pytest.approx(4 * w)
    assert run(task, [state(s.tip_lateral, s.depth, COMPLIANT) for s in approach])["positioning"] == 0.0
    # drifting away costs whatever the shape
    away = [state(1e-3 * k, -0.01, COMPLIANT) for k in range(3)]
    assert run(task, away)["positioning"] == pytest.approx(-2 * w)


def test_free_shape_prices_each_free_step_away_from_the_star_shape_and_is_off_by_default(task):
    free = [state(0.002, -0.01, math.radians(d)) for d in (60.0, 60.0, 40.0, 20.0, 3.0)]
    assert run(task, free)["free_shape"] == 0.0  # InsertRewardWeights().free_shape is 0
    rules = InsertRules(InsertRandomisation(), InsertRewardWeights(free_shape=0.4), 50.0)
    rules.start(-0.01, 0.002)
    parts = [rules.reward(s, False, False)[1]["free_shape"] for s in free[1:]]
    assert parts == pytest.approx([0.0, -0.2, -0.4, -0.4])  # star: free; 40 deg: half; 20 deg and below: all
    touching = state(0.002, -0.001, COMPLIANT, force=1.0)  # in contact, compliant is what the task wants
    inserted = state(0.0, 0.005, COMPLIANT)
    assert rules.reward(touching, False, False)[1]["free_shape"] == 0.0
    assert rules.reward(inserted, False, False)[1]["free_shape"] == 0.0


def test_insertion_is_a_depth_potential_to_the_success_depth(task):
    path = [state(0.0, d) for d in np.linspace(-0.05, SUCCESS_DEPTH + 0.005, 30)]
    assert run(task, path)["insertion"] == pytest.approx(
        InsertRewardWeights().insertion * (0.03 + SUCCESS_DEPTH) / SUCCESS_DEPTH
    )


def test_force_penalty_above_the_free_force(task):
    task.start(0.0, 0.0)
    _, terms = task.reward(state(0.0, 0.005, COMPLIANT, force=4.0), False, False)
    assert terms["force"] == 0.0
    _, terms = task.reward(state(0.0, 0.005, COMPLIANT, force=25.0), False, False)
    assert terms["force"] == pytest.approx(-InsertRewardWeights().force * 2.0)


def test_peak_term_sums_to_the_episode_peak_and_is_off_by_default(task):
    forces = [0.0, 3.0, 12.0, 8.0, 15.0, 15.0, 2.0, 9.0]
    path = [state(0.0, 0.005, COMPLIANT, force=f) for f in forces]
    assert run(task, path)["peak"] == 0.0  # InsertRewardWeights().peak is 0
    rules = InsertRules(InsertRandomisation(), InsertRewardWeights(peak=2.0), 50.0)
    parts = []
    rules.start(0.005, 0.0)
    for s in path[1:]:
        parts.append(rules.reward(s, False, False)[1]["peak"])
    assert sum(parts) == pytest.approx(-2.0 * (15.0 - 5.0) / 10.0)
    assert parts[0] == 0.0 and parts[1] == pytest.approx(-2.0 * 0.7) and parts[2] == 0.0  # below 5 N; a rise; not
    assert parts[3] == pytest.approx(-2.0 * 0.3) and parts[4:] == [0.0, 0.0, 0.0]  # a new peak, then no more
    rules.start(0.005, 0.0)  # a new episode starts from no peak
    assert rules.reward(path[2], False, False)[1]["peak"] == pytest.approx(-2.0 * 0.7)


def test_the_old_names_of_inserts_settings_still_work_for_a_release_and_warn():
    import pps_gym.envs
    from pps_gym.envs.tasks import insert

    with pytest.warns(DeprecationWarning, match="Randomisation is now InsertRandomisation"):
        assert insert.Randomisation is insert.InsertRandomisation
    with pytest.warns(DeprecationWarning, match="RewardWeights is now InsertRewardWeights"):
        assert pps_gym.envs.RewardWeights is insert.InsertRewardWeights


def test_a_difficulty_gives_rules_of_their_own_that_keep_the_episodes_potentials(task):
    task.start(-0.01, 0.002)
    easier = task.at_difficulty(InsertRandomisation().scaled(0.0), 0.002)
    assert easier is not task and easier.success_depth == 0.002 and task.success_depth == SUCCESS_DEPTH
    s = state(0.001, -0.005)
    assert easier.reward(s, False, False) == task.reward(s, False, False)  # the same potentials before the step
    deep = state(0.0001, 0.003)
    assert easier.is_success(deep) and not task.is_success(deep)

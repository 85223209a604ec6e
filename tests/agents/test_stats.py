"""The statistics over training seeds (``pps_agents.stats``), on cases whose answer is known and where a
wrong trimming proportion, interval level or tie rule gives another number."""

import numpy as np
import pytest
from pps_agents.stats import (
    MIN_RUNS_TO_TRIM,
    improvement_estimate,
    iqm,
    iqm_difference_estimate,
    iqm_estimate,
    paired_difference_estimate,
    probability_of_improvement,
    stratified_iqm_estimate,
)


def test_iqm_matches_hand_values():
    # IQM of 1..8: a quarter (two runs) off each end, the mean of 3, 4, 5, 6
    assert iqm(np.arange(1.0, 9.0)) == pytest.approx(4.5)
    estimate = iqm_estimate(np.arange(1.0, 9.0), seed=1)
    assert estimate.value == pytest.approx(4.5) and 1.0 <= estimate.low < 4.5 < estimate.high <= 8.0
    assert iqm_estimate(np.arange(1.0, 9.0), seed=1) == estimate  # seeded bootstrap
    assert np.isnan(iqm_estimate(np.array([0.5])).low)  # one seed has no interval


def test_iqm_trims_a_quarter_from_each_end_of_asymmetric_data():
    # eight seeds, one far off: a quarter trimmed (two each end) leaves 3, 4, 5, 6; a tenth trims none (16.0)
    scores = np.array([1.0, 2, 3, 4, 5, 6, 7, 100])
    assert iqm(scores) == pytest.approx(4.5)
    # twelve: three off each end leave 0.3, 0.4, 0.5, 0.6, 0.7, 0.8 (a tenth would trim one each end: 0.554)
    skewed = np.array([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.95, 0.99, 1.0])
    assert iqm(skewed) == pytest.approx(0.55)
    assert iqm_estimate(skewed).note == ""


def test_an_iqm_of_fewer_than_four_runs_says_it_is_the_mean():
    three = iqm_estimate(np.array([0.2, 0.5, 1.4]))
    assert three.value == pytest.approx(np.mean([0.2, 0.5, 1.4]))
    assert "the mean, its interval the runs' range: 3 < 4 runs trim none" in str(three) and MIN_RUNS_TO_TRIM == 4
    assert (three.low, three.high) == pytest.approx((0.2, 1.4))  # every run alone is in over 2.5 % of the resamples
    assert "the mean" not in str(iqm_estimate(np.array([0.2, 0.5, 1.4, 2.0])))


def test_the_bootstrap_interval_covers_the_truth_about_as_often_as_it_says():
    # 300 experiments of 12 seeds drawn from N(0.6, 0.1): the population IQM is 0.6 (a symmetric law)
    rng = np.random.default_rng(7)
    covered = [(e.low <= 0.6 <= e.high) for e in (iqm_estimate(rng.normal(0.6, 0.1, 12), seed=k) for k in range(300))]
    # a percentile bootstrap of 12 runs under-covers a little; a 50 % or a 99.9 % level would be far off
    assert 0.85 <= np.mean(covered) <= 0.98


def test_probability_of_improvement_counts_a_tie_as_half():
    # X = (1, 2, 3) over Y = (2, 2, 0): wins 1>0, 2>0, 3>2, 3>2, 3>0 (5 of 9), ties 2=2 twice (2 of 9)
    assert probability_of_improvement(np.array([1.0, 2, 3]), np.array([2.0, 2, 0])) == pytest.approx(6 / 9)
    # all ties: exactly one half (counting ties as wins gives 1, as losses 0)
    assert probability_of_improvement(np.ones(4), np.ones(5)) == 0.5
    # X = (1, 1, 2) over Y = (1, 2, 2): one win (2 > 1), four ties, four losses: (1 + 4 / 2) / 9
    assert probability_of_improvement(np.array([1.0, 1, 2]), np.array([1.0, 2, 2])) == pytest.approx(3 / 9)
    lower = improvement_estimate([1.0, 2, 3], [2.0, 2, 0], higher_is_better=False)
    assert lower.value == pytest.approx(3 / 9)  # 1<2 twice, 2=2 twice (half each): (2 + 1) / 9
    assert improvement_estimate([5.0, 5.0], [1.0, 2.0]).value == 1.0


def test_scores_pooled_over_tasks_are_resampled_within_each_task():
    # task A's runs all 0, task B's all 1: every stratified resample keeps four of each, so the pooled IQM
    # (the middle four of eight: two 0s and two 1s) is 0.5 in every resample; an unstratified bootstrap
    # that mixes the tasks' runs moves it
    tasks = [np.zeros(4), np.ones(4)]
    stratified = stratified_iqm_estimate(tasks, seed=3)
    assert (stratified.value, stratified.low, stratified.high) == (0.5, 0.5, 0.5)
    mixed = iqm_estimate(np.concatenate(tasks), seed=3)
    assert mixed.value == 0.5 and mixed.high - mixed.low >= 0.5
    # unequal tasks: the interval is a resample of each task's own runs, inside the pooled runs' range
    rng = np.random.default_rng(0)
    uneven = [rng.normal(0.2, 0.05, 10), rng.normal(0.9, 0.05, 3)]
    estimate = stratified_iqm_estimate(uneven, seed=1)
    assert estimate.low < estimate.value < estimate.high and estimate.note == ""


def test_an_iqm_difference_trims_each_configuration_on_its_own():
    x = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 10.0, 100.0])  # IQM 0.5 (mean 14)
    y = np.array([1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 50.0])  # IQM 1.5 (mean 7.5)
    gap = iqm_difference_estimate(x, y)
    assert gap.value == pytest.approx(-1.0) and gap.low < gap.value < gap.high
    back = iqm_difference_estimate(y, x)
    assert back.value == pytest.approx(1.0)
    assert iqm_difference_estimate(np.ones(3), np.zeros(3)) == iqm_difference_estimate(np.ones(5), np.zeros(2))


def test_a_paired_difference_resamples_the_pairs():
    x = np.array([1.0, 2.0, 3.0, 10.0])
    assert paired_difference_estimate(x, x - 0.5) == paired_difference_estimate(x + 2.0, x + 1.5)  # constant 0.5
    assert paired_difference_estimate(x, x - 0.5).value == 0.5
    shifted = paired_difference_estimate(x, np.array([0.0, 2.0, 3.0, 6.0]))  # differences 1, 0, 0, 4
    assert shifted.value == pytest.approx(1.25) and 0.0 <= shifted.low < 1.25 < shifted.high <= 4.0
    with pytest.raises(ValueError, match="x and y must pair up: 4 samples against 3"):
        paired_difference_estimate(x, x[:3])

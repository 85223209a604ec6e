"""Statistics over training seeds, as rliable computes them (Agarwal et al., 2021), on SciPy.

Scores are one number per run (a seed's final success rate or mean peak force). The interquartile mean
(IQM) is the mean of the middle 50 % of the runs (``scipy.stats.trim_mean(x, 0.25)``, rliable's
definition); it trims whole runs, so below ``MIN_RUNS_TO_TRIM`` runs it trims none and is the plain
mean, which an estimate then says. Its 95 % interval is a percentile bootstrap over runs; scores pooled
over tasks are resampled within each task (:func:`stratified_iqm_estimate`, rliable's stratified
bootstrap). The probability of improvement of X over Y is P(X > Y) + P(X = Y) / 2 over
all pairs of runs, with a bootstrap that resamples each configuration's runs independently. rliable
itself is not used: its dependency ``arch`` does not import with pandas 3 (checked 2026-12-15).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

__all__ = [
    "MIN_RUNS_TO_TRIM",
    "Estimate",
    "improvement_estimate",
    "iqm",
    "iqm_difference_estimate",
    "iqm_estimate",
    "paired_difference_estimate",
    "probability_of_improvement",
    "stratified_iqm_estimate",
]

REPS = 2000  # bootstrap resamples
CONFIDENCE = 0.95
#: trim_mean(x, 0.25) trims int(0.25 n) runs from each end: none below 4 runs
MIN_RUNS_TO_TRIM = 4


@dataclass(frozen=True)
class Estimate:
    """A point estimate and its 95 % bootstrap interval (NaN when there are too few runs), and a ``note`` on
    what it is where that differs from its name (an IQM of fewer than ``MIN_RUNS_TO_TRIM`` runs is their mean)."""

    value: float
    low: float
    high: float
    note: str = ""

    def __str__(self) -> str:
        text = f"{self.value:.3g} [{self.low:.3g}, {self.high:.3g}]"
        return f"{text} ({self.note})" if self.note else text


def iqm(scores: np.ndarray, axis: int = -1) -> np.ndarray | float:
    """Interquartile mean: the mean of the middle 50 % (a quarter trimmed from each end)."""
    return stats.trim_mean(scores, 0.25, axis=axis)


def _bootstrap(samples: tuple[np.ndarray, ...], statistic, value: float, seed: int) -> Estimate:
    if any(len(s) < 2 for s in samples):
        return Estimate(value, float("nan"), float("nan"))
    if all(np.ptp(s) == 0 for s in samples):  # constant runs: every resample gives the same value
        return Estimate(value, value, value)
    result = stats.bootstrap(
        samples,
        statistic,
        n_resamples=REPS,
        confidence_level=CONFIDENCE,
        method="percentile",
        vectorized=True,
        paired=False,
        random_state=np.random.default_rng(seed),
    )
    return Estimate(value, float(result.confidence_interval.low), float(result.confidence_interval.high))


def iqm_estimate(scores: np.ndarray, seed: int = 0) -> Estimate:
    """IQM of the runs' scores with its 95 % percentile-bootstrap interval."""
    x = np.asarray(scores, dtype=float).ravel()
    estimate = _bootstrap((x,), lambda s, axis=-1: iqm(s, axis=axis), float(iqm(x)), seed)
    return _noted(estimate, len(x))


def iqm_difference_estimate(x: np.ndarray, y: np.ndarray, seed: int = 0) -> Estimate:
    """IQM of X's runs minus IQM of Y's (two independent configurations) with a 95 % percentile-bootstrap interval
    that resamples each configuration's runs on its own."""
    a, b = (np.asarray(v, dtype=float).ravel() for v in (x, y))
    return _bootstrap((a, b), lambda s, t, axis=-1: iqm(s, axis=axis) - iqm(t, axis=axis), float(iqm(a) - iqm(b)), seed)


def paired_difference_estimate(x: np.ndarray, y: np.ndarray, seed: int = 0) -> Estimate:
    """Mean of X - Y over paired samples (e.g. the same seeded episodes run two ways) with a 95 %
    percentile-bootstrap interval that resamples the pairs."""
    a, b = (np.asarray(v, dtype=float).ravel() for v in (x, y))
    if a.shape != b.shape:
        raise ValueError(f"x and y must pair up: {a.size} samples against {b.size}")
    d = a - b
    return _bootstrap((d,), lambda s, axis=-1: np.mean(s, axis=axis), float(d.mean()), seed)


def _noted(estimate: Estimate, runs: int) -> Estimate:
    """``estimate`` of an IQM over ``runs`` runs, saying so where the IQM is the plain mean: then (3 runs or
    fewer) every run is drawn alone in more than 2.5 % of the resamples, so the interval is the runs' range."""
    if runs >= MIN_RUNS_TO_TRIM:
        return estimate
    note = f"the mean, its interval the runs' range: {runs} < {MIN_RUNS_TO_TRIM} runs trim none"
    return Estimate(estimate.value, estimate.low, estimate.high, note)


def stratified_iqm_estimate(scores_by_task: Sequence[np.ndarray], seed: int = 0) -> Estimate:
    """IQM of runs pooled over tasks (one array of run scores per task) with a 95 % percentile interval of
    a stratified bootstrap: each resample draws every task's runs from that task's own, so each task keeps
    its number of runs (rliable's ``StratifiedBootstrap``)."""
    tasks = [np.asarray(s, dtype=float).ravel() for s in scores_by_task]
    pooled = np.concatenate(tasks)
    value = float(iqm(pooled))
    if any(len(t) < 2 for t in tasks):
        return _noted(Estimate(value, float("nan"), float("nan")), len(pooled))
    rng = np.random.default_rng(seed)
    resampled = np.concatenate([t[rng.integers(0, len(t), (REPS, len(t)))] for t in tasks], axis=1)
    low, high = np.quantile(iqm(resampled, axis=1), [(1 - CONFIDENCE) / 2, (1 + CONFIDENCE) / 2])
    return _noted(Estimate(value, float(low), float(high)), len(pooled))


def probability_of_improvement(x: np.ndarray, y: np.ndarray, axis: int = -1) -> np.ndarray | float:
    """P(X > Y) + P(X = Y) / 2 over all pairs of runs of X and Y (the Mann-Whitney U over n m); the
    runs lie along ``axis`` (leading axes are batches, as in a vectorised bootstrap)."""
    a = np.moveaxis(np.asarray(x, dtype=float), axis, -1)[..., :, None]
    b = np.moveaxis(np.asarray(y, dtype=float), axis, -1)[..., None, :]
    return ((a > b).mean(axis=(-2, -1)) + 0.5 * (a == b).mean(axis=(-2, -1)))[()]


def improvement_estimate(x: np.ndarray, y: np.ndarray, higher_is_better: bool = True, seed: int = 0) -> Estimate:
    """Probability that a run of X beats a run of Y (lower wins when ``higher_is_better`` is False)."""
    a, b = (np.asarray(v, dtype=float).ravel() for v in (x, y))
    if not higher_is_better:
        a, b = -a, -b
    return _bootstrap(
        (a, b),
        lambda s, t, axis=-1: probability_of_improvement(s, t, axis),
        float(probability_of_improvement(a, b)),
        seed,
    )

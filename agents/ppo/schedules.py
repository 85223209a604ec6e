"""rl-zoo3's ``lin_<x>`` hyperparameters as SB3 schedules, and how far past the run's budget they fall
(``schedule_min_timesteps``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .config import linear_schedule_start, schedulable

__all__ = ["LinearSchedule", "ppo_kwargs", "schedule_stretch"]


@dataclass
class LinearSchedule:
    """SB3 schedule of rl-zoo3's ``lin_<start>``: ``start`` at the run's first step, falling linearly to 0 at
    ``stretch`` times the run's PPO steps (1: at the run's end, rl-zoo3's; above 1 it ends at
    ``start * (1 - 1 / stretch)``: the run is the first part of a longer schedule).

    Mutable so that the trainer can stretch it once a warm start's demonstration steps are known (the model
    holds this very object); a checkpoint pickles it, so a resumed run goes on along the same line."""

    start: float
    stretch: float = 1.0

    def __call__(self, progress_remaining: float) -> float:
        if self.stretch == 1.0:  # exactly rl-zoo3's value (1 - (1 - p) is not always p in floating point)
            return progress_remaining * self.start
        return self.start * (1.0 - (1.0 - progress_remaining) / self.stretch)


def schedule_stretch(n_timesteps: int, min_timesteps: int | None, demo_steps: int) -> float:
    """How much longer than the run a ``lin_<x>`` schedule falls: over ``max(n_timesteps, min_timesteps)`` env
    steps of the budget instead of ``n_timesteps`` (``schedule_min_timesteps``; None: 1). The schedule counts
    PPO's steps, which are the budget less the warm start's ``demo_steps``."""
    if min_timesteps is None or min_timesteps <= n_timesteps or demo_steps >= n_timesteps:
        return 1.0
    return (min_timesteps - demo_steps) / (n_timesteps - demo_steps)


def ppo_kwargs(hp: Mapping[str, Any]) -> dict[str, Any]:
    """PPO's keyword arguments of a config's ``hyperparameters``: ``lin_<x>`` strings become a
    :class:`LinearSchedule` (x)."""
    out = dict(hp)
    for name in schedulable():
        if isinstance(out.get(name), str):
            out[name] = LinearSchedule(linear_schedule_start(out[name]))
    return out

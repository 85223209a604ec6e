"""Where an env step of PPS-Insert-v0 goes, part by part (``python -m benchmarks.profile_env``).

Random actions, one process: each part of ``RobotTaskEnv.step`` (the robot's action check and targets, the
task's disturbances, the physics, the task's contact reading, the robot's sensing, the task's scoring with
the guard, the observation) is timed around its call, and so are the parts inside the sensing and the
scoring. What is left of the step is Gymnasium's wrappers and the env's own glue. The timers cost about a
microsecond each.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import pps_gym  # noqa: F401

ENV_ID = "PPS-Insert-v0"


def _timed(totals: dict[str, float], label: str, function: Callable[..., Any]) -> Callable[..., Any]:
    def timed(*args: Any, **kwargs: Any) -> Any:
        t0 = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            totals[label] += time.perf_counter() - t0

    return timed


#: (label, owner attribute path, method); nested parts are indented under their caller
PARTS = (
    ("action check", "robot", "check_action"),
    ("task: disturbances", "task", "before_physics"),
    ("robot: targets", "robot", "apply"),
    ("physics (20 steps)", "robot.sim", "control_step"),
    ("task: contacts, tip", "task", "after_physics"),
    ("robot: sensing", "robot", "sense"),
    ("  forward kinematics", "robot.tracker", "update"),
    ("  tool compliance", "robot.tracker", "tool_compliance"),
    ("task: scoring", "task", "evaluate"),
    ("  guard", "robot", "health"),
    ("  commanded tool points", "robot", "commanded_tool_points"),
    ("observation", "", "_observe"),
)


def run(n_steps: int = 4000, warmup: int = 300, seed: int = 0) -> dict[str, float]:
    """Time ``n_steps`` random-action steps; returns microseconds per env step by part (and ``total``)."""
    env = gym.make(ENV_ID)
    base = env.unwrapped
    totals = dict.fromkeys((label for label, *_ in PARTS), 0.0)
    for label, path, method in PARTS:
        owner = base
        for name in filter(None, path.split(".")):
            owner = getattr(owner, name)
        setattr(owner, method, _timed(totals, label, getattr(owner, method)))
    env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (warmup + n_steps, 4)).astype(np.float32)
    t0 = 0.0
    for k, action in enumerate(actions):
        if k == warmup:  # in place: the timers hold this dict
            for label in totals:
                totals[label] = 0.0
            t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    total = (time.perf_counter() - t0) / n_steps
    env.close()
    out = {label: seconds / n_steps * 1e6 for label, seconds in totals.items()} | {"total": total * 1e6}
    top = sum(v for label, v in out.items() if label != "total" and not label.startswith(" "))
    print(f"env step parts: {ENV_ID}, random actions, {n_steps} steps (us per env step)")
    for label, us in out.items():
        if label != "total":
            print(f"  {label:<26}: {us:7.1f}")
    print(f"  {'wrappers and glue':<26}: {out['total'] - top:7.1f}")
    print(f"  {'total':<26}: {out['total']:7.1f}  (Python outside the physics: {out['total'] - out[PARTS[3][0]]:.0f})")
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="python -m benchmarks.profile_env", description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=4000)
    run(parser.parse_args().steps)

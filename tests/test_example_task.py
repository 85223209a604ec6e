"""The example task of the docs (``docs/examples/hold_pose.py`` and its policies): a task of one's own is
one module and one registration, and everything the shipped tasks have works for it."""

from __future__ import annotations

import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

EXAMPLES = Path(__file__).resolve().parents[1] / "docs" / "examples"
ENV_ID = "PPS-HoldPose-v0"


@pytest.fixture(scope="module", autouse=True)
def example_modules():
    sys.path.insert(0, str(EXAMPLES))  # spawned workers inherit it
    import hold_pose_policies  # noqa: F401  (registers the task with pps_gym and pps_agents)

    yield
    sys.path.remove(str(EXAMPLES))


def test_the_example_task_is_one_short_module_and_its_policies_another():
    assert len((EXAMPLES / "hold_pose.py").read_text().splitlines()) <= 150
    assert len((EXAMPLES / "hold_pose_policies.py").read_text().splitlines()) <= 60


def test_it_passes_both_env_checkers():
    env = gym.make(ENV_ID)
    try:
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    finally:
        env.close()


def test_it_is_deterministic():
    def rollout() -> list[np.ndarray]:
        env = gym.make(ENV_ID)
        out = [env.reset(seed=5)[0]]
        rng = np.random.default_rng(1)
        for _ in range(20):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
            out += [obs, np.array([reward])]
        env.close()
        return out

    for a, b in zip(rollout(), rollout(), strict=True):
        np.testing.assert_array_equal(a, b)


def test_pps_eval_runs_its_scripted_policies_and_the_stiff_shape_holds_better(tmp_path):
    from pps_agents.evaluation.cli import main

    args = ["stiff", "compliant", "--env-id", f"hold_pose_policies:{ENV_ID}", "--episodes", "3", "--workers", "2"]
    assert main([*args, "--out", str(tmp_path), "--no-progress"]) == 0
    table = (tmp_path / "summary.md").read_text()
    assert "| stiff | 3 | 100.0%" in table
    import csv

    rows = list(csv.DictReader((tmp_path / "episodes.csv").open()))
    rms = {p: np.mean([float(r["rms_tool_error"]) for r in rows if r["policy"] == p]) for p in ("stiff", "compliant")}
    assert rms["stiff"] < 0.5 * rms["compliant"]

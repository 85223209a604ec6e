"""The example tasks of the docs (``docs/examples``): a task of one's own is one module and one registration,
and everything the shipped tasks have works for it. ``hold_pose.py`` holds a pose under a load (no fixture);
``press.py`` is a contact task with a fixture, evaluated with pps-eval's contact report."""

from __future__ import annotations

import csv
import re
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

EXAMPLES = Path(__file__).resolve().parents[1] / "docs" / "examples"
#: env id -> the agents module that registers it
EXAMPLE_TASKS = {"PPS-HoldPose-v0": "hold_pose_policies", "PPS-Press-v0": "press_policies"}


@pytest.fixture(scope="module", autouse=True)
def example_modules():
    sys.path.insert(0, str(EXAMPLES))  # spawned workers inherit it
    import hold_pose_policies  # noqa: F401  (each registers its task with pps_gym and pps_agents)
    import press_policies  # noqa: F401

    yield
    sys.path.remove(str(EXAMPLES))


@pytest.mark.parametrize("page", ["README.md", "contact-task.md"])
def test_each_example_page_states_its_files_line_counts(page):
    stated = re.findall(r"\[`(\w+\.py)`\]\(\1\) \((\d+) lines\)", (EXAMPLES / page).read_text())
    assert len(stated) == 2
    for name, lines in stated:
        assert len((EXAMPLES / name).read_text().splitlines()) == int(lines), name
        assert int(lines) <= (150 if "policies" not in name else 70)  # a task is a short module


@pytest.mark.parametrize("env_id", sorted(EXAMPLE_TASKS))
def test_it_passes_both_env_checkers(env_id):
    env = gym.make(env_id)
    try:
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", sorted(EXAMPLE_TASKS))
def test_it_is_deterministic(env_id):
    def rollout() -> list[np.ndarray]:
        env = gym.make(env_id)
        out = [env.reset(seed=5)[0]]
        rng = np.random.default_rng(1)
        for _ in range(20):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
            out += [obs, np.array([reward])]
        env.close()
        return out

    for a, b in zip(rollout(), rollout(), strict=True):
        np.testing.assert_array_equal(a, b)


def _pps_eval(tmp_path: Path, env_id: str, policies: list[str], episodes: int) -> list[dict[str, str]]:
    from pps_agents.evaluation.cli import main

    module = EXAMPLE_TASKS[env_id]
    args = [*policies, "--env-id", f"{module}:{env_id}", "--episodes", str(episodes), "--workers", "2"]
    assert main([*args, "--out", str(tmp_path), "--no-progress"]) == 0
    return list(csv.DictReader((tmp_path / "episodes.csv").open()))


def test_pps_eval_runs_the_hold_pose_policies_and_the_stiff_shape_holds_better(tmp_path):
    rows = _pps_eval(tmp_path, "PPS-HoldPose-v0", ["stiff", "compliant"], 3)
    assert "| stiff | 3 | 100.0%" in (tmp_path / "summary.md").read_text()
    rms = {p: np.mean([float(r["rms_tool_error"]) for r in rows if r["policy"] == p]) for p in ("stiff", "compliant")}
    assert rms["stiff"] < 0.5 * rms["compliant"]


def test_pps_eval_reports_the_press_tasks_contact_phase_and_the_force_loop_holds(tmp_path):
    rows = _pps_eval(tmp_path, "PPS-Press-v0", ["force", "position"], 4)
    table = (tmp_path / "summary.md").read_text()
    assert "| force | 4 | 100.0%" in table and "time to hold (s)" in table and "RMS force error (N)" in table
    force = [r for r in rows if r["policy"] == "force"]
    assert all(r["outcome"] == "success" for r in force)
    assert all(float(r["peak_force"]) < 15.0 for r in force)  # it holds 10 N within the 2 N band, no overshoot
    assert all(float(r["time_to_success"]) > 0.4 for r in force)  # at least the 10 held steps
    assert {r["outcome"] for r in rows if r["policy"] == "position"} - {"success"}  # the open loop fails some


def test_the_press_task_reads_the_pads_force_and_the_sensor_reads_its_reaction():
    from press_policies import PressPolicy, sensed_normal_force

    env = gym.make("PPS-Press-v0")
    try:
        obs, info = env.reset(seed=0, options={"scenario": {"gap": 0.004, "gap_error": 0.0}})
        assert info["scenario"] == {"gap": 0.004, "gap_error": 0.0} and info["contact_force"] == 0.0
        policy = PressPolicy("force", env)
        policy.reset(obs)
        for _ in range(60):
            obs, _, terminated, _, info = env.step(policy(obs))
            if terminated:
                break
        assert info["is_success"] and info["held_steps"] == 10
        assert abs(info["normal_force"] - 10.0) <= 2.0 and info["normal_force"] > 0  # the pad pushes the tool up
        assert abs(sensed_normal_force(obs) - info["normal_force"]) < 1.5  # minus the reading, in the world frame
        with pytest.raises(ValueError, match=r"scenario gap must be in \[0.001, 0.02\]"):
            env.reset(options={"scenario": {"gap": 0.5}})
        with pytest.raises(ValueError, match="scenario keys must be among"):
            env.reset(options={"scenario": {"tilt": 0.1}})
    finally:
        env.close()
    with pytest.raises(ValueError, match=r"damage_force must be in \(10, 10000\]"):
        gym.make("PPS-Press-v0", damage_force=5.0)

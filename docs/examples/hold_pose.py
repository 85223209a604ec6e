"""PPS-HoldPose-v0, an example of a task of one's own: hold the home pose while a side load pushes the tool.

A task is a :class:`~pps_gym.envs.Task` (what it adds to the cell, its episodes and how it scores them) and
its env (a :class:`~pps_gym.envs.PPSTaskEnv` naming the task), registered with :func:`pps_gym.register_task`.
Nothing in pps_gym changes. ``hold_pose_policies.py`` beside it adds the scripted policies.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

import pps_gym
from pps_gym.core import complete_pose
from pps_gym.core.checks import check_range
from pps_gym.core.rotations import euler_zyx
from pps_gym.envs import EpisodeMetric, Measurement, ObsEntry, PPSRobot, PPSTaskEnv, StepResult, Task
from pps_gym.envs.core import ROBOT_INFO_KEYS, reward_info_keys
from pps_gym.sim import WorkCell

Array = NDArray[np.float64]
HOLD_STEPS = 50  # control steps of an episode (2 s)
REWARD_TERMS = ("holding", "action")
INFO_KEYS = {
    "is_success": "bool: the episode is over and its RMS tool error is at most success_error",
    "tool_error": "m: the larger of the tool tip's and the MP centre's distance from their home positions",
    "rms_tool_error": "m: root mean square of tool_error over the episode's steps so far",
    "load_force": "N: size of this episode's side load",
    **ROBOT_INFO_KEYS,
    **reward_info_keys(REWARD_TERMS),
}


class HoldPoseTask(Task):
    """Hold the tool where the home pose puts it (its tip and its base, the MP centre) while a constant
    horizontal load, drawn per episode, pushes its middle; success: the RMS tool error is at most
    ``success_error``. The error counts the base too: near the singular shape the load turns the tool
    about its tip (the remote centre of compliance), which stays put."""

    entries = (ObsEntry("pose_error_estimate", 3, -0.1, 0.1, "m, rad: home minus estimated (z, psi, theta)"),)
    reward_terms = REWARD_TERMS
    info_keys = INFO_KEYS
    episode_metrics = (EpisodeMetric("rms_tool_error", "RMS tool error (mm)", 1e3),)

    def __init__(self, sim: WorkCell, load_force: float, success_error: float) -> None:
        super().__init__(sim)  # nothing to add to the cell: the load is the task's only scene
        self.load_force, self.success_error = load_force, success_error
        pose = np.asarray(complete_pose(sim.design, *sim.home_pose[2:5]))  # where the rigid model holds the MP
        self.home_centre = pose[:3]
        self.home_tip = pose[:3] + euler_zyx(*pose[3:]) @ np.array([0.0, 0.0, -sim.tool_spec.length])
        self.home_q = np.asarray(sim.home_pose[2:5], dtype=float)

    @property
    def ft_noise(self) -> tuple[float, float]:
        return (0.2, 0.01)

    def reset(self, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        angle, size = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.5, 1.0) * self.load_force
        self.load = np.array([size * math.cos(angle), size * math.sin(angle), 0.0])
        self.steps, self.sq_sum = 0, 0.0
        self.scenario = {"load": self.load}
        self._read()

    def before_physics(self, rng: np.random.Generator) -> None:
        tip, axis = self.sim.tool_tip()
        self.sim.apply_external_wrench(self.load, point=tip + 0.5 * self.sim.tool_spec.length * axis)

    def _read(self) -> None:
        tip, axis = self.sim.tool_tip()
        centre = tip + self.sim.tool_spec.length * axis
        self.error = max(float(np.linalg.norm(tip - self.home_tip)), float(np.linalg.norm(centre - self.home_centre)))

    def after_physics(self) -> None:
        self.steps += 1
        self._read()
        self.sq_sum += self.error**2

    def observation(self, m: Measurement) -> dict[str, Array]:
        return {"pose_error_estimate": self.home_q - m.pose_estimate[2:5]}

    def evaluate(self, robot: PPSRobot, m: Measurement, action: Array) -> StepResult:
        health = robot.health(free_space=True)
        done = self.steps >= HOLD_STEPS or not health.ok
        rms = math.sqrt(self.sq_sum / self.steps)
        terms = {"holding": 1.0 - math.tanh(self.error / 1e-3), "action": -0.01 * float(np.dot(action, action))}
        success = done and health.ok and rms <= self.success_error
        return StepResult(sum(terms.values()), done, self.info(m, health, success, terms))

    def task_info(self) -> dict[str, Any]:
        rms = math.sqrt(self.sq_sum / self.steps) if self.steps else self.error
        return {"tool_error": self.error, "rms_tool_error": rms, "load_force": float(np.linalg.norm(self.load))}


class PPSHoldPoseEnv(PPSTaskEnv):
    """Hold the home pose under a side load of ``load_force`` N at most (half of it at least), for 2 s;
    success: an RMS tip error of at most ``success_error`` m. The stiff shape wins."""

    task_class = HoldPoseTask

    def __init__(self, load_force: float = 10.0, success_error: float = 5e-4, **shared: Any) -> None:
        self.load_force = check_range("load_force", load_force, 0.0, 50.0)
        self.success_error = check_range("success_error", success_error, 1e-5, 0.05)
        super().__init__({"load_force": load_force, "success_error": success_error}, **shared)
        self.start(HoldPoseTask(self.robot.sim, self.load_force, self.success_error))


pps_gym.register_task("PPS-HoldPose-v0", f"{__name__}:PPSHoldPoseEnv", max_episode_steps=HOLD_STEPS + 10)

"""The scripted policies of PPS-Press-v0 (``press.py``) and the task's registration with pps_agents:
``pps-eval force position --env-id press_policies:PPS-Press-v0`` imports this module first.

The F/T sensor reads the reaction on the sensor in the MP frame: the pad's force on the tool is its
negative, turned into the world frame by the MP's orientation.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from pps_agents.scripted import ScriptedBase
from pps_agents.tasks import ContactReport, TaskSpec, register
from press import PPSPressEnv

from pps_gym.core.rotations import euler_zyx
from pps_gym.envs.thresholds import STAR_SHAPE

LAYOUT = PPSPressEnv.task_class.layout()
DESCENT = 2e-4  # m per control step (5 mm/s) until the sensor feels the pad
SENSED_CONTACT = 1.5  # N: a sensed normal force above it is contact
FORCE_GAIN = 2e-6  # m per N of force error per control step (the force loop's admittance)
STIFFNESS = 4.5e4  # N/m: the force per metre the command goes past the pad (the position policy)


def sensed_normal_force(obs: NDArray[np.float32]) -> float:
    """The pad's force on the tool along the world z axis, N, from the F/T reading (the reaction, MP frame)."""
    rotation = euler_zyx(*LAYOUT.read(obs, "mp_orientation_estimate"))
    return float(-(rotation @ LAYOUT.read(obs, "force"))[2])


class PressPolicy(ScriptedBase):
    """Both hold the star shape. ``force`` descends until it feels the pad, then closes a loop on the sensed
    normal force; ``position`` goes to the estimated pad height less the depth that would give the target
    force at ``STIFFNESS``, and is as good as the height estimate."""

    kinds = ("force", "position")

    def __init__(self, kind: str, env: Any) -> None:
        super().__init__(kind, env)
        self.target_force = env.unwrapped.target_force
        self.home_z = float(env.unwrapped.robot.sim.home_pose[2])  # commanded; gravity sags the MP below it

    def reset(self, obs: NDArray[np.float32]) -> None:
        self.start(float(LAYOUT.read(obs, "delta")[0]))
        self.z = self.home_z
        depth = float(LAYOUT.read(obs, "gap_estimate")[0]) + self.target_force / STIFFNESS
        self.z_goal, self.touched = self.z - depth, False

    def __call__(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        force = sensed_normal_force(obs)
        self.touched |= force > SENSED_CONTACT
        if self.kind == "position":
            self.z = max(self.z - DESCENT, self.z_goal)
        elif self.touched:
            self.z -= float(np.clip(FORCE_GAIN * (self.target_force - force), -DESCENT, DESCENT))
        else:
            self.z -= DESCENT
        delta = float(LAYOUT.read(obs, "delta")[0])
        return self.action(self.inputs(np.array([self.z, 0.0, 0.0]), delta), STAR_SHAPE)


register(TaskSpec("PPS-Press-v0", PressPolicy, contact_report=ContactReport("time to hold (s)")))

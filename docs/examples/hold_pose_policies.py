"""The scripted policies of PPS-HoldPose-v0 (``hold_pose.py``), and the task's registration with pps_agents:
``pps-eval stiff compliant --env-id hold_pose_policies:PPS-HoldPose-v0`` imports this module first."""

from __future__ import annotations

from typing import Any

import numpy as np
from hold_pose import PPSHoldPoseEnv
from numpy.typing import NDArray
from pps_agents.scripted import ScriptedBase
from pps_agents.tasks import TaskSpec, register

from pps_gym.envs.thresholds import COMPLIANT_TARGET, STAR_SHAPE

LAYOUT = PPSHoldPoseEnv.task_class.layout()
SHAPES = {"stiff": STAR_SHAPE, "compliant": COMPLIANT_TARGET}  # name -> the shape held, rad
INTEGRAL_GAIN = 0.3  # per control step, of the observed pose error


class HoldPosePolicy(ScriptedBase):
    """Hold the home pose with the core's inverse kinematics at the measured shape, plus an integral of the
    observed pose error; ``stiff`` holds 60 deg, ``compliant`` 3 deg."""

    kinds = tuple(SHAPES)

    def __init__(self, kind: str, env: Any) -> None:
        super().__init__(kind, env)
        self.home_q = np.asarray(env.unwrapped.robot.sim.home_pose[2:5], dtype=float)

    def reset(self, obs: NDArray[np.float32]) -> None:
        self.start(float(LAYOUT.read(obs, "delta")[0]))
        self.bias = np.zeros(3)

    def __call__(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        self.bias += INTEGRAL_GAIN * LAYOUT.read(obs, "pose_error_estimate")
        delta = float(LAYOUT.read(obs, "delta")[0])
        return self.action(self.inputs(self.home_q + self.bias, delta), SHAPES[self.kind])


register(TaskSpec("PPS-HoldPose-v0", HoldPosePolicy))

"""What every scripted shape policy shares: the checks on the env, and turning a desired set of actuator
inputs and a shape into an action in actuator mode (the commanded targets are tracked here as the robot
tracks them, so the action reaches the inputs at the actuators' speed limit)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from pps_gym.core import InfeasiblePoseError, inverse_position, sensed_shape
from pps_gym.envs.robot import ACTUATOR_SPEED, SHAPE_SPEED

__all__ = ["Observation", "ScriptedBase", "model_shape"]

Array = NDArray[np.float64]
#: an observation as a policy gets it (float32 from the env, float64 in analyses)
Observation = NDArray[np.floating]


def model_shape(delta: float) -> float:
    """A sensed shape angle (rad) as the scripted policies' models take it: at least 1e-3 rad
    (:func:`~pps_gym.core.sensed_shape`)."""
    return sensed_shape(delta, floor=1e-3)


class ScriptedBase:
    """Base of the scripted policies: ``kinds`` names the policies a subclass implements."""

    kinds: tuple[str, ...] = ()

    def __init__(self, kind: str, env: Any) -> None:
        if kind not in self.kinds:
            raise ValueError(f"kind must be one of {self.kinds}, got {kind!r}")
        base = env.unwrapped
        if base.robot.control_mode != "actuator":
            raise ValueError("scripted policies need control_mode='actuator'")
        if base.robot.shape_action != "rate":
            raise ValueError("scripted policies need shape_action='rate'")
        self.kind = kind
        self.design = base.design
        self.home_inputs = base.robot.sim.home_inputs.copy()
        self.dt = base.robot.dt
        self.fixed_shape = base.fixed_shape

    def reset(self, obs: Observation) -> None:
        """Begin an episode whose first observation is ``obs`` (a subclass calls
        :meth:`~pps_agents.scripted.ScriptedBase.start`)."""
        raise NotImplementedError

    def __call__(self, obs: Observation) -> NDArray[np.float32]:
        """The action for the observation ``obs``."""
        raise NotImplementedError

    def start(self, delta: float) -> None:
        """Begin an episode at the home inputs and the measured shape ``delta`` (rad)."""
        self.l_cmd = self.home_inputs.copy()
        self.delta_cmd = delta

    def follow(self, l_cmd: Array, delta_cmd: float) -> None:
        """Continue from the commanded inputs ``l_cmd`` (m) and shape ``delta_cmd`` (rad) the robot has, where
        someone else changed this policy's last action (``pps_agents.ppo.residual``)."""
        self.l_cmd = np.array(l_cmd, dtype=float)
        self.delta_cmd = float(delta_cmd)

    def inputs(self, q: Array, delta: float) -> Array:
        """Actuator inputs of the pose q = (z, psi, theta) at the shape ``delta`` (the commanded ones when
        the pose is out of reach)."""
        try:
            return np.asarray(inverse_position(self.design.with_shape(delta=model_shape(delta)), *q))
        except InfeasiblePoseError:
            return self.l_cmd

    def action(self, l_des: Array, shape: float) -> NDArray[np.float32]:
        """The action moving the commanded inputs towards ``l_des`` (m) and the shape towards ``shape`` (rad)."""
        step = ACTUATOR_SPEED * self.dt
        a = np.clip((l_des - self.l_cmd) / step, -1.0, 1.0)
        self.l_cmd = self.l_cmd + a * step
        a_shape = 0.0
        if self.fixed_shape is None:
            shape_step = SHAPE_SPEED * self.dt
            a_shape = float(np.clip((shape - self.delta_cmd) / shape_step, -1.0, 1.0))
            self.delta_cmd += a_shape * shape_step
        return np.array([*a, a_shape], dtype=np.float32)

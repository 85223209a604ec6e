"""Scripted shape policies for PPS-Track-v0, built on the analytic core.

Both follow the target MP pose of the observation with the core's inverse kinematics at the measured
shape: the path's pose one step ahead, plus an integral of the observed pose error (target minus the
forward kinematics of the measured inputs), which removes what the model sees, such as the sag of the
actuator springs under the weight. What the rigid model cannot see (the limbs' deflection under the
loads and the weight) stays. They differ only in the base shape: ``stiff`` holds 60 deg (the star
shape), ``compliant`` 3 deg.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from pps_gym.core import InfeasiblePoseError, inverse_position
from pps_gym.envs.robot import ACTUATOR_SPEED, SHAPE_SPEED
from pps_gym.envs.thresholds import COMPLIANT_TARGET, STAR_SHAPE
from pps_gym.envs.track_env import TRACK_OBS_LAYOUT

__all__ = ["TRACK_POLICIES", "TrackScriptedPolicy"]

Array = NDArray[np.float64]
TRACK_POLICIES = {"stiff": STAR_SHAPE, "compliant": COMPLIANT_TARGET}  # name -> shape held, rad
INTEGRAL_GAIN = 0.3  # per control step, of the observed pose error


def _get(obs: Array, name: str) -> Array:
    return np.asarray(obs[TRACK_OBS_LAYOUT[name][0]], dtype=float)


class TrackScriptedPolicy:
    """Callable ``policy(obs) -> action`` with state; call :meth:`reset` with the first observation."""

    def __init__(self, kind: str, env: Any) -> None:
        if kind not in TRACK_POLICIES:
            raise ValueError(f"kind must be one of {sorted(TRACK_POLICIES)}, got {kind!r}")
        base = env.unwrapped
        if base.robot.control_mode != "actuator":
            raise ValueError("scripted policies need control_mode='actuator'")
        self.kind = kind
        self.design = base.design
        self.home_inputs = base.robot.sim.home_inputs.copy()
        self.dt = base.robot.dt
        self.fixed_shape = base.fixed_shape

    def reset(self, obs: Array) -> None:
        self.l_cmd = self.home_inputs.copy()
        self.delta_cmd = float(_get(obs, "delta")[0])
        self.bias = np.zeros(3)  # integral of the observed pose error (m, rad, rad)

    def __call__(self, obs: Array) -> NDArray[np.float32]:
        # aim at the target one step ahead: the action moves the targets during the coming step
        self.bias += INTEGRAL_GAIN * _get(obs, "pose_error_estimate")
        q = _get(obs, "target_pose") + _get(obs, "target_pose_rate") * self.dt + self.bias
        delta = float(_get(obs, "delta")[0])
        try:
            l_des = np.asarray(inverse_position(self.design.with_shape(delta=max(delta, 1e-3)), *q))
        except InfeasiblePoseError:
            l_des = self.l_cmd
        step = ACTUATOR_SPEED * self.dt
        a = np.clip((l_des - self.l_cmd) / step, -1.0, 1.0)
        self.l_cmd = self.l_cmd + a * step
        a_shape = 0.0
        if self.fixed_shape is None:
            shape_step = SHAPE_SPEED * self.dt
            a_shape = float(np.clip((TRACK_POLICIES[self.kind] - self.delta_cmd) / shape_step, -1.0, 1.0))
            self.delta_cmd += a_shape * shape_step
        return np.array([*a, a_shape], dtype=np.float32)

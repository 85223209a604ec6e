"""Scripted shape policies for PPS-Flush-v0, built on the analytic core.

All three turn the tool to the estimated plate normal, descend until the F/T sensor feels the plate,
then press with a force controller on the sensed normal force and an active rotational compliance
(the commanded tilt follows the sensed moment about the tool tip), and differ only in the base shape:
``stiff`` holds 60 deg, ``compliant`` 3 deg, ``switch`` 60 deg until the first contact and 3 deg after.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from pps_gym.core import InfeasiblePoseError, inverse_position
from pps_gym.core.rotations import euler_zyx
from pps_gym.envs.flush_env import FLUSH_OBS_LAYOUT
from pps_gym.envs.robot import ACTUATOR_SPEED, SHAPE_SPEED
from pps_gym.envs.thresholds import COMPLIANT_TARGET, STAR_SHAPE

__all__ = ["FLUSH_POLICIES", "FlushScriptedPolicy"]

Array = NDArray[np.float64]
FLUSH_POLICIES = ("stiff", "compliant", "switch")
DESCENT_SPEED = 0.006  # m/s along the estimated normal until contact
SENSED_CONTACT_FORCE = 1.5  # N along the estimated normal: contact
FORCE_GAIN = 4e-6  # m per N per control step: the pressing admittance
PRESS_STEP = 1e-4  # m: largest pressing correction per control step
MOMENT_GAIN = 2e-3  # rad per N m per control step: the active rotational compliance
TILT_RATE = 0.1  # rad/s towards the estimated normal before contact


def _get(obs: Array, name: str) -> Array:
    return np.asarray(obs[FLUSH_OBS_LAYOUT[name][0]], dtype=float)


class FlushScriptedPolicy:
    """Callable ``policy(obs) -> action`` with state; call :meth:`reset` with the first observation."""

    def __init__(self, kind: str, env: Any) -> None:
        if kind not in FLUSH_POLICIES:
            raise ValueError(f"kind must be one of {FLUSH_POLICIES}, got {kind!r}")
        base = env.unwrapped
        if base.robot.control_mode != "actuator":
            raise ValueError("scripted policies need control_mode='actuator'")
        self.kind = kind
        self.design = base.design
        self.length = base.robot.peg.length
        self.target_force = base.reward_weights.target_force
        self.home_inputs = base.robot.sim.home_inputs.copy()
        self.dt = base.robot.dt
        self.fixed_shape = base.fixed_shape

    def reset(self, obs: Array) -> None:
        self.l_cmd = self.home_inputs.copy()
        self.delta_cmd = float(_get(obs, "delta")[0])
        self.q = np.array([float(_get(obs, "mp_position_estimate")[2]), 0.0, 0.0])
        self.contact = False

    def shape_target(self) -> float:
        if self.kind == "stiff":
            return STAR_SHAPE
        if self.kind == "compliant":
            return COMPLIANT_TARGET
        return COMPLIANT_TARGET if self.contact else STAR_SHAPE

    def _sensed(self, obs: Array) -> tuple[float, Array]:
        """Sensed normal force on the tool (N, along the estimated plate normal) and moment about its tip (N m)."""
        rot = euler_zyx(*_get(obs, "mp_orientation_estimate"))
        force = -(rot @ _get(obs, "force"))  # the F/T reads the reaction
        moment = -(rot @ _get(obs, "torque"))
        moment_tip = moment + np.cross(self.length * rot[:, 2], force)
        tilt = _get(obs, "plate_tilt_estimate")
        return float(force @ euler_zyx(tilt[0], tilt[1], 0.0)[:, 2]), moment_tip

    def __call__(self, obs: Array) -> NDArray[np.float32]:
        normal_force, moment = self._sensed(obs)
        self.contact |= normal_force > SENSED_CONTACT_FORCE
        if not self.contact:
            self.q[0] -= DESCENT_SPEED * self.dt
            tilt = _get(obs, "plate_tilt_estimate")
            self.q[1:] += np.clip(tilt - self.q[1:], -TILT_RATE * self.dt, TILT_RATE * self.dt)
        else:
            self.q[0] += float(np.clip(FORCE_GAIN * (normal_force - self.target_force), -PRESS_STEP, PRESS_STEP))
            self.q[1:] += MOMENT_GAIN * moment[:2]
        delta = float(_get(obs, "delta")[0])
        try:
            l_des = np.asarray(inverse_position(self.design.with_shape(delta=max(delta, 1e-3)), *self.q))
        except InfeasiblePoseError:
            l_des = self.l_cmd
        step = ACTUATOR_SPEED * self.dt
        a = np.clip((l_des - self.l_cmd) / step, -1.0, 1.0)
        self.l_cmd = self.l_cmd + a * step
        a_shape = 0.0
        if self.fixed_shape is None:
            shape_step = SHAPE_SPEED * self.dt
            a_shape = float(np.clip((self.shape_target() - self.delta_cmd) / shape_step, -1.0, 1.0))
            self.delta_cmd += a_shape * shape_step
        return np.array([*a, a_shape], dtype=np.float32)

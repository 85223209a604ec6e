"""Scripted shape policies for PPS-Flush-v0, built on the analytic core.

``stiff``, ``compliant`` and ``switch`` share one press controller and differ only in the base shape
(``stiff`` 60 deg, ``compliant`` 3 deg, ``switch`` 60 deg until the first contact and 3 deg after):
turn the tool to the estimated plate normal, descend until the F/T sensor feels the plate, then press
with a force controller on the sensed normal force. The controller has no rotational feedback: the
only compliance about y is the mechanism's. While the sensed moment says the tool bears on an edge,
the force set-point ramps up (to ``FORCE_LIMIT``) until the face lies flat.

``stiff_active`` is the stiff shape with an active rotational compliance instead of the ramp: the
commanded tilt follows the sensed moment about the tool tip, so software does what the compliant
shape does mechanically (the reference for what an F/T moment loop buys).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from pps_gym.core.rotations import euler_zyx
from pps_gym.envs import FLUSH_OBS_LAYOUT
from pps_gym.envs.thresholds import COMPLIANT_TARGET, STAR_SHAPE

from .base import Observation, ScriptedBase

__all__ = ["FLUSH_POLICIES", "FlushScriptedPolicy"]

Array = NDArray[np.float64]
#: the names of the scripted policies of PPS-Flush-v0
FLUSH_POLICIES = ("stiff", "compliant", "switch", "stiff_active")
DESCENT_SPEED = 0.006  # m/s along the estimated normal until contact
SENSED_CONTACT_FORCE = 1.5  # N along the estimated normal: contact
FORCE_GAIN = 4e-6  # m per N per control step: the pressing admittance
PRESS_STEP = 1e-4  # m: largest pressing correction per control step
MOMENT_GAIN = 2e-3  # rad per N m per control step: the active rotational compliance
TILT_RATE = 0.1  # rad/s towards the estimated normal before contact
EDGE_MOMENT = 0.8  # sensed |moment about y| / (normal force * half width) above which the tool is on an edge
FORCE_RAMP = 1.0  # N per control step: how fast the set-point rises while the tool is on an edge
FORCE_LIMIT = 80.0  # N: the set-point's ceiling (below the task's damage force)
SET_POINT_REACHED = 5.0  # N: the set-point only rises once the sensed force is this close to it


def _get(obs: Observation, name: str) -> Array:
    return FLUSH_OBS_LAYOUT.read(obs, name)


class FlushScriptedPolicy(ScriptedBase):
    """Callable ``policy(obs) -> action`` with state; call :meth:`reset` with the first observation."""

    kinds = FLUSH_POLICIES

    def __init__(self, kind: str, env: Any) -> None:
        super().__init__(kind, env)
        self.length = env.unwrapped.robot.tool.length
        self.half_width = env.unwrapped.robot.tool.width / 2
        self.target_force = env.unwrapped.reward_weights.target_force

    def reset(self, obs: Observation) -> None:
        self.start(float(_get(obs, "delta")[0]))
        self.q = np.array([float(_get(obs, "mp_position_estimate")[2]), 0.0, 0.0])
        self.contact = False
        self.force_set = self.target_force

    def shape_target(self) -> float:
        """The shape this policy steers towards now, rad."""
        if self.kind in ("stiff", "stiff_active"):
            return STAR_SHAPE
        if self.kind == "compliant":
            return COMPLIANT_TARGET
        return COMPLIANT_TARGET if self.contact else STAR_SHAPE

    def _sensed(self, obs: Observation) -> tuple[float, Array]:
        """Sensed normal force on the tool (N, along the estimated plate normal) and moment about its tip (N m)."""
        rot = euler_zyx(*_get(obs, "mp_orientation_estimate"))
        force = -(rot @ _get(obs, "force"))  # the F/T reads the reaction
        moment = -(rot @ _get(obs, "torque"))
        moment_tip = moment + np.cross(self.length * rot[:, 2], force)
        tilt = _get(obs, "plate_tilt_estimate")
        return float(force @ euler_zyx(tilt[0], tilt[1], 0.0)[:, 2]), moment_tip

    def _on_edge(self, normal_force: float, moment: Array) -> bool:
        """Whether the sensed moment about y is that of a tool bearing on one edge of its face."""
        return abs(float(moment[1])) > EDGE_MOMENT * normal_force * self.half_width

    def __call__(self, obs: Observation) -> NDArray[np.float32]:
        normal_force, moment = self._sensed(obs)
        self.contact |= normal_force > SENSED_CONTACT_FORCE
        if not self.contact:
            self.q[0] -= DESCENT_SPEED * self.dt
            tilt = _get(obs, "plate_tilt_estimate")
            self.q[1:] += np.clip(tilt - self.q[1:], -TILT_RATE * self.dt, TILT_RATE * self.dt)
        else:
            if self.kind == "stiff_active":
                self.q[1:] += MOMENT_GAIN * moment[:2]
            elif normal_force >= self.force_set - SET_POINT_REACHED and self._on_edge(normal_force, moment):
                self.force_set = min(self.force_set + FORCE_RAMP, FORCE_LIMIT)
            self.q[0] += float(np.clip(FORCE_GAIN * (normal_force - self.force_set), -PRESS_STEP, PRESS_STEP))
        return self.action(self.inputs(self.q, float(_get(obs, "delta")[0])), self.shape_target())

"""Scripted shape policies for PPS-Track-v0, built on the analytic core.

Both follow the target MP pose of the observation with the core's inverse kinematics at the measured
shape: the path's pose one step ahead, plus an integral of the observed pose error (target minus the
forward kinematics of the measured inputs), which removes what the model sees, such as the sag of the
actuator springs under the weight. What the rigid model cannot see (the limbs' deflection under the
loads and the weight) stays. They differ only in the base shape: ``stiff`` holds 60 deg (the star
shape), ``compliant`` 3 deg.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from pps_gym.envs import TRACK_OBS_LAYOUT
from pps_gym.envs.thresholds import COMPLIANT_TARGET, STAR_SHAPE

from .base import Observation, ScriptedBase

__all__ = ["TRACK_POLICIES", "TrackScriptedPolicy"]

Array = NDArray[np.float64]
#: the scripted policies of PPS-Track-v0: name -> the shape it holds, rad
TRACK_POLICIES = {"stiff": STAR_SHAPE, "compliant": COMPLIANT_TARGET}
INTEGRAL_GAIN = 0.3  # per control step, of the observed pose error


def _get(obs: Observation, name: str) -> Array:
    return TRACK_OBS_LAYOUT.read(obs, name)


class TrackScriptedPolicy(ScriptedBase):
    """Callable ``policy(obs) -> action`` with state; call :meth:`reset` with the first observation."""

    kinds = tuple(TRACK_POLICIES)

    def reset(self, obs: Observation) -> None:
        self.start(float(_get(obs, "delta")[0]))
        self.bias = np.zeros(3)  # integral of the observed pose error (m, rad, rad)

    def __call__(self, obs: Observation) -> NDArray[np.float32]:
        # aim at the target one step ahead: the action moves the targets during the coming step
        self.bias += INTEGRAL_GAIN * _get(obs, "pose_error_estimate")
        q = _get(obs, "target_pose") + _get(obs, "target_pose_rate") * self.dt + self.bias
        return self.action(self.inputs(q, float(_get(obs, "delta")[0])), TRACK_POLICIES[self.kind])

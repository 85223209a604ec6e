"""Scripted shape policies for PPS-Insert-v0, built on the analytic core.

All three position the peg tip with the core's inverse kinematics (the tip is reached by tilting),
insert along the estimated hole axis with a force-limited descent and a lateral admittance (the tip
target moves along the measured lateral contact force), and differ only in the base shape:

- ``stiff``: delta held at 60 deg (star shape) throughout;
- ``compliant``: delta held near the singular shape (3 deg) throughout;
- ``switch``: 60 deg in free space, 3 deg from the first contact (F/T force along the hole axis
  above 1.5 N) on;
- ``early_switch``: 60 deg in free space, 3 deg from the approach height on (4 mm above the hole top):
  it descends from there only once the shape has arrived, so the peg touches in the compliant shape, and
  its lateral admittance yields 3.3 times as readily. Both were tuned on development seeds 2400-2439
  (``experiments/contact_model/tune_admittance.py``) to lower the peak contact force, which is the peg
  pressing sideways against the chamfer and the wall (the admittance relieves it) and a shape still turning when the peg
  touches. The three reference policies keep the gain of every figure before it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from pps_gym.core import InfeasiblePoseError, inverse_position, tool_inverse
from pps_gym.core.checks import check_range
from pps_gym.core.rotations import euler_zyx
from pps_gym.envs import OBS_LAYOUT
from pps_gym.envs.robot import SHAPE_RANGE
from pps_gym.envs.thresholds import COMPLIANT_TARGET, STAR_SHAPE

from .base import Observation, ScriptedBase, model_shape

__all__ = ["POLICIES", "InsertScriptedPolicy", "height_above_hole_estimate", "sensed_contact"]

Array = NDArray[np.float64]
STIFF, COMPLIANT = STAR_SHAPE, COMPLIANT_TARGET  # rad: the shapes the scripted policies hold
#: the names of the scripted policies of PPS-Insert-v0
POLICIES = ("stiff", "compliant", "switch", "early_switch")
APPROACH_HEIGHT = 0.004  # m above the hole top before descending
DESCENT_SPEED = 0.008  # m/s along the hole axis
FINAL_DEPTH = 0.022  # m
SENSED_CONTACT_FORCE = 1.5  # N along the hole axis on the F/T sensor: the scripted policies sense contact
PUSH_FORCE = 30.0  # N: descend only below it
RETREAT_FORCE = 40.0  # N: back off above it
ADMITTANCE = 6e-5  # m per N per control step, lateral: stiff, compliant and switch
EARLY_ADMITTANCE = 2e-4  # m per N per control step, lateral: early_switch
ADMITTANCE_RANGE = (0.0, 1e-3)  # m per N per control step; above about 5e-4 the target chases the noise
SETTLE = 8  # control steps to wait above the hole for the lateral error to settle
SHAPE_SETTLED = 0.02  # rad: early_switch descends from the approach height once delta is this close to its target


def _get(obs: Observation, name: str) -> Array:
    return OBS_LAYOUT.read(obs, name)


def sensed_contact(obs: Observation) -> tuple[Array, Array]:
    """From an observation: the contact force on the peg (N, world frame; the F/T sensor reads the reaction,
    in the MP frame) and the estimated hole axis (unit, world frame, out of the hole) (3,) each."""
    f_ext = -(euler_zyx(*_get(obs, "mp_orientation_estimate")) @ _get(obs, "force"))
    tilt = _get(obs, "hole_tilt_estimate")
    return f_ext, euler_zyx(tilt[0], tilt[1], 0.0)[:, 2]


def height_above_hole_estimate(obs: Observation) -> float:
    """From an observation: the estimated tip's height above the estimated hole top, along z (m)."""
    return -float(_get(obs, "tip_to_hole_estimate")[2])


class InsertScriptedPolicy(ScriptedBase):
    """Callable ``policy(obs) -> action`` with state; call :meth:`reset` with the first observation."""

    kinds = POLICIES

    def __init__(
        self, kind: str, env: Any, *, admittance: float | None = None, shapes: tuple[float, float] | None = None
    ) -> None:
        """``admittance``: lateral admittance gain (m per N per control step, in ``ADMITTANCE_RANGE``);
        None for the kind's own (``EARLY_ADMITTANCE`` for ``early_switch``, else ``ADMITTANCE``).
        ``shapes``: (positioning, contact) shapes (rad, in ``SHAPE_RANGE``): what ``stiff`` holds, what
        ``compliant`` holds, and what ``switch`` and ``early_switch`` switch between; None for the star
        shape and the compliant target (60 and 3 deg)."""
        super().__init__(kind, env)
        self.tool = env.unwrapped.robot.tool_offset.copy()
        if admittance is None:
            admittance = EARLY_ADMITTANCE if kind == "early_switch" else ADMITTANCE
        self.admittance = check_range("admittance", admittance, *ADMITTANCE_RANGE)
        positioning, contact = (STIFF, COMPLIANT) if shapes is None else shapes
        self.positioning_shape = check_range("shapes[0] (positioning)", positioning, *SHAPE_RANGE)
        self.contact_shape = check_range("shapes[1] (contact)", contact, *SHAPE_RANGE)

    def reset(self, obs: Observation) -> None:
        self.start(float(_get(obs, "delta")[0]))
        self.q = np.array([float(_get(obs, "mp_position_estimate")[2]), 0.0, 0.0])
        self.h: float | None = None  # height of the tip target above the hole top along the axis
        self.shift = np.zeros(3)  # lateral admittance offset of the tip target, m
        self.contact = False
        self.waited = 0

    def shape_target(self) -> float:
        """The shape this policy steers towards now, rad."""
        if self.kind == "stiff":
            return self.positioning_shape
        if self.kind == "compliant":
            return self.contact_shape
        if self.kind == "early_switch":
            near = self.contact or (self.h is not None and self.h <= APPROACH_HEIGHT)
            return self.contact_shape if near else self.positioning_shape
        return self.contact_shape if self.contact else self.positioning_shape

    def __call__(self, obs: Observation) -> NDArray[np.float32]:
        f_ext, axis = sensed_contact(obs)
        force = float(np.linalg.norm(f_ext))
        hole = _get(obs, "hole_position_estimate")
        # the hole pushes back along its axis; disturbances are lateral
        touching = float(f_ext @ axis) > SENSED_CONTACT_FORCE
        self.contact |= touching
        rel = _get(obs, "tip_to_hole_estimate") - self.shift  # target axis minus estimated tip
        if self.h is None:
            self.h = float(-(rel @ axis))  # start where the tip is
        lateral = float(np.linalg.norm(rel - (rel @ axis) * axis))
        if touching:
            self.shift += self.admittance * (f_ext - (f_ext @ axis) * axis)
        delta = float(_get(obs, "delta")[0])
        self.descend(force, lateral, delta)
        target = hole + self.shift + self.h * axis
        design = self.design.with_shape(delta=model_shape(delta))
        try:
            self.q = tool_inverse(design, self.tool, target, guess=self.q)
            l_des = np.asarray(inverse_position(design, *self.q))
        except InfeasiblePoseError:
            l_des = self.l_cmd
        return self.action(l_des, self.shape_target())

    def descend(self, force: float, lateral: float, delta: float) -> None:
        """Move the tip target's height ``self.h`` (m): fast to the approach height, then (once the lateral
        error has settled and, for ``early_switch``, the shape has arrived) down at the descent speed
        while the contact force (N) is below ``PUSH_FORCE``, up when it is above ``RETREAT_FORCE``."""
        assert self.h is not None
        below = self.h < APPROACH_HEIGHT
        shaped = self.kind != "early_switch" or abs(delta - self.shape_target()) < SHAPE_SETTLED
        if self.h > APPROACH_HEIGHT:
            self.h = max(APPROACH_HEIGHT, self.h - 2 * DESCENT_SPEED * self.dt)
        elif force > RETREAT_FORCE:
            self.h += 0.5 * DESCENT_SPEED * self.dt
        elif force < PUSH_FORCE and (below or (shaped and (lateral < 5e-4 or self.waited >= SETTLE))):
            self.h = max(-FINAL_DEPTH, self.h - DESCENT_SPEED * self.dt)
        else:
            self.waited += 1

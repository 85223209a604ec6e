"""The actuators' position servos, whatever the engine: the moving anchors of the actuator springs."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["Servo"]

Array = NDArray[np.float64]


class Servo:
    """The three actuators' position servos: each moves towards its target at no more than ``speed_limit``
    (m/s) and lands on it exactly. Their positions and speeds are the anchors of the actuator springs."""

    def __init__(self, speed_limit: float, dt: float) -> None:
        self.step_limit = speed_limit * dt  # m per physics step
        self.dt = dt
        self.reset(np.zeros(3))

    def reset(self, positions: Array) -> None:
        """Stand still at ``positions`` (m), which are also the targets."""
        self.positions = [float(v) for v in positions]
        self.targets = list(self.positions)
        self.speeds = [0.0, 0.0, 0.0]
        self.moving = False

    def set_targets(self, targets: list[float]) -> None:
        self.targets = list(targets)
        self.moving = self.targets != self.positions or any(self.speeds)

    def advance(self) -> None:
        """One physics step of motion; a servo that has arrived reports speed 0 (one step later)."""
        limit = self.step_limit
        for i, (q, target) in enumerate(zip(self.positions, self.targets, strict=True)):
            move = min(max(target - q, -limit), limit)
            self.positions[i] = target if abs(target - q) <= limit else q + move
            self.speeds[i] = move / self.dt
        self.moving = self.targets != self.positions or any(self.speeds)

"""``RobotTaskEnv``: a robot and a task on one shared simulation, the env only delegating (panda-gym's shape).

The robot (actuation and sensing) and the task (scene, scenarios, disturbances, reward, ends) share the
robot's simulation. The observation is the concatenation, in the order of a layout, of named entries
that the robot and the task provide.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from .robot import CONTROL_PERIOD, Health

__all__ = ["RobotTaskEnv", "Layout", "FramePacer", "observation_size"]

#: name -> (slice, low, high, unit) of each observation entry
Layout = dict[str, tuple[slice, float, float, str]]


def observation_size(layout: Layout) -> int:
    """The number of values in an observation laid out by ``layout``."""
    return max(sl.stop for sl, *_ in layout.values())


@dataclass
class FramePacer:
    """Holds frames to at most ``fps`` per second of real time (human-mode rendering).

    ``wait`` sleeps until one period (1 / ``fps`` s) after the last frame, or not at all when that moment
    has passed (a slow step is not made slower), then takes the time of this frame. ``clock`` (s) and
    ``sleep`` are ``time.perf_counter`` and ``time.sleep`` unless a test passes its own.
    """

    fps: float
    clock: Callable[[], float] = time.perf_counter
    sleep: Callable[[float], None] = time.sleep
    #: ``clock()`` at the last frame, s; -inf before the first, which therefore never waits
    last_frame: float = -math.inf

    def wait(self) -> float:
        """Wait for this frame's moment; returns the seconds slept (0 if the caller was late)."""
        wait = self.last_frame + 1.0 / self.fps - self.clock()
        if wait > 0:
            self.sleep(wait)
        self.last_frame = self.clock()
        return max(wait, 0.0)


class RobotTaskEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
    """A Gymnasium env over a ``robot`` and a ``task`` that share ``robot.sim``.

    ``step``: the robot checks the action, the task applies its disturbances, the robot acts and the
    simulation runs one control period, the task reads the physics, the robot senses and the task scores
    the step. ``reset``: the robot goes home, the task sets up its scenario, the robot senses.
    """

    #: ``render_fps`` is one frame per env step: 1 / ``CONTROL_PERIOD``
    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["human", "rgb_array"],
        "render_fps": round(1 / CONTROL_PERIOD),
    }

    def __init__(
        self, robot: Any, task: Any, layout: Layout, render_mode: str | None, render_size: tuple[int, int], camera: Any
    ) -> None:
        if task.sim is not robot.sim:
            raise ValueError("the robot and the task must share one simulation")
        self.robot, self.task, self.layout = robot, task, layout
        self.render_mode, self.render_size, self.camera = render_mode, render_size, camera
        size = observation_size(layout)
        low, high = np.empty(size, np.float32), np.empty(size, np.float32)
        for sl, lo, hi, _ in layout.values():
            low[sl], high[sl] = lo, hi
        self.observation_space = spaces.Box(low, high, (size,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (4,), np.float32)
        self._pacer = FramePacer(self.metadata["render_fps"])
        self._started = False
        self._closed = False
        if render_mode == "human":
            robot.sim.show_camera(camera)

    @property
    def dt(self) -> float:
        """Duration of one env step, s (the control period: ``CONTROL_PERIOD`` = 40 ms)."""
        return self.robot.dt

    def _observe(self, m: Any) -> NDArray[np.float32]:
        parts = {**self.robot.observation(m), **self.task.observation(m)}
        obs = np.concatenate([np.asarray(parts[name], dtype=float).ravel() for name in self.layout])
        return np.clip(obs.astype(np.float32), self.observation_space.low, self.observation_space.high)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.robot.reset(self.np_random)
        self.task.reset(self.np_random, options)
        m = self.robot.sense(self.np_random, self.task.ft_noise, stepped=False)
        info = self.task.reset_info(m, Health(True))
        self._started = True
        if self.render_mode == "human":
            self.render()
        return self._observe(m), info

    def step(self, action: Any):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = self.robot.check_action(action)
        self.task.before_step(self.np_random, self.robot.peg.length)
        self.robot.apply(a)
        self.robot.sim.control_step()
        self.task.after_physics()
        m = self.robot.sense(self.np_random, self.task.ft_noise)
        result = self.task.evaluate(self.robot, m, a)
        if self.render_mode == "human":
            self.render()
        return self._observe(m), result.reward, result.terminated, False, result.info

    def render(self) -> NDArray[np.uint8] | None:
        """``rgb_array``: the frame (height, width, 3) seen by the camera. ``human``: the GUI shows the
        scene; this waits so that frames come at ``render_fps`` (real time), and returns None. Human mode
        renders on every ``step`` and ``reset`` by itself, as Gymnasium specifies."""
        if self.render_mode == "rgb_array":
            return self.robot.sim.render(*self.render_size, self.camera)
        if self.render_mode == "human":
            self._pacer.wait()
        return None

    def close(self) -> None:
        if not self._closed:
            self.robot.close()
            self._closed = True

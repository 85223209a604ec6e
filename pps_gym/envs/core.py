"""The task interface and ``RobotTaskEnv``: a robot and a task on one shared simulation, the env only
delegating (panda-gym's ``RobotTaskEnv``; dm_control's narrow ``Task`` with the physics passed in).

The robot (actuation and sensing, :class:`~pps_gym.envs.robot.PPSRobot`) and the task (:class:`Task`: its
fixtures, scenarios, disturbances, reward, ends and info) share the robot's
:class:`~pps_gym.sim.WorkCell`. The observation is the concatenation, in the order of the task's
:class:`~pps_gym.envs.layout.ObsLayout`, of named entries that the robot and the task provide.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import ArrayLike, NDArray

from ..sim import Camera, ToolSpec, WorkCell
from .layout import ObsEntry, ObsLayout
from .robot import CONTROL_PERIOD, HEAD_ENTRIES, TAIL_ENTRIES, Health, Measurement, PPSRobot

__all__ = [
    "ROBOT_INFO_KEYS",
    "EpisodeMetric",
    "FramePacer",
    "RobotTaskEnv",
    "StepResult",
    "Task",
    "reward_info_keys",
    "robot_info",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StepResult:
    """A step's outcome for the env: the reward, whether the episode ends, and the step's info."""

    reward: float
    terminated: bool
    info: dict[str, Any]


@dataclass(frozen=True)
class EpisodeMetric:
    """A number an evaluation reports per episode: the final info's ``key`` times ``scale``, shown as ``label``."""

    key: str
    label: str
    scale: float = 1.0


#: info key -> meaning and unit of the entries every task's info carries (:func:`robot_info`)
ROBOT_INFO_KEYS: dict[str, str] = {
    "delta": "rad: measured base shape angle",
    "stiffness": "N m/rad: rotational stiffness about y at the estimated tip (1 / the compliance observed)",
    "physics_ok": "bool: the physics guard found no fault (a fault ends the episode as a failure)",
    "physics_reason": "str: what the guard flagged, empty when physics_ok",
    "reward_terms": "dict term -> reward part; the reward is their sum",
}


def reward_info_keys(terms: tuple[str, ...]) -> dict[str, str]:
    """The flat info keys ``reward_<term>`` of a task's reward ``terms``, with their meaning."""
    return {f"reward_{t}": f"float: the {t} part of the reward (as in reward_terms)" for t in terms}


def robot_info(m: Measurement, health: Health, terms: dict[str, float]) -> dict[str, Any]:
    """The info entries every task shares (:data:`ROBOT_INFO_KEYS`): ``delta`` (rad), ``stiffness``
    (N m/rad, about y at the estimated tip), ``physics_ok``, ``physics_reason``, ``reward_terms`` and each
    term as ``reward_<term>``."""
    return {
        "delta": float(m.delta),
        "stiffness": 1.0 / float(m.compliance_ry),
        "physics_ok": bool(health.ok),
        "physics_reason": str(health.reason),
        "reward_terms": terms,
        **{f"reward_{name}": float(value) for name, value in terms.items()},
    }


class Task(ABC):
    """A task on the shared :class:`~pps_gym.sim.WorkCell`: what it adds to the cell, its episodes and how
    it scores them. The env calls, per episode and per step:

    - ``__init__(sim, ...)`` once: the task adds its fixtures to ``sim`` (:meth:`~pps_gym.sim.WorkCell.add_fixture`);
    - :meth:`reset` after the robot went home: draw (or take from ``options["scenario"]``) the episode's
      scenario from the env's ``rng`` and place the fixtures;
    - :meth:`before_physics` before each control step: apply the task's disturbances;
    - :meth:`after_physics` after it: read the simulator's truth (contacts, the tool's pose);
    - :meth:`observation` with the robot's measurement: the task's entries, named as in ``entries``;
    - :meth:`evaluate`: the reward (the sum of ``reward_terms``), whether the episode ends, and the info
      (:meth:`info`: ``is_success``, the task's own entries from :meth:`task_info`, and the robot's);
    - :meth:`reset_info`: the reset's info (the same keys at the start state, and ``scenario``).

    Class attributes: ``tool`` (what the robot carries under the MP), ``entries`` (the task's observation
    entries, between the robot's :data:`~pps_gym.envs.robot.HEAD_ENTRIES` and
    :data:`~pps_gym.envs.robot.TAIL_ENTRIES`), ``reward_terms``, ``info_keys`` (every key of every step's
    info and of the reset info, which adds ``scenario``) and ``episode_metrics`` (what an evaluation
    reports of an episode's final info, besides ``is_success``).
    """

    tool: ClassVar[ToolSpec] = ToolSpec()
    entries: ClassVar[tuple[ObsEntry, ...]]
    reward_terms: ClassVar[tuple[str, ...]]
    info_keys: ClassVar[Mapping[str, str]]
    episode_metrics: ClassVar[tuple[EpisodeMetric, ...]] = ()

    def __init__(self, sim: WorkCell) -> None:
        self.sim = sim
        #: the episode's scenario (set by :meth:`reset`; the reset info's ``scenario``)
        self.scenario: Any = None

    @classmethod
    def layout(cls) -> ObsLayout:
        """The observation layout: the robot's head entries, the task's ``entries``, the robot's tail."""
        return ObsLayout([*HEAD_ENTRIES, *cls.entries, *TAIL_ENTRIES])

    @property
    def observation_layout(self) -> ObsLayout:
        """This task's observation layout (a task whose entries depend on its arguments overrides it)."""
        return self.layout()

    @property
    @abstractmethod
    def ft_noise(self) -> tuple[float, float]:
        """White noise of the F/T sensor (N, N m) that the robot's sensing adds."""

    @abstractmethod
    def reset(self, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        """Begin an episode: its scenario from ``rng`` or ``options["scenario"]``, the fixtures placed."""

    def before_physics(self, rng: np.random.Generator) -> None:  # noqa: B027  (no disturbance by default)
        """Apply the task's disturbances for the coming control step (default: none)."""

    @abstractmethod
    def after_physics(self) -> None:
        """Read what the task needs from the simulation after a control step."""

    @abstractmethod
    def observation(self, m: Measurement) -> dict[str, Array]:
        """The task's observation entries by name, from the robot's measurement ``m``."""

    @abstractmethod
    def evaluate(self, robot: PPSRobot, m: Measurement, action: Array) -> StepResult:
        """Score the step from the robot (its health), its measurement ``m`` and the applied ``action``."""

    @abstractmethod
    def task_info(self) -> dict[str, Any]:
        """The task's own entries of the info (``info_keys`` after ``is_success`` and before the robot's), from
        its state after the last step or the reset."""

    def info(self, m: Measurement, health: Health, success: bool, terms: dict[str, float] | None) -> dict[str, Any]:
        """A step's info (``info_keys``): ``is_success``, :meth:`task_info` and the robot's entries
        (:func:`~pps_gym.envs.core.robot_info`); ``terms`` None (the reset): every reward term 0."""
        terms = dict(terms) if terms is not None else dict.fromkeys(self.reward_terms, 0.0)
        return {"is_success": bool(success), **self.task_info(), **robot_info(m, health, terms)}

    def reset_info(self, m: Measurement, health: Health) -> dict[str, Any]:
        """The reset's info: the step info's keys at the start state, and ``scenario``."""
        return {**self.info(m, health, False, None), "scenario": self.scenario}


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
    metadata: dict[str, Any] = {  # noqa: RUF012  (Gymnasium declares it an instance variable)
        "render_modes": ["human", "rgb_array"],
        "render_fps": round(1 / CONTROL_PERIOD),
    }

    def __init__(
        self,
        robot: PPSRobot,
        task: Task,
        render_mode: str | None,
        render_size: tuple[int, int],
        camera: Camera,
    ) -> None:
        if task.sim is not robot.sim:
            raise ValueError("the robot and the task must share one simulation")
        self.robot, self.task = robot, task
        self.layout = task.observation_layout
        self.render_mode, self.render_size, self.camera = render_mode, render_size, camera
        self.observation_space = spaces.Box(self.layout.low, self.layout.high, (self.layout.size,), np.float32)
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

    def _observe(self, m: Measurement) -> NDArray[np.float32]:
        parts = {**self.robot.observation(m), **self.task.observation(m)}
        obs = np.concatenate([np.asarray(parts[name], dtype=float).ravel() for name in self.layout])
        return np.clip(obs.astype(np.float32), self.layout.low, self.layout.high)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Begin an episode: the robot goes home, the task draws its scenario from the env's ``np_random``
        (seeded by ``seed``) or takes ``options["scenario"]``; returns the observation and the reset info."""
        super().reset(seed=seed)
        self.robot.reset(self.np_random)
        self.task.reset(self.np_random, options)
        m = self.robot.sense(self.np_random, self.task.ft_noise, stepped=False)
        info = self.task.reset_info(m, Health(True))
        self._started = True
        if self.render_mode == "human":
            self.render()
        return self._observe(m), info

    def step(self, action: ArrayLike) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """One control period (``dt``, 40 ms) under ``action`` in [-1, 1]^4: (observation, reward, terminated,
        truncated, info); truncation is the registered time limit's (Gymnasium's ``TimeLimit``)."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = self.robot.check_action(action)
        self.task.before_physics(self.np_random)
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
        """Disconnect the simulation (again: nothing)."""
        if not self._closed:
            self.robot.close()
            self._closed = True

"""``PPSTaskEnv``: the arguments every 3-PPS task shares (design, control, shape, physics, rendering).

It validates them, builds the :class:`~pps_gym.envs.robot.PPSRobot` (and so the simulation), asks the
subclass for its task on the robot's simulation and hands both to :class:`~pps_gym.envs.core.RobotTaskEnv`.
Each task's env (``PPSInsertEnv``, ``PPSTrackEnv``, ``PPSFlushEnv``) adds its own arguments.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core import Design
from ..core.checks import check_range
from ..sim import Camera, InsertionSim, PegSpec, SimConfig
from .config import from_mapping, values_in_range
from .core import Layout, RobotTaskEnv, observation_size
from .robot import SHAPE_ACTIONS, SHAPE_RANGE, PPSRobot

__all__ = [
    "DEFAULT_DESIGN",
    "PPSTaskEnv",
    "ROBOT_ENTRIES",
    "TAIL_ENTRIES",
    "observed",
    "task_layout",
    "with_critic_entries",
]


#: a = b = 125 mm, star shape, gamma = 60 deg: G = sqrt(3)/4 a tan(gamma) = 93.75 mm below the MP
#: centre, where the default 94 mm tool has its tip (the remote centre of compliance at the tip).
DEFAULT_DESIGN = Design(0.125, 0.125, math.radians(60.0), math.radians(60.0))

#: the robot's observation entries that open every layout: name -> (size, low, high, unit)
ROBOT_ENTRIES: dict[str, tuple[int, float, float, str]] = {
    "actuator_position": (3, 0.0, 0.8, "m"),
    "actuator_velocity": (3, -1.0, 1.0, "m/s"),
    "delta": (1, 0.0, math.pi / 2, "rad"),
    "force": (3, -100.0, 100.0, "N, MP frame, tared, filtered"),
    "torque": (3, -10.0, 10.0, "N m, MP frame, tared, filtered"),
    "mp_position_estimate": (3, -1.0, 1.0, "m, forward kinematics of measured inputs"),
    "mp_orientation_estimate": (3, -math.pi / 2, math.pi / 2, "rad, psi, theta, phi"),
}
#: the robot's entries that close every layout
TAIL_ENTRIES: dict[str, tuple[int, float, float, str]] = {
    "log10_compliance": (2, -12.0, 4.0, "log10 m/N (tip lateral x), log10 rad/(N m) (about y)"),
    "previous_action": (4, -1.0, 1.0, "-"),
}


def task_layout(task_entries: dict[str, tuple[int, float, float, str]]) -> Layout:
    """The observation layout (name -> (slice, low, high, unit)): the robot's entries, the task's
    ``task_entries`` (name -> (size, low, high, unit)), then the robot's compliance and previous action."""
    return _appended({}, {**ROBOT_ENTRIES, **task_entries, **TAIL_ENTRIES})


def _appended(layout: Layout, entries: dict[str, tuple[int, float, float, str]]) -> Layout:
    """``layout`` followed by ``entries`` (name -> (size, low, high, unit)), each sliced after the last."""
    extended = dict(layout)
    start = observation_size(layout) if layout else 0
    for name, (size, low, high, unit) in entries.items():
        extended[name] = (slice(start, start + size), low, high, unit)
        start += size
    return extended


def with_critic_entries(layout: Layout, critic_entries: dict[str, tuple[int, float, float, str]]) -> Layout:
    """``layout`` followed by ``critic_entries`` (name -> (size, low, high, unit)): simulator state that only
    an asymmetric critic reads. The actor's layout stays a prefix, so its entries keep their slices."""
    for name in critic_entries:
        if name in layout:
            raise ValueError(f"critic entry {name!r} is already an entry of the layout")
    return _appended(layout, critic_entries)


def observed(obs: ArrayLike, name: str, layout: Layout) -> NDArray[np.float64]:
    """The entries ``name`` of the observation ``obs`` laid out by ``layout`` (a task's ``OBS_LAYOUT``), in
    the layout's units, as float64; a name the layout lacks is a KeyError that lists the names it has."""
    if name not in layout:
        raise KeyError(f"name must be one of the observation's entries {list(layout)}, got {name!r}")
    return np.asarray(np.asarray(obs)[layout[name][0]], dtype=float)


def _camera(
    target: tuple[float, float, float] | None,
    distance: float | None,
    yaw: float | None,
    pitch: float | None,
    roll: float | None,
) -> Camera:
    """The render camera from the env's ``render_*`` kwargs (None: the default view of the whole robot)."""
    given = {"target": target, "distance": distance, "yaw": yaw, "pitch": pitch, "roll": roll}
    return Camera(**{k: v for k, v in given.items() if v is not None})


#: most start shapes an env takes: each is a settled state saved when the env is built (2 s of physics)
MAX_START_SHAPES = 32


def _start_shapes(value: Any, fixed_shape: float | None) -> tuple[float, ...] | None:
    """``start_shapes`` checked: None, or 1 to ``MAX_START_SHAPES`` shapes in ``SHAPE_RANGE`` (rad)."""
    if value is None:
        return None
    if fixed_shape is not None:
        raise ValueError("start_shapes needs a switchable shape: it must be None when fixed_shape is set")
    return values_in_range("start_shapes", value, (1, MAX_START_SHAPES), *SHAPE_RANGE, "rad")


class PPSTaskEnv(RobotTaskEnv):
    """A 3-PPS task env: the shared arguments, validated (errors name the argument and its range).

    Subclasses implement :meth:`make_task` (the task on the robot's simulation), set ``layout`` and
    ``tool`` (the :class:`~pps_gym.sim.PegSpec` under the MP), take their own arguments and the shared
    ones as ``**shared`` (as Gymnasium's MuJoCo envs hand theirs to ``MujocoEnv``), validate their own and
    then call ``self._build(locals(), shared)``, which keeps all of them for pickling and runs this
    constructor.
    """

    layout: Layout
    tool: PegSpec = PegSpec()

    def __init__(
        self,
        design: Design | None = None,
        control_mode: str = "actuator",
        fixed_shape: float | None = None,
        render_mode: str | None = None,
        render_width: int = 320,
        render_height: int = 240,
        sim_config: SimConfig | dict[str, Any] | None = None,
        render_target_position: tuple[float, float, float] | None = None,
        render_distance: float | None = None,
        render_yaw: float | None = None,
        render_pitch: float | None = None,
        render_roll: float | None = None,
        scenery: bool = True,
        shape_action: str = "rate",
        start_shapes: tuple[float, ...] | None = None,
    ) -> None:
        if design is not None and not isinstance(design, Design):
            raise ValueError(f"design must be a pps_gym.core.Design, got {type(design).__name__}")
        self.design = design or DEFAULT_DESIGN
        if control_mode not in ("actuator", "pose"):
            raise ValueError(f"control_mode must be 'actuator' or 'pose', got {control_mode!r}")
        if shape_action not in SHAPE_ACTIONS:
            raise ValueError(f"shape_action must be one of {SHAPE_ACTIONS}, got {shape_action!r}")
        if fixed_shape is not None:
            fixed_shape = check_range("fixed_shape", fixed_shape, *SHAPE_RANGE)
        self.fixed_shape = fixed_shape
        self.start_shapes = _start_shapes(start_shapes, fixed_shape)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}")
        for name, v in (("render_width", render_width), ("render_height", render_height)):
            if not isinstance(v, int) or not 16 <= v <= 2048:
                raise ValueError(f"{name} must be an integer in [16, 2048] pixels, got {v!r}")
        camera = _camera(render_target_position, render_distance, render_yaw, render_pitch, render_roll)
        if not isinstance(scenery, bool):
            raise ValueError(f"scenery must be True or False, got {scenery!r}")
        physics = from_mapping(SimConfig, sim_config, "sim_config")
        robot = PPSRobot(
            self.design,
            control_mode,
            fixed_shape,
            gui=render_mode == "human",
            physics=physics,
            scenery=scenery,
            tool=self.tool,
            shape_action=shape_action,
        )
        task = self.make_task(robot.sim)
        if self.start_shapes:  # after the task's scene: a saved state holds every body
            robot.add_start_shapes(self.start_shapes)
        super().__init__(robot, task, self.layout, render_mode, (render_width, render_height), camera)

    def _build(self, arguments: dict[str, Any], shared: dict[str, Any]) -> None:
        """Record a subclass constructor's own ``arguments`` (its ``locals()``) and the ``shared`` ones
        (pickling rebuilds the env from them) and run this constructor on the shared ones; an argument
        no task takes raises ``TypeError`` naming it."""
        own = {k: v for k, v in arguments.items() if k not in ("self", "__class__", "shared")}
        self._kwargs = {**own, **shared}
        PPSTaskEnv.__init__(self, **shared)

    def make_task(self, sim: InsertionSim) -> Any:
        """The task on ``sim`` (it adds its scene objects there)."""
        raise NotImplementedError

    def __getstate__(self) -> dict[str, Any]:
        return {"kwargs": self._kwargs}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"])  # type: ignore[misc]

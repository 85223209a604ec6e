"""``PPSTaskEnv``: the arguments every 3-PPS task shares (design, control, shape, physics, rendering).

It validates them, builds the :class:`~pps_gym.envs.robot.PPSRobot` (and so the simulation), asks the
subclass for its task on the robot's simulation and hands both to :class:`~pps_gym.envs.core.RobotTaskEnv`.
Each task's env (``PPSInsertEnv``, ``PPSTrackEnv``, ``PPSFlushEnv``) adds its own arguments.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import asdict, replace
from typing import Any, ClassVar

from ..core import Design
from ..core.checks import check_range
from ..sim import Camera, CellSim, SimConfig, ToolSpec
from .config import from_mapping, values_in_range
from .core import RobotTaskEnv, Task
from .robot import SHAPE_ACTIONS, SHAPE_RANGE, PPSRobot

__all__ = ["DEFAULT_DESIGN", "MAX_START_SHAPES", "TOOL_LENGTH_RANGE", "PPSTaskEnv"]


#: a = b = 125 mm, star shape, gamma = 60 deg: G = sqrt(3)/4 a tan(gamma) = 93.75 mm below the MP
#: centre, where the default 94 mm tool has its tip (the remote centre of compliance at the tip).
DEFAULT_DESIGN = Design(0.125, 0.125, math.radians(60.0), math.radians(60.0))


def _camera(
    target: tuple[float, float, float] | None,
    distance: float | None,
    yaw: float | None,
    pitch: float | None,
    roll: float | None,
) -> Camera:
    """The render camera from the env's ``render_*`` kwargs (None: the default view of the whole robot)."""
    given: dict[str, Any] = {"target": target, "distance": distance, "yaw": yaw, "pitch": pitch, "roll": roll}
    return Camera(**{k: v for k, v in given.items() if v is not None})


#: the tool lengths an env takes (m, from the MP centre to the tip; ``tool_length``)
TOOL_LENGTH_RANGE = (0.03, 0.3)

#: most start shapes an env takes: each is a settled state saved when the env is built (2 s of physics)
MAX_START_SHAPES = 32


def _start_shapes(value: Any, fixed_shape: float | None) -> tuple[float, ...] | None:
    """``start_shapes`` checked: None, or 1 to ``MAX_START_SHAPES`` shapes in ``SHAPE_RANGE`` (rad)."""
    if value is None:
        return None
    if fixed_shape is not None:
        raise ValueError("start_shapes needs a switchable shape: it must be None when fixed_shape is set")
    return values_in_range("start_shapes", value, (1, MAX_START_SHAPES), *SHAPE_RANGE, "rad")


def _design(value: Design | dict[str, float] | None) -> Design:
    """The env's design: ``DEFAULT_DESIGN``, a :class:`~pps_gym.core.Design`, or a mapping of some of its fields
    (SI: m and rad, as in a config file: ``{gamma: 1.5707963}``) over ``DEFAULT_DESIGN``'s."""
    if value is None or isinstance(value, Design):
        return value or DEFAULT_DESIGN
    if not isinstance(value, dict):
        raise ValueError(f"design must be a pps_gym.core.Design or a mapping of its fields, got {type(value).__name__}")
    return from_mapping(Design, {**asdict(DEFAULT_DESIGN), **value}, "design")  # refuses unknown keys


class PPSTaskEnv(RobotTaskEnv):
    """A 3-PPS task env: the shared arguments, validated (errors name the argument and its range).

    A subclass names its task class (``task_class``, a :class:`~pps_gym.envs.core.Task`, whose ``tool``
    the robot carries), implements :meth:`make_task` (the task on the robot's simulation), takes its own
    arguments and the shared ones as ``**shared`` (as Gymnasium's MuJoCo envs hand theirs to ``MujocoEnv``),
    validates its own and then calls ``self._build(locals(), shared)``, which keeps all of them for
    pickling and runs this constructor. The arguments an env takes are its constructor's and these
    (:meth:`kwarg_names`); the class attributes below say what some of them are for.
    """

    task_class: ClassVar[type[Task]]
    #: the arguments that say what a trained policy's actions and observation mean: a trained policy is
    #: evaluated with its own (a subclass adds those of its task)
    POLICY_INTERFACE: ClassVar[tuple[str, ...]] = ("control_mode", "shape_action", "fixed_shape")
    #: the arguments that say which robot a trained policy was trained on (its geometry and its tool): a trained
    #: policy is evaluated on its own robot unless the evaluation sets them
    ROBOT: ClassVar[tuple[str, ...]] = ("design", "tool_length")
    #: the arguments that add privileged entries to the observation (simulator state a critic reads, not
    #: what a robot senses); a dataset of the task leaves them out
    PRIVILEGED: ClassVar[tuple[str, ...]] = ()
    #: the arguments that only widen what training explores; every evaluation leaves them out
    EXPLORATION: ClassVar[tuple[str, ...]] = ("start_shapes",)
    #: the arguments that change how the scene is shown or built, not what happens in it
    PRESENTATION: ClassVar[tuple[str, ...]] = (
        "render_mode",
        "render_width",
        "render_height",
        "render_target_position",
        "render_distance",
        "render_yaw",
        "render_pitch",
        "render_roll",
        "scenery",
    )

    def __init__(
        self,
        design: Design | dict[str, float] | None = None,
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
        tool_length: float | None = None,
    ) -> None:
        self.design = _design(design)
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
        self.tool: ToolSpec = self.task_class.tool
        if tool_length is not None:  # the tool's tip elsewhere, e.g. at another design's centre of compliance
            self.tool = replace(self.tool, length=check_range("tool_length", tool_length, *TOOL_LENGTH_RANGE))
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
        super().__init__(robot, task, render_mode, (render_width, render_height), camera)

    def _build(self, arguments: dict[str, Any], shared: dict[str, Any]) -> None:
        """Record a subclass constructor's own ``arguments`` (its ``locals()``) and the ``shared`` ones
        (pickling rebuilds the env from them) and run this constructor on the shared ones; an argument
        no task takes raises ``TypeError`` naming it."""
        own = {k: v for k, v in arguments.items() if k not in ("self", "__class__", "shared")}
        self._kwargs = {**own, **shared}
        PPSTaskEnv.__init__(self, **shared)

    def make_task(self, sim: CellSim) -> Task:
        """The task on ``sim`` (it adds its scene objects there)."""
        raise NotImplementedError

    @classmethod
    def kwarg_names(cls) -> tuple[str, ...]:
        """Every argument this env takes, by name: its own constructor's, then the shared ones."""
        own = [
            name
            for name, p in inspect.signature(cls.__init__).parameters.items()
            if name != "self" and p.kind is not p.VAR_KEYWORD
        ]
        shared = [name for name in inspect.signature(PPSTaskEnv.__init__).parameters if name != "self"]
        return tuple(dict.fromkeys([*own, *shared]))

    @classmethod
    def kwarg_defaults(cls) -> dict[str, Any]:
        """The default of every argument this env takes."""
        params = {**inspect.signature(PPSTaskEnv.__init__).parameters, **inspect.signature(cls.__init__).parameters}
        return {name: params[name].default for name in cls.kwarg_names()}

    @classmethod
    def condition_kwargs(cls) -> tuple[str, ...]:
        """The arguments that set a task's conditions (the robot and the physics too): every argument but the
        presentation, the exploration and those of the policy interface other than the control mode and a
        fixed shape (under which a policy may be measured)."""
        interface_only = set(cls.POLICY_INTERFACE) - {"control_mode", "fixed_shape"}
        left_out = {*cls.PRESENTATION, *cls.EXPLORATION, *interface_only}
        return tuple(name for name in cls.kwarg_names() if name not in left_out)

    def __getstate__(self) -> dict[str, Any]:
        return {"kwargs": self._kwargs}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"])  # type: ignore[misc]

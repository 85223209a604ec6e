"""``PPSTaskEnv``: the arguments every 3-PPS task shares (design, control, shape, physics, rendering).

It validates them and builds the :class:`~pps_gym.envs.robot.PPSRobot` (and so the simulation); the
subclass builds its task on the robot's simulation and :meth:`~pps_gym.envs.PPSTaskEnv.start` hands both to
:class:`~pps_gym.envs.core.RobotTaskEnv`. Each task's env (``PPSInsertEnv``, ``PPSTrackEnv``, ``PPSFlushEnv``)
adds its own arguments.
"""

from __future__ import annotations

import inspect
import math
import re
from dataclasses import asdict, replace
from typing import Any, ClassVar

from gymnasium.utils import EzPickle

from ..core import Design
from ..core.checks import check_range
from ..sim import ENGINES, Camera, SimConfig, ToolSpec
from .config import from_mapping, rst_text, setting_lines, values_in_range
from .core import RobotTaskEnv, Task
from .robot import SHAPE_ACTIONS, SHAPE_RANGE, PPSRobot

__all__ = [
    "DEFAULT_DESIGN",
    "GENERATED_SECTIONS",
    "MAX_START_SHAPES",
    "SHARED_ARGUMENTS",
    "TOOL_LENGTH_RANGE",
    "PPSTaskEnv",
]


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


#: what each argument every task env takes is (an env docstring's Arguments section lists them after its own)
SHARED_ARGUMENTS: dict[str, str] = {
    "design": "a :class:`~pps_gym.core.Design`, or a mapping of some of its fields (m, rad) over ``DEFAULT_DESIGN``'s",
    "control_mode": '"actuator" (actions 0-2 move the actuator targets) or "pose" (they move the commanded (z, psi, '
    "theta) through the core's inverse kinematics)",
    "fixed_shape": "rad in [2, 90] deg, or None: the shape is held there and action 3 is ignored",
    "render_mode": 'None, "rgb_array" (``render()`` returns the frame) or "human" (PyBullet\'s GUI, needs a display)',
    "render_width": "pixels, 16-2048",
    "render_height": "pixels, 16-2048",
    "sim_config": "a :class:`~pps_gym.sim.SimConfig` or a mapping of its fields: the physics (default 2 ms steps; "
    "``dt`` must divide the 40 ms control period)",
    "render_target_position": "(x, y, z) m: where the camera looks (None: the whole robot)",
    "render_distance": "m: the camera's distance",
    "render_yaw": "deg: the camera's yaw",
    "render_pitch": "deg: the camera's pitch",
    "render_roll": "deg: the camera's roll",
    "scenery": "draw the visual-only rails, sliders, shape motors, floor and pedestal (no effect on the dynamics)",
    "shape_action": '"rate" (action 3 moves the shape target by up to 2 rad/s) or "target" (it names the shape to '
    "reach: -1 -> 2 deg, +1 -> 90 deg)",
    "start_shapes": "1 to 32 shapes, rad in [2, 90] deg, or None: the shapes an episode may start at (a training "
    "device, left out of evaluations; needs fixed_shape None)",
    "tool_length": "m in [0.03, 0.3], or None: the task's tool (e.g. the tip at another design's centre of compliance)",
    "engine": '"pybullet" (the default) or "mujoco": the physics engine the cell is simulated in',
}


def _bullets(items: dict[str, str], defaults: dict[str, Any]) -> list[str]:
    return [f"- ``{name}`` = {defaults[name]!r}: {rst_text(doc)}" for name, doc in items.items()]


def _rewards_section(cls: type[PPSTaskEnv]) -> list[str]:
    weights = cls.REWARD_WEIGHTS
    path = f"{weights.__module__}.{weights.__qualname__}"
    intro = (inspect.getdoc(weights) or "").splitlines()
    return [*intro, "", f"``reward_weights`` (:class:`~{path}`):", "", *setting_lines(weights)]


def _info_section(cls: type[PPSTaskEnv]) -> list[str]:
    intro = "Every step's info and the reset info hold these keys (the reset info adds ``scenario``):"
    return [intro, "", *(f"- ``{key}``: {rst_text(doc)}" for key, doc in cls.task_class.info_keys.items())]


def _arguments_section(cls: type[PPSTaskEnv]) -> list[str]:
    defaults = cls.kwarg_defaults()
    shared = _bullets(SHARED_ARGUMENTS, defaults)
    return [*_bullets(cls.ARGUMENTS, defaults), "", "and the arguments every task shares:", "", *shared]


def _with_heading(title: str, body: list[str]) -> list[str]:
    return [title, "-" * len(title), *body]


def _rewards(cls: type[PPSTaskEnv]) -> list[str]:
    return _with_heading("Rewards", _rewards_section(cls))


def _info_and_arguments(cls: type[PPSTaskEnv]) -> list[str]:
    return [*_with_heading("Info", _info_section(cls)), "", *_with_heading("Arguments", _arguments_section(cls))]


#: the action space every task env shares (the robot's), in words
ACTION_SPACE = (
    '``Box(-1, 1, (4,), float32)``. ``control_mode="actuator"`` (default): actions 0-2 move the three actuator '
    'targets by up to ``ACTUATOR_SPEED`` = 0.02 m/s; ``control_mode="pose"``: they move the commanded (z, psi, '
    "theta) by up to 0.02 m/s, 0.1 rad/s, 0.1 rad/s through the core's inverse kinematics. Action 3 drives the "
    'shape within [2, 90] deg at up to 2 rad/s (ignored with ``fixed_shape``): ``shape_action="rate"`` (default) '
    'moves the shape target by up to 2 rad/s; ``shape_action="target"`` names the shape to reach (-1 -> 2 deg, '
    "+1 -> 90 deg), as variable-impedance policies output their gains (VICES): a change of the policy's mean "
    "shows in the shape within a few steps instead of being integrated. Values outside [-1, 1] are clipped; NaN, "
    "inf or a wrong shape raise ValueError."
)
#: how every task env renders
RENDERING = (
    '``render_mode="rgb_array"``: ``render()`` returns the frame (headless, PyBullet\'s TinyRenderer). '
    '``render_mode="human"``: PyBullet\'s GUI, paced to ``render_fps`` = 25 (one frame per 40 ms step, real '
    "time); it needs a display (a ``RuntimeError`` names what is missing, before PyBullet is touched)."
)


def _observation_space(cls: type[PPSTaskEnv]) -> list[str]:
    layout = cls.task_class.layout()
    intro = (
        f"``Box(float32, ({layout.size},))`` with finite bounds; entries are clipped to them. Its entries, in order:"
    )
    rows = [f"- ``{layout[name].name}`` ({layout[name].size}): {rst_text(layout[name].unit)}" for name in layout]
    return _with_heading("Observation Space", [intro, "", *rows])


def _action_space(cls: type[PPSTaskEnv]) -> list[str]:
    return _with_heading("Action Space", [ACTION_SPACE])


def _rendering(cls: type[PPSTaskEnv]) -> list[str]:
    return _with_heading("Rendering", [RENDERING])


#: an env docstring's generated sections: the line that stands for them, and what writes them from the facts
#: they list (the robot's action space and rendering, the task's observation layout, the reward weights'
#: fields, the task's info keys, the arguments' docs)
GENERATED_SECTIONS = {
    "@action_space@": _action_space,
    "@observation_space@": _observation_space,
    "@rewards@": _rewards,
    "@info_and_arguments@": _info_and_arguments,
    "@rendering@": _rendering,
}


class PPSTaskEnv(RobotTaskEnv, EzPickle):
    """A 3-PPS task env: the shared arguments, validated (errors name the argument and its range).

    A subclass names its task class (``task_class``, a :class:`~pps_gym.envs.core.Task`, whose ``tool`` the
    robot carries) and builds itself explicitly, as Gymnasium's MuJoCo envs do: it validates its own
    arguments, hands them (for pickling, Gymnasium's ``EzPickle``) and the shared ones (``**shared``) to this
    constructor, which validates these and builds the robot (``self.robot``, and so the simulation), then
    builds its task on ``self.robot.sim`` and calls :meth:`start` with it. The arguments an env takes are its
    constructor's and these (:meth:`kwarg_names`); the class attributes below say what some of them are for.
    """

    task_class: ClassVar[type[Task]]
    #: the class of the env's ``reward_weights`` (the docstring's Rewards section lists its fields)
    REWARD_WEIGHTS: ClassVar[type]
    #: what each of the env's own arguments is (the docstring's Arguments section lists them, then the shared ones)
    ARGUMENTS: ClassVar[dict[str, str]] = {}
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
        own: dict[str, Any],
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
        engine: str = "pybullet",
    ) -> None:
        """Validate the shared arguments and build the robot; ``own`` holds the subclass's arguments as given
        (pickling rebuilds the env from them and these)."""
        EzPickle.__init__(
            self,
            **own,
            design=design,
            control_mode=control_mode,
            fixed_shape=fixed_shape,
            render_mode=render_mode,
            render_width=render_width,
            render_height=render_height,
            sim_config=sim_config,
            render_target_position=render_target_position,
            render_distance=render_distance,
            render_yaw=render_yaw,
            render_pitch=render_pitch,
            render_roll=render_roll,
            scenery=scenery,
            shape_action=shape_action,
            start_shapes=start_shapes,
            tool_length=tool_length,
            engine=engine,
        )
        self.design = _design(design)
        if engine not in ENGINES:
            raise ValueError(f"engine must be one of {sorted(ENGINES)}, got {engine!r}")
        self.engine = engine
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
        self._view = (render_mode, (render_width, render_height))
        self._camera = _camera(render_target_position, render_distance, render_yaw, render_pitch, render_roll)
        if not isinstance(scenery, bool):
            raise ValueError(f"scenery must be True or False, got {scenery!r}")
        physics = from_mapping(SimConfig, sim_config, "sim_config")
        self.tool: ToolSpec = self.task_class.tool
        if tool_length is not None:  # the tool's tip elsewhere, e.g. at another design's centre of compliance
            self.tool = replace(self.tool, length=check_range("tool_length", tool_length, *TOOL_LENGTH_RANGE))
        self.robot = PPSRobot(
            self.design,
            control_mode,
            fixed_shape,
            gui=render_mode == "human",
            physics=physics,
            scenery=scenery,
            tool=self.tool,
            shape_action=shape_action,
            engine=engine,
        )

    def __init_subclass__(cls, **kwargs: Any) -> None:
        """Fill the docstring's generated sections (the lines ``@rewards@`` and ``@info_and_arguments@``) from
        the facts they list, so that each is written once; an argument without a doc is an error here."""
        super().__init_subclass__(**kwargs)
        doc = cls.__doc__ or ""
        if "@info_and_arguments@" in doc:
            undocumented = sorted(set(cls.kwarg_names()) - set(cls.ARGUMENTS) - set(SHARED_ARGUMENTS))
            if undocumented:
                raise TypeError(f"{cls.__name__}.ARGUMENTS must say what {undocumented} are")
        for marker, section in GENERATED_SECTIONS.items():
            line = re.search(rf"^( *){marker}$", doc, re.MULTILINE)
            if line is not None:
                body = "\n".join(line[1] + text if text else "" for text in section(cls))
                doc = doc.replace(line[0], body)
        cls.__doc__ = doc

    def start(self, task: Task) -> None:
        """Finish building the env with ``task``, built on ``self.robot.sim``: the start shapes are saved (after
        the task's scene: a saved state holds every body) and the robot and the task go to
        :class:`~pps_gym.envs.core.RobotTaskEnv`."""
        if self.start_shapes:
            self.robot.add_start_shapes(self.start_shapes)
        render_mode, size = self._view
        RobotTaskEnv.__init__(self, self.robot, task, render_mode, size, self._camera)

    @classmethod
    def kwarg_names(cls) -> tuple[str, ...]:
        """Every argument this env takes, by name: its own constructor's, then the shared ones."""
        own = [
            name
            for name, p in inspect.signature(cls.__init__).parameters.items()
            if name != "self" and p.kind is not p.VAR_KEYWORD
        ]
        shared = [name for name in inspect.signature(PPSTaskEnv.__init__).parameters if name not in ("self", "own")]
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

"""The engine interface: what the robot and the tasks call on the simulated work cell, whatever the engine.

:class:`WorkCell` is the 3-PPS built from the core's :class:`~pps_gym.core.Design` with a tool on a six-axis F/T
sensor under the MP and the static fixtures a task adds (described as primitives,
:class:`~pps_gym.sim.FixtureSpec`),
driven in the core's conventions: SI units, the world frame, the actuator inputs l along f_i from B_i, the
shape delta of the shape actuator R. Each engine implements it in a module of its own, the only code that
imports that engine (:mod:`pps_gym.sim.cell`: PyBullet, the default; :mod:`pps_gym.sim.mujoco.cell`: MuJoCo);
:func:`~pps_gym.sim.make_cell` picks one by name.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..core.checks import check_finite
from ..extras import require

if TYPE_CHECKING:
    from ..core import Design
    from .config import Camera, SimConfig, ToolSpec
    from .fixtures import Contact, FixtureSpec

__all__ = [
    "ENGINES",
    "WorkCell",
    "PhysicsHealth",
    "StartState",
    "cell_class",
    "checked_targets",
    "guard",
    "held_wrench",
    "make_cell",
]

Array = NDArray[np.float64]
_Cell = TypeVar("_Cell", bound="WorkCell")

#: engine name -> the module and class of its :class:`WorkCell`, imported when the engine is first used
ENGINES: dict[str, str] = {"pybullet": "pps_gym.sim.cell:CellSim", "mujoco": "pps_gym.sim.mujoco.cell:MuJoCoCell"}


@dataclass(frozen=True)
class StartState:
    """A saved start state of a :class:`WorkCell` other than home: the home (z, psi, theta) at shape ``delta``
    (rad), settled like home at the actuator inputs ``inputs`` (m, (3,)); ``index`` is its number for
    :meth:`WorkCell.reset`."""

    index: int
    delta: float
    inputs: Array


@dataclass(frozen=True)
class PhysicsHealth:
    """The guard's verdict on the latest physics step (:meth:`WorkCell.health`).

    ``ok`` is False at the first fault found, which ``reason`` names ('' when ok). The measured values:
    ``finite`` (every joint state and the MP centre finite), ``closure_error`` (m, the largest gap of the
    loop closures), ``max_constraint_force`` (N, the loop-closure constraints), ``max_spring_force`` (N, the
    actuator and constraint springs), ``max_joint_speed`` (m/s or rad/s), ``at_limit`` (a joint within
    ``SimConfig.limit_margin`` of a hard stop) and ``tilt`` (rad, the MP's tilt, against the spherical
    joints' range).
    """

    ok: bool
    reason: str
    finite: bool
    closure_error: float
    max_constraint_force: float
    max_spring_force: float
    max_joint_speed: float
    at_limit: bool
    tilt: float


def guard(
    cfg: SimConfig,
    design: Design,
    servo: list[float],
    q: list[float],
    qd: list[float],
    centre: tuple[float, ...],
    rot: tuple[float, ...],
    closure: float,
    loop_force: float,
) -> PhysicsHealth:
    """The guard's verdict on a physics step against ``cfg``'s thresholds, from the servos' positions (m), the
    joint positions ``q`` and speeds ``qd`` (the actuated, constraint, passive and shape joints, in that
    order), the MP centre (m) and rotation (9 floats, row by row), the largest loop-closure gap (m) and loop
    constraint force (N): the first fault found, in the order below, names the step's fault. Plain floats: a
    dozen small NumPy calls cost more than the physics queries."""
    spring_a = [a - b for a, b in zip(servo, q[:3], strict=True)]
    spring_c = q[3:6]
    spring = max(max(map(abs, spring_a)) * cfg.k_actuator, max(map(abs, spring_c)) * cfg.k_constraint)
    lo, hi = cfg.actuator_range
    margin = cfg.limit_margin
    at_limit = any(v <= lo + margin or v >= hi - margin for v in servo)
    if math.isfinite(design.passive_stroke):
        at_limit |= any(abs(v) >= design.passive_stroke - margin for v in q[6:9])
    tilt = math.acos(min(1.0, max(-1.0, rot[8])))
    finite = all(map(math.isfinite, q)) and all(map(math.isfinite, qd)) and all(map(math.isfinite, centre))
    speed = max(map(abs, qd)) if finite else math.inf
    checks = [  # (fault, its message), the message formatted only for the fault reported
        (not finite, lambda: "non-finite state"),
        (
            closure > cfg.max_closure_error,
            lambda: f"loop-closure error {closure:.3g} m > {cfg.max_closure_error:g} m",
        ),
        (
            loop_force > cfg.max_constraint_force,
            lambda: f"loop constraint force {loop_force:.3g} N > {cfg.max_constraint_force:g} N",
        ),
        (spring > cfg.max_spring_force, lambda: f"spring force {spring:.3g} N > {cfg.max_spring_force:g} N"),
        (speed > cfg.max_joint_speed, lambda: f"joint speed {speed:.3g} > {cfg.max_joint_speed:g}"),
        (at_limit, lambda: f"a joint is within {margin:g} m of a hard stop (jammed)"),
        (
            tilt > cfg.spherical_range,
            lambda: (
                f"MP tilt {math.degrees(tilt):.1f} deg beyond the spherical joint range "
                f"{math.degrees(cfg.spherical_range):.1f} deg (jammed)"
            ),
        ),
    ]
    reason = next((message() for bad, message in checks if bad), "")
    return PhysicsHealth(
        ok=reason == "",
        reason=reason,
        finite=finite,
        closure_error=closure,
        max_constraint_force=loop_force,
        max_spring_force=spring,
        max_joint_speed=speed,
        at_limit=at_limit,
        tilt=tilt,
    )


def checked_targets(l: ArrayLike, actuator_range: tuple[float, float]) -> Array:
    """The actuators' targets ``l`` (3,), m, a new array, checked against ``actuator_range``; a wrong shape, a
    value outside the range or a non-finite one raises ``ValueError`` naming ``l`` and the range."""
    target = np.array(l, dtype=float)
    if target.shape != (3,):
        raise ValueError(f"l must have shape (3,) (metres, one per actuator), got shape {target.shape}")
    lo, hi = actuator_range
    if not all(lo <= v <= hi for v in target.tolist()):  # NaN fails the comparison too
        check_finite("l", target)
        raise ValueError(f"l must be within actuator_range [{lo:g}, {hi:g}] m, got {target}")
    return target


def held_wrench(
    force: ArrayLike, torque: ArrayLike, point: ArrayLike | None, centre: Array, rot: Array
) -> tuple[Array, Array, Array]:
    """An external wrench checked and held as (force N, torque N m, its point in the MP frame m): ``point``
    (world, m; None: the MP centre) taken into the frame of the MP at ``centre`` (3,) and ``rot`` (3, 3), so that
    it moves with the MP. A wrong shape or a non-finite value raises ``ValueError`` naming the argument."""
    f, t = np.asarray(force, dtype=float), np.asarray(torque, dtype=float)
    for name, v in (("force", f), ("torque", t)):
        if v.shape != (3,):
            raise ValueError(f"{name} must have shape (3,), got {v.shape}")
        check_finite(name, v)
    local = np.zeros(3)
    if point is not None:
        p = np.asarray(point, dtype=float)
        if p.shape != (3,):
            raise ValueError(f"point must have shape (3,) (world frame, m), got {p.shape}")
        check_finite("point", p)
        local = rot.T @ (p - centre)
    return f, t, local


class WorkCell(ABC):
    """The simulated work cell of every task: the mechanism, its tool on the F/T sensor, the task's fixtures.

    Attributes every engine sets: ``design`` (the core's design, its shape the start shape), ``config``
    (:class:`~pps_gym.sim.SimConfig`), ``home_pose`` (6,) and ``home_inputs`` (3,) of the settled home
    state, ``fixtures`` (the names added, in order).
    """

    design: Design
    config: SimConfig
    home_pose: Array
    home_inputs: Array
    fixtures: dict[str, Any]

    # ------------------------------------------------------------- the mechanism
    @property
    @abstractmethod
    def tool_spec(self) -> ToolSpec:
        """The tool under the MP."""

    @property
    @abstractmethod
    def control_dt(self) -> float:
        """Duration of one :meth:`control_step`, s."""

    @abstractmethod
    def reset(self, start: int | None = None) -> None:
        """Back to the settled home state, or to the start state ``start`` (an index of :meth:`add_start_shape`)."""

    @abstractmethod
    def add_start_shape(self, delta: float) -> StartState:
        """Save a further settled start state at shape ``delta`` (rad); the sim is left in it."""

    @abstractmethod
    def set_actuator_targets(self, l: ArrayLike) -> None:
        """Targets of the three actuators' position servos, m."""

    @abstractmethod
    def set_shape(self, delta: float) -> None:
        """Target of the shape actuator R, rad in [0, pi/2]."""

    @abstractmethod
    def apply_external_wrench(
        self, force: ArrayLike, torque: ArrayLike = (0.0, 0.0, 0.0), point: ArrayLike | None = None
    ) -> None:
        """Hold a world force (N) at ``point`` (world, m, fixed to the MP; default its centre) and a torque
        (N m) on the tool until :meth:`clear_external_wrench`."""

    @abstractmethod
    def clear_external_wrench(self) -> None:
        """Stop applying the external wrench."""

    @abstractmethod
    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps of ``config.dt``."""

    @abstractmethod
    def control_step(self) -> None:
        """Advance one control period: ``config.substeps`` physics steps."""

    @abstractmethod
    def platform_pose(self) -> Array:
        """Ground-truth MP pose [x, y, z, psi, theta, phi] (m, rad) in the core's convention."""

    @abstractmethod
    def actuator_state(self) -> tuple[Array, Array]:
        """Measured actuator inputs (3,), m, and their speeds (3,), m/s."""

    @abstractmethod
    def servo_positions(self) -> Array:
        """Positions of the three position servos (3,), m: the inputs with unloaded actuator springs."""

    @abstractmethod
    def shape_angle(self) -> float:
        """Current base shape delta, rad."""

    @abstractmethod
    def health(self) -> PhysicsHealth:
        """The physics guard for the latest step: loop closure, forces, speeds, limits, finiteness."""

    def actuator_positions(self) -> Array:
        """Measured actuator inputs l_i (3,), m."""
        return self.actuator_state()[0]

    # ------------------------------------------------------------- the cell
    @abstractmethod
    def add_fixture(self, name: str, spec: FixtureSpec) -> Any:
        """Build the static fixture ``spec`` under ``name``, part of every saved state; it waits 1 m below the
        origin until :meth:`place_fixture`. Fixtures come before start shapes."""

    @abstractmethod
    def place_fixture(self, name: str, position: Array, tilt: tuple[float, float] = (0.0, 0.0)) -> None:
        """Put fixture ``name``'s frame origin at ``position`` (m) with its z axis tilted by (about x, about y) rad."""

    @abstractmethod
    def fixture_frame(self, name: str) -> tuple[Array, Array]:
        """World position (3,) of fixture ``name``'s frame origin and its rotation matrix (3, 3)."""

    @abstractmethod
    def contact_wrench(self, name: str) -> Array:
        """Total contact force (3,), N, on the tool from fixture ``name`` (normal plus friction)."""

    @abstractmethod
    def contacts(self, name: str) -> list[Contact]:
        """The contact points between the tool and fixture ``name`` after the last physics step."""

    @abstractmethod
    def set_friction(self, mu: float, name: str) -> None:
        """The friction coefficient between the tool and fixture ``name``."""

    @abstractmethod
    def refresh_contacts(self) -> None:
        """Recompute the contacts for the current poses (after a reset or a moved fixture)."""

    @abstractmethod
    def tool_tip(self) -> tuple[Array, Array]:
        """World position (3,) of the tool tip and the unit tool axis (3,), from the tip up."""

    @abstractmethod
    def ft_raw(self) -> Array:
        """The F/T sensor's raw reading (Fx, Fy, Fz, Mx, My, Mz), N and N m, MP frame, bias included."""

    @abstractmethod
    def render(self, width: int, height: int, camera: Camera) -> NDArray[np.uint8]:
        """RGB image (height, width, 3) seen by ``camera``."""

    @abstractmethod
    def show_camera(self, camera: Camera) -> None:
        """Point the interactive viewer's camera (human mode) like ``camera``."""

    @abstractmethod
    def close(self) -> None:
        """Release the engine; idempotent."""

    @classmethod
    @abstractmethod
    def bare(cls, design: Design, config: SimConfig | None, home: tuple[float, float, float]) -> Any:
        """The bare mechanism of ``design`` in this engine: no tool, no fixtures, not settled (the validation's),
        with this interface's mechanism part."""

    def __enter__(self: _Cell) -> _Cell:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def make_cell(
    engine: str,
    design: Design,
    config: SimConfig | None = None,
    gui: bool = False,
    tool: ToolSpec | None = None,
    scenery: bool = True,
) -> WorkCell:
    """The :class:`WorkCell` of ``design`` in ``engine`` (a key of :data:`~pps_gym.sim.engine.ENGINES`)."""
    build: Any = cell_class(engine)  # every engine's cell takes CellSim's arguments
    cell: WorkCell = build(design, config, gui, tool=tool, scenery=scenery)
    return cell


def cell_class(engine: str) -> type[WorkCell]:
    """The :class:`WorkCell` class of ``engine``, its module imported now (a missing engine names its extra)."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {sorted(ENGINES)}, got {engine!r}")
    module, _, name = ENGINES[engine].partition(":")
    cls: type[WorkCell] = getattr(require(module, f'engine="{engine}"'), name)
    return cls

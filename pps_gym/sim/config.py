"""Simulation settings of the 3-PPS PyBullet model (units: kg, m, s, N)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..core.checks import check_range

__all__ = ["LEGACY_SIM_CONFIG", "Camera", "ToolSpec", "SimConfig"]


@dataclass(frozen=True)
class SimConfig:
    """Physical and numerical parameters of :class:`~pps_gym.sim.PPSSim`.

    Springs are explicit PD forces (``PD_CONTROL``, evaluated inside every physics step), so they must
    satisfy k dt^2 / m << 1 and c dt / m << 1 for the lightest link they act on; the defaults
    (dt = 2 ms, 0.7 kg carriages under k_a = 2e4 N/m, 1 kg constraint links under k_c = 1e5 N/m,
    150 N s/m dampers) give k dt^2 / m = 0.11 and 0.40, c dt / m = 0.43 and 0.30. The constructor
    enforces k dt^2 / m <= 0.5 and c dt / m <= 0.5.

    A physics step at rest costs about the same at 1 ms and 2 ms, so the 2 ms step halves the cost of
    a simulated second; the link masses were raised to keep the springs inside those bounds.
    ``LEGACY_SIM_CONFIG`` holds the earlier settings (1 ms, 0.5 kg links, 30 iterations, PyBullet's
    residual threshold) for comparisons; ``make validate`` checks the defaults against the analytic model.

    Attributes
    ----------
    dt : physics time step, s.
    gravity : acceleration along world Z, m/s^2 (0 disables gravity).
    k_actuator, actuator_damping : actuator spring along f_i (the paper's K_p), N/m and N s/m, in
        series with a position servo (a series-elastic actuator; the spring pulls the carriage towards
        the servo's position).
    actuator_speed_limit : speed limit of the servos, m/s.
    actuator_max_force : cap of the actuator springs' force, N (far above the spring forces).
    k_constraint, constraint_damping : limb-plane spring along n_i that models the constraint
        compliance k_c, N/m and N s/m.
    passive_damping : viscous damping of the passive prismatic joints along g_i, N s/m (Bullet's joint
        damping).
    mp_mass : moving platform mass, kg; its COM is the MP centre.
    carriage_mass, constraint_link_mass, slider_mass, arm_mass : limb link masses, kg
        (carriage after the active joint, constraint link after the n_i spring, slider after the
        passive joint, arm: the link of the shape actuator R of limbs 2 and 3).
    actuator_range : (min, max) stroke of the actuators, m: the servos' targets must lie within it, and
        the guard reports a servo within ``limit_margin`` of either end as at a hard stop.
    substeps : physics steps per control step (:meth:`PPSSim.control_step`).
    shape_speed_limit : speed limit of the shape actuator R, rad/s.
    shape_max_torque : torque limit of R, N m (far above the loop torques).
    shape_position_gain, shape_velocity_gain : gains of R's position-control motor (PyBullet's
        dimensionless motor gains in (0, 1]; 1 holds the shape rigidly).
    solver_iterations, erp : constraint solver iterations and the global error reduction used by
        the loop-closure constraints.
    solver_residual_threshold : the solver stops iterating once its residual falls below this
        (PyBullet's ``solverResidualThreshold``). PyBullet's default, 1e-7, stops it before the loop
        closures converge near the singular shapes: at dt = 2 ms and delta = 5 deg the rotational
        compliance came out 10 % too large; 1e-10 brings it within 0.5 % of the 6x6 model. The loop
        closures converge within 15 iterations (the same compliance as with 30), while contacts use
        every iteration they are given: 15 instead of 30 made an insertion episode's physics about
        18 % cheaper.
    contact_breaking_threshold : a contact point stays in Bullet's persistent manifold until its two points
        drift apart by more than this, m (PyBullet's ``contactBreakingThreshold``). PyBullet's default, 0.02 m,
        suits metre-sized bodies; against 0.1-1 mm clearances it keeps points that the peg slid past: at 0.2 mm
        clearance the peg's corner, already below the rim, was still pushed by a funnel plate it had left up to
        0.8 mm behind, and that stale contact wedged it against the opposite wall (the shipped policy on development
        seeds 3300-3399 at 0.2 mm: 79 % inserted with 0.02 m, 100 % with 2e-4 m;
        experiments/contact_model/results/contacts_dev/).
        2e-4 m is 5 times the farthest a contact moves in one 2 ms step at the fastest command (0.04 mm).
    max_closure_error, max_constraint_force, max_spring_force, max_joint_speed : guard thresholds
        (m, N, N, m/s or rad/s) above which :meth:`PPSSim.health` reports a failure.
    limit_margin : a joint closer than this to a hard stop (actuator range, passive stroke) counts as
        jammed, m.
    spherical_range : largest tilt of the MP that the spherical joints allow, rad; beyond it the
        mechanism counts as jammed.
    """

    dt: float = 2e-3
    gravity: float = -9.81
    k_actuator: float = 2e4
    actuator_damping: float = 150.0
    k_constraint: float = 1e5
    constraint_damping: float = 150.0
    passive_damping: float = 5.0
    mp_mass: float = 1.0
    carriage_mass: float = 0.7
    constraint_link_mass: float = 1.0
    slider_mass: float = 0.1
    arm_mass: float = 1.0
    actuator_range: tuple[float, float] = (0.0, 0.8)
    actuator_speed_limit: float = 0.5
    actuator_max_force: float = 1e5
    substeps: int = 5
    shape_speed_limit: float = 0.5
    shape_max_torque: float = 1e5
    shape_position_gain: float = 1.0
    shape_velocity_gain: float = 1.0
    solver_iterations: int = 15
    erp: float = 0.8
    solver_residual_threshold: float = 1e-10
    contact_breaking_threshold: float = 2e-4
    max_closure_error: float = 5e-4
    max_constraint_force: float = 1e4
    max_spring_force: float = 3e3
    max_joint_speed: float = 10.0
    limit_margin: float = 5e-4
    spherical_range: float = math.radians(30.0)

    def __post_init__(self) -> None:
        special = {
            "gravity",
            "actuator_range",
            "solver_iterations",
            "substeps",
            "erp",
            "shape_position_gain",
            "shape_velocity_gain",
        }
        positive = {f.name for f in fields(self)} - special
        for name in sorted(positive):
            check_range(name, getattr(self, name), 0.0, math.inf, low_open=True)
        check_range("gravity", self.gravity, -math.inf, math.inf, low_open=True)
        check_range("solver_residual_threshold", self.solver_residual_threshold, 0.0, 1e-3)
        for name in ("erp", "shape_position_gain", "shape_velocity_gain"):
            check_range(name, getattr(self, name), 0.0, 1.0, low_open=True)
        if not isinstance(self.substeps, int) or not 1 <= self.substeps <= 10_000:
            raise ValueError(f"substeps must be an integer in [1, 10000], got {self.substeps!r}")
        if not isinstance(self.solver_iterations, int) or not 1 <= self.solver_iterations <= 10_000:
            raise ValueError(f"solver_iterations must be an integer in [1, 10000], got {self.solver_iterations!r}")
        lo, hi = (float(v) for v in self.actuator_range)
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"actuator_range must be (min, max) with min < max in metres, got {self.actuator_range!r}")
        object.__setattr__(self, "actuator_range", (lo, hi))
        for k_name, c_name, mass in (
            ("k_actuator", "actuator_damping", self.carriage_mass),
            ("k_constraint", "constraint_damping", self.constraint_link_mass),
        ):
            k, c = getattr(self, k_name), getattr(self, c_name)
            if k * self.dt**2 / mass > 0.5:
                raise ValueError(
                    f"{k_name} * dt^2 / mass = {k * self.dt**2 / mass:.3g} must be <= 0.5 for a stable explicit "
                    f"spring: lower {k_name} or dt, or raise the link mass"
                )
            if c * self.dt / mass > 0.5:
                raise ValueError(
                    f"{c_name} * dt / mass = {c * self.dt / mass:.3g} must be <= 0.5 for stable explicit damping"
                )


#: PyBullet's default contact breaking threshold, m: the env's until 2026-12-18 (see SimConfig)
PYBULLET_CONTACT_BREAKING_THRESHOLD = 0.02

#: The settings before the 2 ms physics step (1 ms, 0.5 kg carriages and constraint links, 10 physics
#: steps per control step, 30 solver iterations, PyBullet's default solver residual threshold and contact
#: breaking threshold): the reference of the benchmarks' real-time-factor comparison.
LEGACY_SIM_CONFIG = SimConfig(
    dt=1e-3,
    carriage_mass=0.5,
    constraint_link_mass=0.5,
    substeps=10,
    solver_iterations=30,
    solver_residual_threshold=1e-7,
    contact_breaking_threshold=PYBULLET_CONTACT_BREAKING_THRESHOLD,
)


@dataclass(frozen=True)
class ToolSpec:
    """A square peg fixed under the MP through a joint that carries a force/torque sensor.

    ``length`` is from the MP centre to the tip, ``width`` the side of the square section (m),
    ``mass`` in kg, ``friction`` the lateral friction coefficient of its surface.
    """

    length: float = 0.094
    width: float = 0.010
    mass: float = 0.05
    friction: float = 0.3

    def __post_init__(self) -> None:
        for name in ("length", "width", "mass"):
            check_range(name, getattr(self, name), 0.0, math.inf, low_open=True)
        check_range("friction", self.friction, 0.0, 10.0)
        if self.width >= self.length:
            raise ValueError(f"width must be below length ({self.length:g} m), got {self.width!r}")


@dataclass(frozen=True)
class Camera:
    """Where frames are seen from: the point looked at (``target``, world m), the ``distance`` from it
    (m), and ``yaw``, ``pitch``, ``roll`` (deg, PyBullet's convention: pitch < 0 looks down). The
    default frames the whole mechanism, base to rails' ends."""

    target: tuple[float, float, float] = (0.0, 0.0, 0.17)
    distance: float = 0.68
    yaw: float = 35.0
    pitch: float = -20.0
    roll: float = 0.0

    def __post_init__(self) -> None:
        try:
            target = tuple(float(v) for v in self.target)
        except (TypeError, ValueError):
            target = ()
        if len(target) != 3:
            raise ValueError(f"render_target_position must be (x, y, z) in m, got {self.target!r}")
        for i, v in enumerate(target):
            check_range(f"render_target_position[{i}]", v, -10.0, 10.0)
        object.__setattr__(self, "target", target)
        check_range("render_distance", self.distance, 0.0, 10.0, low_open=True)
        check_range("render_yaw", self.yaw, -360.0, 360.0)
        check_range("render_pitch", self.pitch, -90.0, 90.0)
        check_range("render_roll", self.roll, -360.0, 360.0)

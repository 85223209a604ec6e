"""PPS-Insert-v0: peg-in-hole with a 3-PPS manipulator that chooses its own base shape."""

from __future__ import annotations

from typing import Any

from ..core.checks import check_range
from ..sim import InsertionSim
from .config import CLEARANCE_RANGE, Randomisation, RewardWeights, from_mapping
from .pps_env import DEFAULT_DESIGN, PPSTaskEnv, task_layout, with_critic_entries
from .task import INFO_KEYS, REWARD_TERMS, InsertTask

__all__ = [
    "PPSInsertEnv",
    "CRITIC_ENTRIES",
    "CRITIC_OBS_LAYOUT",
    "DEFAULT_DESIGN",
    "INFO_KEYS",
    "OBS_LAYOUT",
    "REWARD_TERMS",
]


#: name -> (slice, low, high, unit); the observation is their concatenation, in this order.
OBS_LAYOUT = task_layout(
    {
        "hole_position_estimate": (3, -1.0, 1.0, "m, top centre, with estimation noise"),
        "hole_tilt_estimate": (2, -0.5, 0.5, "rad, about x and y"),
        "tip_to_hole_estimate": (3, -0.1, 0.1, "m, hole top minus estimated tip"),
    }
)
#: with ``critic_observation=True``: simulator state after ``OBS_LAYOUT``'s entries, for an asymmetric critic
#: (the policy reads ``OBS_LAYOUT`` only); name -> (size, low, high, unit), see ``InsertTask.critic_entries``
CRITIC_ENTRIES: dict[str, tuple[int, float, float, str]] = {
    "critic_tip_offset": (3, -0.02, 0.02, "m, true tip offset from the hole axis, world frame"),
    "critic_tip_depth": (1, -0.05, 0.05, "m, true tip depth below the hole top, negative above"),
    "critic_hole_position_error": (3, -0.005, 0.005, "m, hole position estimate minus truth"),
    "critic_hole_tilt_error": (2, -0.02, 0.02, "rad, hole tilt estimate minus truth"),
    "critic_friction": (1, 0.0, 2.0, "-, peg-hole friction coefficient"),
    "critic_clearance": (1, *CLEARANCE_RANGE, "m, this episode's diametral clearance"),
    "critic_contact_force": (1, 0.0, 60.0, "N, true contact force at the hole"),
    "critic_peak_contact_force": (1, 0.0, 60.0, "N, the episode's peak contact force so far"),
    "critic_disturbance": (3, -50.0, 50.0, "N, the free-space push on the peg, world frame"),
    "critic_elapsed_time": (1, 0.0, 10.0, "s since the reset"),
}
#: ``OBS_LAYOUT`` followed by ``CRITIC_ENTRIES``: the observation with ``critic_observation=True``
CRITIC_OBS_LAYOUT = with_critic_entries(OBS_LAYOUT, CRITIC_ENTRIES)


class PPSInsertEnv(PPSTaskEnv):
    """Peg-in-hole insertion with a reconfigurable 3-PPS parallel manipulator.

    Description
    -----------
    A square peg (10 mm, 94 mm long) is fixed under the moving platform through a six-axis force/torque
    sensor; a chamfered square hole (default diametral clearance 0.5 mm, depth 25 mm) waits below,
    offset mostly along x. The manipulator has three actuated coordinates (z, psi, theta): it reaches a
    lateral offset by tilting. The agent also drives the base shape delta through the shape actuator R.
    A star shape (delta = 60 deg) is stiff: the peg follows its commands precisely despite disturbance
    forces. Near delta = 0 the mechanism becomes compliant about an axis through the remote centre of
    compliance G, placed at the peg tip by the choice gamma = 60 deg, so the peg can straighten in the
    hole with little force. A good policy positions stiffly and inserts compliantly.

    Action Space
    ------------
    ``Box(-1, 1, (4,), float32)``. ``control_mode="actuator"`` (default): actions 0-2 move the three
    actuator targets by up to ``ACTUATOR_SPEED`` = 0.02 m/s; ``control_mode="pose"``: they move the
    commanded (z, psi, theta) by up to 0.02 m/s, 0.1 rad/s, 0.1 rad/s through the core's inverse
    kinematics. Action 3 drives the shape within [2, 90] deg at up to 2 rad/s (ignored with
    ``fixed_shape``): ``shape_action="rate"`` (default) moves the shape target by up to 2 rad/s;
    ``shape_action="target"`` names the shape to reach (-1 -> 2 deg, +1 -> 90 deg), as variable-impedance
    policies output their gains (VICES): a change of the policy's mean shows in the shape within a few
    steps instead of being integrated. Values outside [-1, 1] are clipped; NaN, inf or a wrong shape raise
    ValueError.

    Observation Space
    -----------------
    ``Box(float32, (33,))`` with finite bounds; entries are clipped to them. See ``OBS_LAYOUT``:
    actuator positions and velocities, delta, tared and filtered F/T at the peg (MP frame), the MP pose
    estimated by the core's forward kinematics from the measured inputs and delta, the hole pose as
    estimated with noise (default 1 mm, 0.5 deg), the estimated tip-to-hole vector, log10 of the core's
    compliance at the estimated tip (lateral x and rotation about y), and the previous action. With
    ``critic_observation=True`` the observation is ``Box(float32, (50,))``: ``CRITIC_OBS_LAYOUT``, the 33
    entries followed by ``CRITIC_ENTRIES``, simulator state for an asymmetric critic (true tip offset and
    depth, the estimate's errors, friction, clearance, true and peak contact force, disturbance, time);
    a policy must read the first 33 only (``pps_agents.asymmetric``).

    Rewards
    -------
    The sum of the terms in ``info["reward_terms"]`` (see :class:`~pps_gym.envs.RewardWeights`):
    positioning (in free space, the decrease of the tip's lateral error to the hole axis, credited in
    proportion to the shape's stiffness), contact force above 5 N, insertion progress (the depth
    gained, from 30 mm above the hole top to the success depth), a success bonus, a failure penalty
    and a small action cost. Positioning and insertion are potential differences: hovering earns
    nothing, so the only lasting reward is inserting.

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``); with ``start_shapes``
    (a training device for exploring the shape; evaluations leave it out) the episode starts instead at
    one of those shapes, drawn uniformly from ``np_random``: the home (z, psi, theta) at that shape,
    settled and saved when the env is built. The hole is placed
    10-16 mm below the tip, offset by up to 4 mm in x and 0.5 mm in y, tilted by up to 2.5 deg about y;
    friction 0.2-0.4. All drawn from ``np_random``; ``reset(options={"scenario": {...}})`` sets them
    explicitly (keys of :class:`~pps_gym.envs.task.Scenario`).

    Episode End
    -----------
    Terminated on success (tip 15 mm below the hole top, on the axis within the clearance), on damage
    (contact force above ``damage_force``, default 50 N) or on a physics fault reported by the guard.
    Truncated by the registered time limit (200 steps of 40 ms = 8 s).

    Info
    ----
    Every step's info and the reset info hold the keys of ``INFO_KEYS`` (the reset info adds
    ``scenario``, the :class:`~pps_gym.envs.task.Scenario` of the episode):
    ``is_success`` (bool), ``contact_force`` (N, after this step), ``peak_contact_force`` (N, the
    episode's largest so far), ``positioning_error`` (m, free-space tracking error of the peg before the
    first contact), ``tip_lateral_error`` (m, true tip distance from the hole axis), ``depth`` (m, true
    tip depth below the hole top, negative above), ``delta`` (rad, measured shape), ``stiffness``
    (N m/rad, rotational stiffness about y at the estimated tip), ``physics_ok`` (bool) and
    ``physics_reason`` (str, '' when ok) from the physics guard, ``reward_terms`` (dict of the reward's
    parts) and the same parts flat as ``reward_positioning``, ``reward_force``, ``reward_peak``, ``reward_insertion``,
    ``reward_success``, ``reward_failure`` and ``reward_action`` (zero at reset).

    Arguments
    ---------
    design (Design), clearance (m, [1e-4, 2e-3]), randomisation (Randomisation or mapping),
    reward_weights (RewardWeights or mapping), control_mode ("actuator" | "pose"), shape_action ("rate" |
    "target"), fixed_shape (rad in [2, 90] deg, or None), start_shapes (1 to 32 shapes, rad in [2, 90]
    deg, or None: the shapes an episode may start at; needs ``fixed_shape`` None), damage_force (N, > 0),
    critic_observation (bool, default False: append ``CRITIC_ENTRIES``),
    render_mode (None | "rgb_array" | "human"),
    render_width, render_height (pixels, 16-2048), sim_config (:class:`~pps_gym.sim.SimConfig` or a
    mapping of its fields: the physics, default 2 ms steps; its ``substeps`` and shape speed limit are
    set by the env, and ``dt`` must divide the 40 ms control period), render_target_position (x, y, z
    in m), render_distance (m), render_yaw, render_pitch, render_roll (deg): the camera of
    ``rgb_array`` frames and of the GUI (:class:`~pps_gym.sim.Camera`; the default shows the whole
    robot), scenery (bool, default True: draw the visual-only rails, sliders, shape motors, floor and
    pedestal; no effect on the dynamics).

    Rendering
    ---------
    ``render_mode="rgb_array"``: ``render()`` returns the frame (headless, PyBullet's TinyRenderer).
    ``render_mode="human"``: PyBullet's GUI, paced to ``render_fps`` = 25 (one frame per 40 ms step, real
    time); it needs a display (a ``RuntimeError`` names what is missing, before PyBullet is touched).

    Version History
    ---------------
    v0: initial release (``shape_action`` added later; its default keeps the original action).
    """

    def __init__(
        self,
        clearance: float = 5e-4,
        randomisation: Randomisation | dict[str, Any] | None = None,
        reward_weights: RewardWeights | dict[str, Any] | None = None,
        damage_force: float = 50.0,
        critic_observation: bool = False,
        **shared: Any,
    ) -> None:
        self.clearance = check_range("clearance", clearance, *CLEARANCE_RANGE)
        self.randomisation = from_mapping(Randomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(RewardWeights, reward_weights, "reward_weights")
        self.damage_force = check_range("damage_force", damage_force, 0.0, 1e4, low_open=True)
        if not isinstance(critic_observation, bool):
            raise ValueError(f"critic_observation must be True or False, got {critic_observation!r}")
        self.critic_observation = critic_observation
        self.layout = CRITIC_OBS_LAYOUT if critic_observation else OBS_LAYOUT
        self._build(locals(), shared)

    def set_difficulty(self, difficulty: float) -> None:
        """A curriculum's stage, in [0, 1]: the hole offsets, tilt, estimate noise and disturbances of
        the following episodes are ``difficulty`` times the ``randomisation``'s, and the success depth
        goes from 2 mm (at 0) to 15 mm (1, the default, is the task itself). Training uses it through
        ``VecEnv.env_method``; evaluations keep 1."""
        self.task.set_difficulty(difficulty)

    @property
    def difficulty(self) -> float:
        return self.task.difficulty

    def make_task(self, sim: InsertionSim) -> InsertTask:
        return InsertTask(
            sim, self.randomisation, self.reward_weights, self.clearance, self.damage_force, self.critic_observation
        )

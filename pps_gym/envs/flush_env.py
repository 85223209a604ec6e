"""PPS-Flush-v0: press a flat tool flush onto a plate of uncertain tilt; the compliant shape wins."""

from __future__ import annotations

from typing import Any

from ..core.checks import check_range
from ..sim import InsertionSim, PegSpec
from .config import from_mapping
from .flush_task import FLUSH_INFO_KEYS, FLUSH_REWARD_TERMS, FlushRandomisation, FlushRewardWeights, FlushTask
from .pps_env import PPSTaskEnv, task_layout

__all__ = ["FLUSH_INFO_KEYS", "FLUSH_OBS_LAYOUT", "FLUSH_REWARD_TERMS", "FLUSH_TOOL", "PPSFlushEnv"]

#: the pressing tool: 94 mm long (its end face centre at the remote centre of compliance), an 80 mm square pad
FLUSH_TOOL = PegSpec(length=0.094, width=0.080, mass=0.08)

#: name -> (slice, low, high, unit); the observation is their concatenation, in this order.
FLUSH_OBS_LAYOUT = task_layout(
    {
        "plate_tilt_estimate": (2, -0.5, 0.5, "rad, about x and y, with estimation noise"),
        "gap_estimate": (1, -0.1, 0.1, "m, estimated tip above the plate along its estimated normal"),
    }
)


class PPSFlushEnv(PPSTaskEnv):
    """Flush pressing onto a plate of uncertain tilt with a reconfigurable 3-PPS manipulator: compliance wins.

    Description
    -----------
    A flat-ended square pad (80 mm, 94 mm long: its end face centre at the remote centre of compliance
    G) starts 4-8 mm above a 120 mm plate whose tilt about y (the compliant direction; about x a fifth
    of it) is up to 3 deg. The tilt about y is known only to within +- 1.5 deg (a uniform estimate
    error), that about x to 0.02 deg. The task is to seat the pad: flush within 0.3 deg with a normal
    force of at least 7 N (target 10 N) for 0.4 s. A stiff shape meets the plate on an edge and must be
    pressed hard (about 65 N per degree of misfit at 60 deg) before it turns; near the singular shape the
    pad turns about G under a small moment and lies flat under the target force.

    Action Space
    ------------
    As PPS-Insert-v0: ``Box(-1, 1, (4,), float32)``, actuator rates (or pose rates with
    ``control_mode="pose"``) and the shape rate (or target, ``shape_action="target"``).

    Observation Space
    -----------------
    ``Box(float32, (32,))`` with finite bounds; see ``FLUSH_OBS_LAYOUT``: the robot's entries of
    PPS-Insert-v0 and the task's: the plate tilt estimate and the estimated gap.

    Rewards
    -------
    The sum of ``info["reward_terms"]`` (:class:`~pps_gym.envs.flush_task.FlushRewardWeights`):
    approach, force and alignment (potential differences of the gap, the normal-force error and the
    misalignment: hovering earns nothing), seated (per step seated), success, failure, action.

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``); the plate's tilt, gap,
    friction (0.2-0.4) and the estimates' errors are drawn from ``np_random``, or set with
    ``reset(options={"scenario": {...}})`` (keys of :class:`~pps_gym.envs.flush_task.FlushScenario`).

    Episode End
    -----------
    Terminated on success (seated for ``hold_steps`` = 10 steps in a row), on damage (contact force above
    ``damage_force``, default 100 N) or on a physics fault. Truncated by the registered time limit
    (150 steps of 40 ms = 6 s).

    Info
    ----
    Every step's info and the reset info hold the keys of ``FLUSH_INFO_KEYS`` (reset adds ``scenario``):
    ``is_success``, ``contact_force``, ``peak_contact_force``, ``normal_force``, ``force_error``,
    ``rms_force_error`` (N), ``alignment_error`` (rad), ``gap`` (m), ``seated_steps``, ``delta`` (rad),
    ``stiffness`` (N m/rad), ``physics_ok``, ``physics_reason``, ``reward_terms`` and its parts flat as
    ``reward_<term>``.

    Arguments
    ---------
    randomisation (FlushRandomisation or mapping), reward_weights (FlushRewardWeights or mapping),
    damage_force (N, > 0), and the arguments every task shares
    (:class:`~pps_gym.envs.pps_env.PPSTaskEnv`): design, control_mode, shape_action, fixed_shape, start_shapes,
    render_mode, render_width, render_height, sim_config, render_target_position, render_distance, render_yaw,
    render_pitch, render_roll, scenery.

    Version History
    ---------------
    v0: initial release (before the issue that introduced it closed, the tool, the tilt estimate's error
    model, the seating rule and the damage force were revised so that the task shows compliance winning).
    """

    tool = FLUSH_TOOL

    def __init__(
        self,
        randomisation: FlushRandomisation | dict[str, Any] | None = None,
        reward_weights: FlushRewardWeights | dict[str, Any] | None = None,
        damage_force: float = 100.0,
        **shared: Any,
    ) -> None:
        self.randomisation = from_mapping(FlushRandomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(FlushRewardWeights, reward_weights, "reward_weights")
        self.damage_force = check_range("damage_force", damage_force, 0.0, 1e4, low_open=True)
        self.layout = FLUSH_OBS_LAYOUT
        self._build(locals(), shared)

    def make_task(self, sim: InsertionSim) -> FlushTask:
        return FlushTask(sim, self.randomisation, self.reward_weights, self.damage_force)

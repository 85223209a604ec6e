"""PPS-Track-v0: the tool follows a pose path under side loads; the stiff shape wins."""

from __future__ import annotations

from typing import Any

from ..core.checks import check_range
from ..sim import InsertionSim
from .config import from_mapping
from .pps_env import PPSTaskEnv, task_layout
from .track_task import TRACK_INFO_KEYS, TRACK_REWARD_TERMS, TrackRandomisation, TrackRewardWeights, TrackTask

__all__ = ["TRACK_INFO_KEYS", "TRACK_OBS_LAYOUT", "TRACK_REWARD_TERMS", "PPSTrackEnv"]

#: name -> (slice, low, high, unit); the observation is their concatenation, in this order.
TRACK_OBS_LAYOUT = task_layout(
    {
        "target_pose": (3, -1.0, 1.0, "m, rad: the path's MP pose now (z, psi, theta)"),
        "target_pose_rate": (3, -1.0, 1.0, "m/s, rad/s: its rate of change"),
        "pose_error_estimate": (3, -0.1, 0.1, "m, rad: target minus estimated (z, psi, theta)"),
        "path_phase": (1, 0.0, 1.0, "-: fraction of the path done"),
    }
)


class PPSTrackEnv(PPSTaskEnv):
    """Pose tracking under process loads with a reconfigurable 3-PPS manipulator: stiffness wins.

    Description
    -----------
    The tool (the 94 mm, 10 mm square tool of PPS-Insert-v0, tip at the remote centre of compliance)
    follows a 5.6 s path through three waypoints: each lowers the MP by 8-16 mm from the start and tilts
    it by up to 1.5 deg about x and y, reached with minimum-jerk blends of 1.6 s; the last is held for
    0.8 s.
    A horizontal side load of up to 6 N (a process force) pushes the tool's middle; its direction and
    size change every 0.4 s. The star shape (delta = 60 deg) holds the tool on its path; near the
    singular shape the same loads turn the tool about the remote centre of compliance, so its axis
    strays: the error counts the tool's tip and its base (the MP centre), so a tilted tool is an error.

    Action Space
    ------------
    As PPS-Insert-v0: ``Box(-1, 1, (4,), float32)``, actuator rates (or pose rates with
    ``control_mode="pose"``) and the shape rate (or target, ``shape_action="target"``).

    Observation Space
    -----------------
    ``Box(float32, (35,))`` with finite bounds; see ``TRACK_OBS_LAYOUT``: the robot's entries of
    PPS-Insert-v0 (actuators, delta, F/T, estimated MP pose, compliance, previous action) and the task's:
    the target MP pose (z, psi, theta), its rate, the target minus the estimated pose, and the path phase.

    Rewards
    -------
    The sum of ``info["reward_terms"]`` (:class:`~pps_gym.envs.track_task.TrackRewardWeights`):
    tracking, 1 - tanh(e / 1 mm) per step for the tool pose error e; a failure penalty; an action cost.

    Starting State
    --------------
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``). The waypoints are drawn
    from ``np_random``; ``reset(options={"scenario": {"waypoints": [[dz, dpsi, dtheta], ...]}})`` sets
    them (three rows, m and rad, relative to the start pose).

    Episode End
    -----------
    Terminated at the path's end (140 steps, 5.6 s: a success when the RMS tool pose error is at most
    ``success_error``, default 7 mm, which holding still never meets), when the tool pose error exceeds
    ``lost_error`` (20 mm) or on a physics fault (failures). The registered time limit (160 steps) is a
    backstop.

    Info
    ----
    Every step's info and the reset info hold the keys of ``TRACK_INFO_KEYS`` (reset adds ``scenario``):
    ``is_success``, ``tracking_error``, ``tip_error``, ``rms_tracking_error``, ``max_tracking_error`` (m),
    ``load_force`` (N), ``path_phase``, ``delta`` (rad), ``stiffness`` (N m/rad), ``physics_ok``,
    ``physics_reason``, ``reward_terms`` and its parts flat as ``reward_tracking``, ``reward_failure``,
    ``reward_action``.

    Arguments
    ---------
    randomisation (TrackRandomisation or mapping), reward_weights (TrackRewardWeights or mapping),
    success_error (m, [1e-4, 0.05]), and the arguments every task shares
    (:class:`~pps_gym.envs.pps_env.PPSTaskEnv`): design, control_mode, shape_action, fixed_shape, start_shapes,
    render_mode, render_width, render_height, sim_config, render_target_position, render_distance,
    render_yaw, render_pitch, render_roll, scenery.

    Version History
    ---------------
    v0: initial release.
    """

    def __init__(
        self,
        randomisation: TrackRandomisation | dict[str, Any] | None = None,
        reward_weights: TrackRewardWeights | dict[str, Any] | None = None,
        success_error: float = 0.007,
        **shared: Any,
    ) -> None:
        self.randomisation = from_mapping(TrackRandomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(TrackRewardWeights, reward_weights, "reward_weights")
        self.success_error = check_range("success_error", success_error, 1e-4, 0.05)
        self.layout = TRACK_OBS_LAYOUT
        self._build(locals(), shared)

    def make_task(self, sim: InsertionSim) -> TrackTask:
        return TrackTask(sim, self.design, self.randomisation, self.reward_weights, self.success_error)

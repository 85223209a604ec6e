"""PPS-Insert-v0: peg-in-hole with a 3-PPS manipulator that chooses its own base shape."""

from __future__ import annotations

import math
import time
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from ..core import Design
from ..core.checks import check_range
from ..sim import Camera, SimConfig
from .config import Randomisation, RewardWeights, from_mapping
from .robot import CONTROL_PERIOD, SHAPE_RANGE, PPSRobot
from .task import CONTACT_FORCE, FREE_SPACE_HEIGHT, InsertTask, Scenario, StepState

__all__ = ["PPSInsertEnv", "DEFAULT_DESIGN", "INFO_KEYS", "OBS_LAYOUT", "REWARD_TERMS"]

Array = NDArray[np.float64]

#: a = b = 125 mm, star shape, gamma = 60 deg: G = sqrt(3)/4 a tan(gamma) = 93.75 mm below the MP
#: centre, where the default 94 mm peg has its tip (the remote centre of compliance at the tip).
DEFAULT_DESIGN = Design(0.125, 0.125, math.radians(60.0), math.radians(60.0))

#: name -> (slice, low, high, unit); the observation is their concatenation, in this order.
OBS_LAYOUT: dict[str, tuple[slice, float, float, str]] = {
    "actuator_position": (slice(0, 3), 0.0, 0.8, "m"),
    "actuator_velocity": (slice(3, 6), -1.0, 1.0, "m/s"),
    "delta": (slice(6, 7), 0.0, math.pi / 2, "rad"),
    "force": (slice(7, 10), -100.0, 100.0, "N, MP frame, tared, filtered"),
    "torque": (slice(10, 13), -10.0, 10.0, "N m, MP frame, tared, filtered"),
    "mp_position_estimate": (slice(13, 16), -1.0, 1.0, "m, forward kinematics of measured inputs"),
    "mp_orientation_estimate": (slice(16, 19), -math.pi / 2, math.pi / 2, "rad, psi, theta, phi"),
    "hole_position_estimate": (slice(19, 22), -1.0, 1.0, "m, top centre, with estimation noise"),
    "hole_tilt_estimate": (slice(22, 24), -0.5, 0.5, "rad, about x and y"),
    "tip_to_hole_estimate": (slice(24, 27), -0.1, 0.1, "m, hole top minus estimated tip"),
    "log10_compliance": (slice(27, 29), -12.0, 4.0, "log10 m/N (tip lateral x), log10 rad/(N m) (about y)"),
    "previous_action": (slice(29, 33), -1.0, 1.0, "-"),
}
OBS_SIZE = 33

#: reward term names, in the order of ``info["reward_terms"]``; each also appears flat as ``reward_<term>``
REWARD_TERMS = ("positioning", "force", "insertion", "success", "failure", "action")

#: info key -> meaning and unit; every step's info and the reset info carry exactly these keys (reset adds
#: ``scenario``); values are floats, bools or str, so ``Monitor(info_keywords=...)`` can log any of them
INFO_KEYS: dict[str, str] = {
    "is_success": "bool: the peg is inserted (tip 15 mm below the hole top, on the axis within the clearance)",
    "contact_force": "N: magnitude of the peg's contact force with the fixture after this step",
    "peak_contact_force": "N: largest contact force so far in the episode",
    "positioning_error": "m: free-space tracking error of the peg (tip or top against the commanded ones), "
    "last value before the first contact",
    "tip_lateral_error": "m: true distance of the peg tip from the hole axis",
    "depth": "m: true depth of the peg tip below the hole top along the hole axis (negative above)",
    "delta": "rad: measured base shape angle",
    "stiffness": "N m/rad: rotational stiffness about y at the estimated tip (1 / the compliance observed)",
    "physics_ok": "bool: the physics guard found no fault (a fault ends the episode as a failure)",
    "physics_reason": "str: what the guard flagged, empty when physics_ok",
    "reward_terms": "dict term -> reward part; the reward is their sum",
    **{f"reward_{t}": f"float: the {t} part of the reward (as in reward_terms)" for t in REWARD_TERMS},
}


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


class PPSInsertEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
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
    kinematics. Action 3 moves the shape target by up to 2 rad/s within [2, 90] deg (ignored with
    ``fixed_shape``). Values outside [-1, 1] are clipped; NaN, inf or a wrong shape raise ValueError.

    Observation Space
    -----------------
    ``Box(float32, (33,))`` with finite bounds; entries are clipped to them. See ``OBS_LAYOUT``:
    actuator positions and velocities, delta, tared and filtered F/T at the peg (MP frame), the MP pose
    estimated by the core's forward kinematics from the measured inputs and delta, the hole pose as
    estimated with noise (default 1 mm, 0.5 deg), the estimated tip-to-hole vector, log10 of the core's
    compliance at the estimated tip (lateral x and rotation about y), and the previous action.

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
    The settled home pose (z = 0.3 m, level, delta = 60 deg or ``fixed_shape``). The hole is placed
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
    parts) and the same parts flat as ``reward_positioning``, ``reward_force``, ``reward_insertion``,
    ``reward_success``, ``reward_failure`` and ``reward_action`` (zero at reset).

    Arguments
    ---------
    design (Design), clearance (m, [1e-4, 2e-3]), randomisation (Randomisation or mapping),
    reward_weights (RewardWeights or mapping), control_mode ("actuator" | "pose"), fixed_shape (rad in
    [2, 90] deg, or None), damage_force (N, > 0), render_mode (None | "rgb_array" | "human"),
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
    v0: initial release.
    """

    #: ``render_fps`` is one frame per env step: 1 / ``CONTROL_PERIOD``
    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["human", "rgb_array"],
        "render_fps": round(1 / CONTROL_PERIOD),
    }

    def __init__(
        self,
        design: Design | None = None,
        clearance: float = 5e-4,
        randomisation: Randomisation | dict[str, Any] | None = None,
        reward_weights: RewardWeights | dict[str, Any] | None = None,
        control_mode: str = "actuator",
        fixed_shape: float | None = None,
        damage_force: float = 50.0,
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
    ) -> None:
        self._kwargs = {k: v for k, v in locals().items() if k not in ("self", "__class__")}
        if design is not None and not isinstance(design, Design):
            raise ValueError(f"design must be a pps_gym.core.Design, got {type(design).__name__}")
        self.design = design or DEFAULT_DESIGN
        self.clearance = check_range("clearance", clearance, 1e-4, 2e-3)
        self.randomisation = from_mapping(Randomisation, randomisation, "randomisation")
        self.reward_weights = from_mapping(RewardWeights, reward_weights, "reward_weights")
        if control_mode not in ("actuator", "pose"):
            raise ValueError(f"control_mode must be 'actuator' or 'pose', got {control_mode!r}")
        if fixed_shape is not None:
            fixed_shape = check_range("fixed_shape", fixed_shape, *SHAPE_RANGE)
        self.fixed_shape = fixed_shape
        self.damage_force = check_range("damage_force", damage_force, 0.0, 1e4, low_open=True)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}")
        for name, v in (("render_width", render_width), ("render_height", render_height)):
            if not isinstance(v, int) or not 16 <= v <= 2048:
                raise ValueError(f"{name} must be an integer in [16, 2048] pixels, got {v!r}")
        self.render_mode = render_mode
        self.render_size = (render_width, render_height)
        self.camera = _camera(render_target_position, render_distance, render_yaw, render_pitch, render_roll)
        if not isinstance(scenery, bool):
            raise ValueError(f"scenery must be True or False, got {scenery!r}")
        self._last_frame = 0.0  # time.perf_counter() of the last human-mode frame

        self.action_space = spaces.Box(-1.0, 1.0, (4,), np.float32)
        low = np.empty(OBS_SIZE, np.float32)
        high = np.empty(OBS_SIZE, np.float32)
        for sl, lo, hi, _ in OBS_LAYOUT.values():
            low[sl], high[sl] = lo, hi
        self.observation_space = spaces.Box(low, high, (OBS_SIZE,), np.float32)

        physics = from_mapping(SimConfig, sim_config, "sim_config")
        self.robot = PPSRobot(
            self.design,
            self.clearance,
            control_mode,
            fixed_shape,
            gui=render_mode == "human",
            physics=physics,
            scenery=scenery,
        )
        if render_mode == "human":
            self.robot.sim.show_camera(self.camera)
        self.task = InsertTask(self.randomisation, self.reward_weights, self.clearance, self.damage_force)
        self.tip_home = self.robot.sim.peg_tip()[0]
        self._closed = False
        self._prev_action = np.zeros(4)
        self._scenario: Scenario | None = None

    @property
    def dt(self) -> float:
        """Duration of one env step, s (the control period: ``CONTROL_PERIOD`` = 40 ms)."""
        return self.robot.dt

    # --------------------------------------------------------------- helpers
    def _hole_state(self, tip: Array) -> tuple[float, float]:
        """True (tip lateral distance to the hole axis, depth below the hole top along the axis), m."""
        v = tip - self._hole_pos
        along = float(v @ self._hole_axis)
        return float(np.linalg.norm(v - along * self._hole_axis)), -along

    def _observe(self, m: dict[str, Any]) -> NDArray[np.float32]:
        parts = [
            m["l"],
            m["l_dot"],
            [m["delta"]],
            m["ft"][:3],
            m["ft"][3:],
            m["pose_est"][:3],
            m["pose_est"][3:],
            self._hole_est_pos,
            self._hole_est_tilt,
            self._hole_est_pos - m["tip_est"],
            [math.log10(max(m["compliance_x"], 1e-12)), math.log10(max(m["compliance_ry"], 1e-12))],
            self._prev_action,
        ]
        obs = np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts]).astype(np.float32)
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    # ------------------------------------------------------------------- API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if options and "scenario" in options:
            scenario = Scenario.from_dict(options["scenario"])
        else:
            scenario = self.task.sample(self.np_random)
        self._scenario = scenario
        robot = self.robot
        robot.reset()
        sim = robot.sim
        top = self.tip_home + np.array([scenario.hole_offset[0], scenario.hole_offset[1], -scenario.start_height])
        sim.place_hole(top, (float(scenario.hole_tilt[0]), float(scenario.hole_tilt[1])))
        sim.set_friction(scenario.friction)
        sim.refresh_contacts()
        self._hole_pos, hole_rot = sim.hole_frame()  # the fixture does not move during an episode
        self._hole_axis = hole_rot[:, 2]
        self._hole_est_pos = top + scenario.position_error
        self._hole_est_tilt = scenario.hole_tilt + scenario.angle_error
        self._prev_action = np.zeros(4)
        self._disturbance = np.zeros(3)
        self._next_disturbance = 0
        self._steps = 0
        self._peak_force = 0.0
        self._positioning_error = 0.0
        self._touched = False
        self._tip, self._peg_axis = sim.peg_tip()
        lateral, depth = self._hole_state(self._tip)
        self._depth, self._force = depth, 0.0  # the state the next step starts from
        self.task.start(depth, lateral)
        m = robot.sense(
            self.np_random, (self.randomisation.ft_noise_force, self.randomisation.ft_noise_torque), stepped=False
        )
        health = {"ok": True, "reason": ""}
        info = self._info(StepState(lateral, depth, 0.0, m["delta"], np.zeros(4), True), m, health, False, None)
        info["scenario"] = scenario
        if self.render_mode == "human":
            self.render()
        return self._observe(m), info

    def _check_action(self, action: Any) -> Array:
        a = np.asarray(action, dtype=float)
        if a.shape != (4,):
            raise ValueError(f"action must have shape (4,), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a}")
        return np.clip(a, -1.0, 1.0)

    def step(self, action: Any):
        if self._scenario is None:
            raise RuntimeError("call reset() before step()")
        a = self._check_action(action)
        robot, sim = self.robot, self.robot.sim
        free = self._depth < -FREE_SPACE_HEIGHT and self._force < CONTACT_FORCE
        if free and self.randomisation.disturbance_force > 0:
            if self._steps >= self._next_disturbance:
                self._disturbance = self.task.disturbance(self.np_random)
                self._next_disturbance = self._steps + max(1, round(self.randomisation.disturbance_period / robot.dt))
            # the peg's mid point from the last step (the point is fixed to the peg)
            mid = self._tip + 0.5 * robot.peg.length * self._peg_axis
            sim.apply_external_wrench(self._disturbance, point=mid)
        else:
            sim.clear_external_wrench()
        robot.apply(a)
        sim.control_step()
        self._steps += 1
        force = float(np.linalg.norm(sim.contact_wrench()))
        self._peak_force = max(self._peak_force, force)
        tip, axis = sim.peg_tip()
        self._tip, self._peg_axis = tip, axis
        lateral, depth = self._hole_state(tip)
        self._depth, self._force = depth, force
        self._touched |= force >= CONTACT_FORCE
        m = robot.sense(self.np_random, (self.randomisation.ft_noise_force, self.randomisation.ft_noise_torque))
        # after sensing: the health includes the pose estimate
        health = robot.health(free_space=depth < -FREE_SPACE_HEIGHT and force < CONTACT_FORCE)
        if not self._touched and depth < -FREE_SPACE_HEIGHT:
            tip_cmd, top_cmd = robot.commanded_peg_points(m["l"])
            top = tip + robot.peg.length * axis
            self._positioning_error = float(max(np.linalg.norm(tip - tip_cmd), np.linalg.norm(top - top_cmd)))
        state = StepState(lateral, depth, force, m["delta"], a, bool(health["ok"]))
        success = self.task.is_success(state)
        failure = self.task.is_failure(state)
        reward, terms = self.task.reward(state, success, failure)
        self._prev_action = a
        info = self._info(state, m, health, success, terms)
        if self.render_mode == "human":
            self.render()
        return self._observe(m), reward, bool(success or failure), False, info

    def _info(
        self,
        state: StepState,
        m: dict[str, Any],
        health: dict[str, Any],
        success: bool,
        terms: dict[str, float] | None,
    ) -> dict[str, Any]:
        """The step info (``INFO_KEYS``); ``terms`` None (at reset) gives zero reward terms."""
        terms = dict(terms) if terms is not None else dict.fromkeys(REWARD_TERMS, 0.0)
        return {
            "is_success": bool(success),
            "contact_force": state.contact_force,
            "peak_contact_force": self._peak_force,
            "positioning_error": self._positioning_error,
            "tip_lateral_error": state.tip_lateral,
            "depth": state.depth,
            "delta": float(m["delta"]),
            "stiffness": 1.0 / float(m["compliance_ry"]),
            "physics_ok": bool(health["ok"]),
            "physics_reason": str(health["reason"]),
            "reward_terms": terms,
            **{f"reward_{name}": float(value) for name, value in terms.items()},
        }

    def render(self) -> NDArray[np.uint8] | None:
        """``rgb_array``: the frame (height, width, 3) seen by the camera. ``human``: the GUI shows the
        scene; this waits so that frames come at ``render_fps`` (real time), and returns None. Human mode
        renders on every ``step`` and ``reset`` by itself, as Gymnasium specifies."""
        if self.render_mode == "rgb_array":
            return self.robot.sim.render(*self.render_size, self.camera)
        if self.render_mode == "human":
            wait = self._last_frame + 1.0 / self.metadata["render_fps"] - time.perf_counter()
            if wait > 0:
                time.sleep(wait)
            self._last_frame = time.perf_counter()
        return None

    def close(self) -> None:
        if not self._closed:
            self.robot.close()
            self._closed = True

    def __getstate__(self) -> dict[str, Any]:
        return {"kwargs": self._kwargs}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state["kwargs"])  # type: ignore[misc]

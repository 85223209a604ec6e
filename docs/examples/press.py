"""PPS-Press-v0, an example of a contact task of one's own: press the tool's tip onto a pad and hold a force.

A contact task is a :class:`~pps_gym.envs.Task` with a fixture (:class:`~pps_gym.sim.FixtureSpec`, added with
:meth:`~pps_gym.sim.WorkCell.add_fixture`, placed per episode with :meth:`~pps_gym.sim.WorkCell.place_fixture`),
which reads the pad's force on the tool (:meth:`~pps_gym.sim.WorkCell.contact_wrench`) after every control
step. Its env takes ``damage_force`` and its info carries ``contact_force`` and ``peak_contact_force``: what
pps-eval's contact report reads (:class:`pps_agents.tasks.ContactReport`). ``press_policies.py`` beside it
adds the scripted policies.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

import pps_gym
from pps_gym.core.checks import check_range
from pps_gym.envs import EpisodeMetric, Measurement, ObsEntry, PPSRobot, PPSTaskEnv, StepResult, Task
from pps_gym.envs.core import ROBOT_INFO_KEYS, reward_info_keys
from pps_gym.envs.thresholds import CONTACT_FORCE, FREE_SPACE_HEIGHT
from pps_gym.sim import FixtureSpec, WorkCell

Array = NDArray[np.float64]
#: the pad: 60 mm square and 10 mm thick, its top face at z = 0 of its frame, on a pedestal
PAD = FixtureSpec(((0.03, 0.03, 0.005),), ((0.0, 0.0, -0.005),), ((0.0, 0.0, 0.0, 1.0),), pedestal_top=-0.01)
HOLD_STEPS = 10  # control steps in the force band that make a success (0.4 s)
FORCE_BAND = 2.0  # N: how far the normal force may be from the target while it is held
GAP_RANGE = (0.003, 0.006)  # m: the tip's height above the pad at the start
GAP_NOISE = 0.001  # m: standard deviation of the estimated gap's error (one draw per episode)
REWARD_TERMS = ("force", "success", "failure", "action")
INFO_KEYS = {
    "is_success": f"bool: the normal force was within {FORCE_BAND:g} N of target_force for {HOLD_STEPS} steps",
    "contact_force": "N: magnitude of the pad's force on the tool after this step",
    "peak_contact_force": "N: largest contact_force so far in the episode",
    "normal_force": "N: the pad's force on the tool along the pad's normal (up)",
    "rms_force_error": "N: root mean square of |normal_force - target_force| over the steps since first contact",
    "held_steps": "-: consecutive steps so far with the normal force in the band",
    **ROBOT_INFO_KEYS,
    **reward_info_keys(REWARD_TERMS),
}


class PressTask(Task):
    """Press the tip onto a level pad whose height is known to about 1 mm and hold ``target_force`` N; a
    contact force above ``damage_force`` N ends the episode as a failure."""

    entries = (ObsEntry("gap_estimate", 1, -0.05, 0.05, "m: the tip's estimated height above the pad"),)
    reward_terms = REWARD_TERMS
    info_keys = INFO_KEYS
    episode_metrics = (
        EpisodeMetric("peak_contact_force", "peak contact force (N)"),
        EpisodeMetric("rms_force_error", "RMS force error (N)"),
    )

    def __init__(self, sim: WorkCell, target_force: float, damage_force: float) -> None:
        super().__init__(sim)
        sim.add_fixture("pad", PAD)
        self.target_force, self.damage_force = target_force, damage_force
        self.scenario = {"gap": 0.0, "gap_error": 0.0}
        self.force, self.normal_force, self.peak_force = 0.0, 0.0, 0.0
        self.held_steps, self.sq_sum, self.contact_steps, self.pad_top = 0, 0.0, 0, 0.0

    @property
    def ft_noise(self) -> tuple[float, float]:
        return (0.2, 0.01)

    def reset(self, rng: np.random.Generator, options: dict[str, Any] | None) -> None:
        drawn = {"gap": rng.uniform(*GAP_RANGE), "gap_error": float(np.clip(rng.normal(0, GAP_NOISE), -0.003, 0.003))}
        given = (options or {}).get("scenario", {})
        if set(given) - set(drawn):
            raise ValueError(f"scenario keys must be among {sorted(drawn)}, got {sorted(given)}")
        self.scenario = {**drawn, **given}
        check_range("scenario gap", self.scenario["gap"], 0.001, 0.02)
        check_range("scenario gap_error", self.scenario["gap_error"], -0.005, 0.005)
        tip = self.sim.tool_tip()[0]
        self.pad_top = float(tip[2] - self.scenario["gap"])
        self.sim.place_fixture("pad", np.array([tip[0], tip[1], self.pad_top]))
        self.sim.refresh_contacts()  # the pad moved: contacts of its old place are gone
        self.force, self.normal_force, self.peak_force = 0.0, 0.0, 0.0
        self.held_steps, self.sq_sum, self.contact_steps = 0, 0.0, 0

    def after_physics(self) -> None:
        wrench = self.sim.contact_wrench("pad")  # the pad's force on the tool, world frame, N
        self.force, self.normal_force = float(np.linalg.norm(wrench)), float(wrench[2])
        self.peak_force = max(self.peak_force, self.force)
        error = abs(self.normal_force - self.target_force)
        if self.peak_force >= CONTACT_FORCE:
            self.sq_sum, self.contact_steps = self.sq_sum + error**2, self.contact_steps + 1
        self.held_steps = self.held_steps + 1 if error <= FORCE_BAND else 0

    def observation(self, m: Measurement) -> dict[str, Array]:
        return {"gap_estimate": np.array([m.tip_estimate[2] - self.pad_top + self.scenario["gap_error"]])}

    def evaluate(self, robot: PPSRobot, m: Measurement, action: Array) -> StepResult:
        gap = self.sim.tool_tip()[0][2] - self.pad_top
        health = robot.health(free_space=self.peak_force < CONTACT_FORCE and gap > FREE_SPACE_HEIGHT)
        success = self.held_steps >= HOLD_STEPS
        failure = not health.ok or self.force > self.damage_force
        terms = {
            "force": -min(abs(self.normal_force - self.target_force) / self.target_force, 1.0),
            "success": 10.0 if success else 0.0,
            "failure": -5.0 if failure else 0.0,
            "action": -0.01 * float(np.dot(action, action)),
        }
        return StepResult(sum(terms.values()), success or failure, self.info(m, health, success, terms))

    def task_info(self) -> dict[str, Any]:
        rms = math.sqrt(self.sq_sum / self.contact_steps) if self.contact_steps else 0.0
        task = {"contact_force": self.force, "peak_contact_force": self.peak_force, "normal_force": self.normal_force}
        return task | {"rms_force_error": rms, "held_steps": float(self.held_steps)}


class PPSPressEnv(PPSTaskEnv):
    """Press the tool's tip onto a pad 3-6 mm below it (its height known to about 1 mm) and hold
    ``target_force`` N within 2 N for 0.4 s; a contact force above ``damage_force`` N is a failure."""

    task_class = PressTask

    def __init__(self, target_force: float = 10.0, damage_force: float = 40.0, **shared: Any) -> None:
        self.target_force = check_range("target_force", target_force, 1.0, 30.0)
        self.damage_force = check_range("damage_force", damage_force, self.target_force, 1e4, low_open=True)
        super().__init__({"target_force": target_force, "damage_force": damage_force}, **shared)
        self.start(PressTask(self.robot.sim, self.target_force, self.damage_force))


pps_gym.register_task("PPS-Press-v0", f"{__name__}:PPSPressEnv", max_episode_steps=100)

"""No tunnelling: the peg driven into the chamfer and onto the hole floor at the env's fastest speed.

The robot's physics (2 ms steps, ``control_config()``) with the peg commanded straight down at the
fastest z speed an action can command (``POSE_STEP[0]`` = 0.02 m/s), checked after every physics step
until the contact force passes the env's damage force (where an episode ends). The deepest contact
penetration must stay below ``PENETRATION_TOL``, under the 0.25 mm radial clearance, and the tip must
never pass through the floor. (Measured on 2026-12-14: 0.16 mm at the chamfer with a 1 mm offset and
0.04 mm on the floor; with 30 solver iterations instead of 15, 0.11 mm at the chamfer; with the 1 ms
physics, 0.02-0.05 mm.)

Also: what the sim reports of the contacts on the chamfer (their normal and force), and a replayed episode that
jammed on a stale contact point with PyBullet's contact breaking threshold (see ``SimConfig``).
"""

import math
from collections.abc import Iterator

import numpy as np
import pytest

from pps_gym.core import inverse_position
from pps_gym.envs import DEFAULT_DESIGN
from pps_gym.envs.robot import POSE_STEP, control_config
from pps_gym.sim import CellSim, FixtureSpec, HoleSpec, SimConfig, ToolSpec
from pps_gym.sim.config import PYBULLET_CONTACT_BREAKING_THRESHOLD

PENETRATION_TOL = 2e-4  # m
DAMAGE_FORCE = 50.0  # N, the env's default damage_force
START_GAP = 0.005  # m of free descent before the first contact
HOLE = "hole"  # the fixture's name in these cells


def _cell(hole: HoleSpec) -> CellSim:
    """A cell with the default tool and the hole ``hole``."""
    sim = CellSim(DEFAULT_DESIGN, control_config(), tool=ToolSpec())
    sim.add_fixture(HOLE, FixtureSpec.of_hole(sim.tool_spec.width, hole))
    return sim


def _descend(sim: CellSim, offset_x: float, seconds: float) -> Iterator[np.ndarray]:
    """Put the hole ``offset_x`` (m) beside and ``START_GAP`` below the tip, then command the peg straight down
    at the fastest z speed, yielding the hole's top (world, m) after each physics step for at most ``seconds``."""
    tip, _ = sim.tool_tip()
    sim.place_fixture(HOLE, tip + np.array([offset_x, 0.0, -START_GAP]))
    sim.refresh_contacts()
    top, _ = sim.fixture_frame(HOLE)
    z0, dt = sim.home_pose[2], sim.config.dt
    for k in range(int(seconds / dt)):
        sim.set_actuator_targets(inverse_position(sim.design, z0 - POSE_STEP[0] * k * dt, 0.0, 0.0))
        sim.step(1)
        yield top


def _drive_down(offset_x: float, seconds: float = 3.0) -> dict[str, float]:
    """Descend onto a hole offset by ``offset_x`` (m); deepest penetration (m, >= 0), peak force (N),
    lowest tip height relative to the hole top (m) and whether the damage force was reached."""
    sim = _cell(HoleSpec())
    try:
        out = {"penetration": 0.0, "force": 0.0, "lowest": np.inf, "damaged": False}
        for top in _descend(sim, offset_x, seconds):
            for contact in sim.contacts(HOLE):
                out["penetration"] = max(out["penetration"], -contact.distance)  # distance < 0: overlap
            out["force"] = max(out["force"], float(np.linalg.norm(sim.contact_wrench(HOLE))))
            out["lowest"] = min(out["lowest"], float(sim.tool_tip()[0][2] - top[2]))
            if out["force"] > DAMAGE_FORCE:
                out["damaged"] = True
                break
        return out
    finally:
        sim.close()


@pytest.mark.parametrize("offset_x", [0.001, 0.002])
def test_peg_pressed_into_the_chamfer_does_not_tunnel(offset_x):
    result = _drive_down(offset_x)
    assert result["damaged"], "the descent must press until the damage force"
    assert result["force"] > DAMAGE_FORCE
    assert 0.0 < result["penetration"] < PENETRATION_TOL


def test_peg_pressed_onto_the_floor_does_not_tunnel():
    hole = HoleSpec()
    result = _drive_down(0.0)
    assert result["damaged"], "the peg must reach the floor and press until the damage force"
    assert 0.0 < result["penetration"] < PENETRATION_TOL
    assert result["lowest"] > -hole.depth - PENETRATION_TOL
    assert result["lowest"] < -hole.depth + 1e-3  # it did reach the floor


def test_contacts_on_the_chamfer_push_the_peg_up_and_towards_the_axis():
    hole = HoleSpec()
    sim = _cell(hole)
    try:
        for _ in _descend(sim, 0.002, seconds=6.0):  # the tip lands on the -x funnel plate
            if np.linalg.norm(sim.contact_wrench(HOLE)) >= 10.0:
                break
        loaded = [c for c in sim.contacts(HOLE) if c.normal_force > 0.0]
        assert loaded, "the descent must press on the chamfer"
        for contact in loaded:
            np.testing.assert_allclose(contact.normal, [math.sqrt(0.5), 0.0, math.sqrt(0.5)], atol=0.05)
            assert contact.distance < PENETRATION_TOL
        normal = np.linalg.norm(sum(c.normal_force * c.normal for c in loaded))
        total = np.linalg.norm(sim.contact_wrench(HOLE))  # normal plus friction, at most hole.friction of it
        assert normal <= total + 1e-9 <= normal * math.sqrt(1 + hole.friction**2) + 1e-6
    finally:
        sim.close()


def _wedge_case(threshold: float) -> tuple[bool, float]:
    """The shipped policy's episode 3300 at 0.2 mm clearance, with contact breaking threshold ``threshold``
    (m): (inserted, the farthest any loaded contact's two points drifted apart across its normal, m)."""
    import gymnasium as gym
    from pps_agents.evaluation.policies import load_policy, start_episode

    env = gym.make("PPS-Insert-v0", clearance=2e-4, sim_config={"contact_breaking_threshold": threshold})
    try:
        policy, unwrapped, drift = load_policy("pretrained", env), env.unwrapped, 0.0
        obs, _ = env.reset(seed=3300)
        start_episode(policy, obs, 3300)
        while True:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            for c in unwrapped.robot.sim.contacts(unwrapped.task.hole):
                if c.normal_force > 0.0:
                    apart = c.peg_position - c.position
                    drift = max(drift, float(np.linalg.norm(apart - (apart @ c.normal) * c.normal)))
            if terminated or truncated:
                return bool(info["is_success"]), drift
    finally:
        env.close()


def test_no_stale_contact_wedges_the_peg_at_the_rim():
    """With PyBullet's default threshold (0.02 m) this episode jams at the rim: a contact point kept from the
    funnel plate, up to 0.8 mm from where the peg now is, pushes it against the opposite wall. The env's
    threshold drops such points, and the policy inserts."""
    threshold = SimConfig().contact_breaking_threshold
    inserted, drift = _wedge_case(threshold)
    assert inserted and drift <= threshold
    inserted, drift = _wedge_case(PYBULLET_CONTACT_BREAKING_THRESHOLD)
    assert not inserted and drift > 2 * threshold

"""No tunnelling: the peg driven into the chamfer and onto the hole floor at the env's fastest speed.

The robot's physics (2 ms steps, ``control_config()``) with the peg commanded straight down at the
fastest z speed an action can command (``POSE_STEP[0]`` = 0.02 m/s), checked after every physics step
until the contact force passes the env's damage force (where an episode ends). The deepest contact
penetration must stay below ``PENETRATION_TOL``, under the 0.25 mm radial clearance, and the tip must
never pass through the floor. (Measured on 2026-12-14: 0.16 mm at the chamfer with a 1 mm offset and
0.04 mm on the floor; with 30 solver iterations instead of 15, 0.11 mm at the chamfer; with the 1 ms
physics, 0.02-0.05 mm.)
"""

import numpy as np
import pytest

from pps_gym.core import inverse_position
from pps_gym.envs.insert_env import DEFAULT_DESIGN
from pps_gym.envs.robot import POSE_STEP, control_config
from pps_gym.sim import HoleSpec, InsertionSim, PegSpec

PENETRATION_TOL = 2e-4  # m
DAMAGE_FORCE = 50.0  # N, the env's default damage_force
START_GAP = 0.005  # m of free descent before the first contact


def _drive_down(offset_x: float, seconds: float = 3.0) -> dict[str, float]:
    """Descend onto a hole offset by ``offset_x`` (m); deepest penetration (m, >= 0), peak force (N),
    lowest tip height relative to the hole top (m) and whether the damage force was reached."""
    sim = InsertionSim(DEFAULT_DESIGN, control_config(), peg=PegSpec(), hole=HoleSpec())
    try:
        tip, _ = sim.peg_tip()
        sim.place_hole(tip + np.array([offset_x, 0.0, -START_GAP]))
        sim.refresh_contacts()
        top, _ = sim.hole_frame()
        client, z0, dt = sim._pb.client, sim.home_pose[2], sim.config.dt
        out = {"penetration": 0.0, "force": 0.0, "lowest": np.inf, "damaged": False}
        for k in range(int(seconds / dt)):
            sim.set_actuator_targets(inverse_position(sim.design, z0 - POSE_STEP[0] * k * dt, 0.0, 0.0))
            sim.step(1)
            for point in client.getContactPoints(bodyA=sim.mech.body, bodyB=sim.hole_body):
                out["penetration"] = max(out["penetration"], -point[8])  # contactDistance < 0: overlap
            out["force"] = max(out["force"], float(np.linalg.norm(sim.contact_wrench())))
            out["lowest"] = min(out["lowest"], float(sim.peg_tip()[0][2] - top[2]))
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

"""The MuJoCo cell against the PyBullet one and the core: the same settled home, F/T reading and contact force
directions, fixtures that move and save with the state, and the same rollout from the same commands."""

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401
from pps_gym.core import Design
from pps_gym.sim import ENGINES, CellSim, FixtureSpec, HoleSpec, WorkCell, make_cell
from pps_gym.sim.mujoco.cell import MuJoCoCell

SHAPES = ((60.0, 60.0), (90.0, 10.0), (60.0, 8.0))  # (gamma, delta), deg


def test_every_engine_is_a_cell_and_a_bad_name_is_refused_naming_the_engines():
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    for engine in ENGINES:
        cell = make_cell(engine, design)
        assert isinstance(cell, WorkCell)
        cell.close()
    assert isinstance(make_cell("mujoco", design), MuJoCoCell)
    with pytest.raises(ValueError, match=r"engine must be one of \['mujoco', 'pybullet'\], got 'bullet'"):
        make_cell("bullet", design)
    with pytest.raises(ValueError, match=r"engine must be one of \['mujoco', 'pybullet'\], got 'ode'"):
        gym.make("PPS-Insert-v0", engine="ode")


@pytest.mark.parametrize(("gamma", "delta"), SHAPES)
def test_the_settled_home_and_its_ft_reading_are_pybullets(gamma, delta):
    design = Design.from_degrees(0.125, 0.125, delta, gamma)
    bullet, mujoco = CellSim(design), MuJoCoCell(design)
    pose_b, pose_m = bullet.platform_pose(), mujoco.platform_pose()
    assert np.abs(pose_m[:3] - pose_b[:3]).max() < 1e-5  # m: 0.01 mm, under the same gravity and springs
    assert np.degrees(np.abs(pose_m[3:] - pose_b[3:])).max() < 0.01
    np.testing.assert_allclose(mujoco.ft_raw(), bullet.ft_raw(), atol=2e-3)  # the tool's weight, the same sign
    np.testing.assert_allclose(mujoco.actuator_state()[0], bullet.actuator_state()[0], atol=1e-6)
    assert mujoco.health().ok and mujoco.health().closure_error < 1e-6
    bullet.close()


def test_a_fixture_is_placed_contacts_push_the_tool_out_and_reset_parks_it_again():
    cell = MuJoCoCell(Design.from_degrees(0.125, 0.125, 60.0, 60.0))
    cell.add_fixture("hole", FixtureSpec.of_hole(cell.tool_spec.width, HoleSpec()))
    tip, _ = cell.tool_tip()
    np.testing.assert_allclose(cell.fixture_frame("hole")[0], [0.0, 0.0, -1.0])
    cell.place_fixture("hole", tip + np.array([0.010, 0.0, -0.004]), (0.0, 0.01))  # the tip above a wall's top
    position, rot = cell.fixture_frame("hole")
    np.testing.assert_allclose(position, tip + np.array([0.010, 0.0, -0.004]))
    assert rot[0, 2] == pytest.approx(np.sin(0.01))
    cell.set_actuator_targets(cell.home_inputs - 0.01)  # down (l runs up its rail) onto the wall's top
    for _ in range(10):
        cell.control_step()
    force = cell.contact_wrench("hole")
    assert force[2] > 5.0  # N: the wall pushes the tool up
    points = cell.contacts("hole")
    assert points and all(p.normal[2] > 0.9 and p.normal_force > 0 for p in points)
    assert sum(p.normal_force for p in points) == pytest.approx(force @ points[0].normal, rel=0.2)
    cell.reset()
    np.testing.assert_allclose(cell.fixture_frame("hole")[0], [0.0, 0.0, -1.0])
    assert not cell.contacts("hole")


def _rollout(cell: WorkCell) -> np.ndarray:
    """30 control steps of moving actuators, a turning shape and a push at the tip: pose, F/T, shape."""
    out = []
    for k in range(30):
        cell.set_actuator_targets(cell.home_inputs + 0.002 * np.sin([k, k + 1, k + 2]))
        cell.set_shape(np.radians(60.0 - k))
        cell.apply_external_wrench([1.0, 0.0, 0.0], point=cell.tool_tip()[0])
        cell.control_step()
        out.append(np.concatenate([cell.platform_pose(), cell.ft_raw(), [cell.shape_angle()]]))
    return np.array(out)


def test_the_same_commands_give_the_same_rollout_bit_for_bit_and_pybullets_motion():
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    first, second = _rollout(MuJoCoCell(design)), _rollout(MuJoCoCell(design))
    assert np.array_equal(first, second)
    bullet = CellSim(design)
    theirs = _rollout(bullet)
    bullet.close()
    turned = np.degrees(0.5 * 30 * 5 * 2e-3)  # the shape at its speed limit, 0.5 rad/s, for 30 control steps of 10 ms
    assert np.degrees(first[-1, -1]) == pytest.approx(60.0 - turned, abs=0.6)
    assert np.degrees(np.abs(first[:, -1] - theirs[:, -1])).max() < 0.6  # deg
    assert np.abs(first[:, :2] - theirs[:, :2]).max() < 1e-4  # m: the MP moved alike sideways (0.1 mm)
    assert np.abs(first[:, 2] - theirs[:, 2]).max() < 1e-3  # and within 1 mm of its 2 mm strokes up and down


def test_the_guards_loop_force_is_the_connect_constraints_force():
    import mujoco

    cell = MuJoCoCell(Design.from_degrees(0.125, 0.125, 20.0, 60.0))
    cell.apply_external_wrench([30.0, -20.0, 10.0], point=cell.tool_tip()[0])
    for _ in range(5):
        cell.control_step()
    health, d, m = cell.health(), cell.data, cell.model
    rows = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    ids, forces = d.efc_id[: d.nefc][rows], d.efc_force[: d.nefc][rows]
    loops = [m.equality(name).id for name in ("loop_2", "loop_3")]
    expected = max(float(np.linalg.norm(forces[ids == e])) for e in loops)
    assert health.max_constraint_force == pytest.approx(expected, rel=1e-12) and expected > 1.0

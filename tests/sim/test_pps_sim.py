import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from pps_gym.core import Design, complete_pose, inverse_position
from pps_gym.sim import PPSSim, SimConfig

STAR = Design.from_degrees(0.125, 0.125, 60, 90)


@pytest.fixture
def sim():
    s = PPSSim(STAR, SimConfig(gravity=0.0))
    yield s
    s.close()


def test_home_state_is_the_core_pose(sim):
    np.testing.assert_allclose(sim.platform_pose(), complete_pose(STAR, 0.3, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(sim.actuator_positions(), inverse_position(STAR, 0.3, 0.0, 0.0), atol=1e-12)
    assert sim.shape_angle() == pytest.approx(STAR.delta, abs=1e-12)
    assert sim.health().ok


def test_shape_actuator_respects_its_speed_limit(sim):
    sim.set_shape(math.radians(20))
    angles = []
    for _ in range(10):
        sim.step(100)
        angles.append(sim.shape_angle())
    rates = np.abs(np.diff(angles)) / (100 * sim.config.dt)
    assert rates.max() <= sim.config.shape_speed_limit * 1.01
    assert rates.max() >= sim.config.shape_speed_limit * 0.95
    sim.step(2000)
    assert sim.shape_angle() == pytest.approx(math.radians(20), abs=1e-4)


def test_external_wrench_is_held_until_cleared(sim):
    sim.step(10)
    ref = sim.platform_pose()
    sim.apply_external_wrench([0.0, 0.0, -20.0])
    sim.step(1500)
    down = sim.platform_pose()[2] - ref[2]
    assert down < -1e-4
    sim.clear_external_wrench()
    sim.step(1500)
    assert sim.platform_pose()[2] == pytest.approx(ref[2], abs=1e-7)


def test_bad_commands_raise_and_change_nothing(sim):
    before = sim.actuator_positions()
    for bad, match in (
        ([0.3, 0.3], r"l must have shape \(3,\)"),
        ([0.3, np.nan, 0.3], "l must be finite"),
        ([0.3, 0.3, 5.0], r"l must be within actuator_range \[0, 0.8\] m"),
    ):
        with pytest.raises(ValueError, match=match):
            sim.set_actuator_targets(bad)
    with pytest.raises(ValueError, match=r"delta must be in \[0, 1.5708\]"):
        sim.set_shape(-0.1)
    with pytest.raises(ValueError, match="n must be a non-negative integer"):
        sim.step(-1)
    with pytest.raises(ValueError, match=r"force must have shape \(3,\)"):
        sim.apply_external_wrench([1.0, 0.0])
    with pytest.raises(ValueError, match="point must be finite"):
        sim.apply_external_wrench([1.0, 0.0, 0.0], point=[0.0, np.inf, 0.0])
    sim.step(100)
    np.testing.assert_allclose(sim.actuator_positions(), before, atol=1e-12)


def test_close_is_idempotent():
    s = PPSSim(STAR)
    s.close()
    s.close()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"dt": 0.0}, "dt"),
        ({"k_actuator": -1.0}, "k_actuator"),
        ({"erp": 1.5}, "erp"),
        ({"actuator_range": (0.5, 0.1)}, "actuator_range"),
        ({"k_constraint": 1e6}, "k_constraint"),
        ({"solver_iterations": 0}, "solver_iterations"),
        ({"contact_breaking_threshold": 0.0}, "contact_breaking_threshold"),
    ],
)
def test_config_validation_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        SimConfig(**kwargs)


def test_only_the_sim_package_imports_pybullet():
    root = pathlib.Path(__file__).resolve().parents[2] / "pps_gym"
    offenders = [
        str(p.relative_to(root))
        for p in root.rglob("*.py")
        if "import pybullet" in p.read_text() or "from pybullet" in p.read_text()
    ]
    assert offenders and all(o.startswith("sim/") for o in offenders), offenders
    core_sources = "\n".join(p.read_text() for p in (root / "core").glob("*.py"))
    assert "gymnasium" not in core_sources and "pybullet" not in core_sources
    code = "import sys, pps_gym.core, pps_gym.maps; assert 'pybullet' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_gui_without_a_display_raises_instead_of_exiting():
    """PyBullet's GUI connection exits the process from C without a display: the env must raise first."""
    code = (
        "import gymnasium as gym, pps_gym\n"
        "try:\n"
        "    gym.make('PPS-Insert-v0', render_mode='human')\n"
        "except RuntimeError as exc:\n"
        "    print('raised:', exc)\n"
        "print('survived')\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "raised: PyBullet's GUI needs a display, and DISPLAY is not set" in out.stdout
    assert "survived" in out.stdout


def test_display_problem_names_the_missing_display(monkeypatch):
    from pps_gym.sim.client import display_problem

    monkeypatch.delenv("DISPLAY", raising=False)
    assert display_problem() == "DISPLAY is not set"
    import ctypes.util

    if ctypes.util.find_library("X11") is None:
        pytest.skip("libX11 is not installed: a set DISPLAY cannot be probed")
    monkeypatch.setenv("DISPLAY", ":97")  # no X server there
    assert display_problem() == "cannot connect to the X display ':97'"


def test_a_task_adds_its_fixture_after_construction_and_reset_keeps_it():
    from pps_gym.envs import DEFAULT_DESIGN
    from pps_gym.envs.robot import control_config
    from pps_gym.sim import CellSim, FixtureSpec, HoleSpec

    sim = CellSim(DEFAULT_DESIGN, control_config())
    assert "hole" not in sim._pb.bodies
    body = sim.add_fixture("hole", FixtureSpec.of_hole(sim.tool_spec.width, HoleSpec(clearance=3e-4)))
    assert sim.fixtures["hole"] == body
    sim.place_fixture("hole", np.array([0.0, 0.0, 0.15]))
    sim.reset()  # the saved state includes the fixture, back at its build position
    assert sim.fixture_frame("hole")[0][2] == pytest.approx(-1.0)
    with pytest.raises(RuntimeError, match="has its hole fixture already"):
        sim.add_fixture("hole", FixtureSpec.of_hole(sim.tool_spec.width, HoleSpec()))
    sim.close()


def test_start_shape_states_are_settled_at_their_shape_and_restored_by_index():
    from pps_gym.envs import DEFAULT_DESIGN
    from pps_gym.envs.robot import control_config
    from pps_gym.sim import CellSim, FixtureSpec, HoleSpec

    sim = CellSim(DEFAULT_DESIGN, control_config())
    sim.add_fixture("hole", FixtureSpec.of_hole(sim.tool_spec.width, HoleSpec()))
    starts = [sim.add_start_shape(math.radians(deg)) for deg in (5.0, 30.0)]
    assert [s.index for s in starts] == [0, 1]
    np.testing.assert_allclose(
        starts[0].inputs, inverse_position(DEFAULT_DESIGN.with_shape(delta=math.radians(5.0)), 0.3, 0.0, 0.0)
    )
    for start in (*starts, None):
        sim.reset(None if start is None else start.index)
        delta = DEFAULT_DESIGN.delta if start is None else start.delta
        assert sim.shape_angle() == pytest.approx(delta, abs=1e-3)
        settled = sim.platform_pose()
        sim.control_step()  # at its own targets, settled: nothing moves
        np.testing.assert_allclose(sim.platform_pose(), settled, atol=1e-5)
        assert sim.shape_angle() == pytest.approx(delta, abs=1e-3)
    with pytest.raises(RuntimeError, match="add fixtures before start shapes"):
        sim.add_fixture("plate", FixtureSpec.of_hole(sim.tool.width, HoleSpec()))
    with pytest.raises(ValueError, match=r"delta must be in \(0, 1.5708\]"):
        sim.add_start_shape(0.0)
    sim.close()

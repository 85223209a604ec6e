"""The validation experiments of ``pps_gym.sim.validate`` for each engine, at the report's sizes (about 90 s in
all for PyBullet, a few seconds for MuJoCo)."""

import math

import numpy as np
import pytest

from pps_gym.sim import validate
from pps_gym.sim.validate import (
    COMPLIANCE_TARGET,
    check_compliance,
    check_determinism,
    check_guard,
    check_pose,
    check_shape_sweep,
    compared_terms,
)

ENGINES = pytest.mark.parametrize("engine", ["pybullet", "mujoco"])


@ENGINES
def test_pose_without_and_with_gravity(engine):
    out = check_pose(50, seed=0, engine=engine)
    assert max(out["pos_err"]) < 1e-4
    assert max(out["ang_err"]) < 0.01
    assert max(out["grav_disp"]) > 1e-4  # gravity really moved the MP
    assert max(out["grav_err"]) < 2e-4
    assert np.ptp(out["deltas"]) > math.radians(60)


@ENGINES
def test_pose_at_gamma_60(engine):
    out = check_pose(10, seed=1, gamma=math.radians(60), engine=engine)
    assert max(out["pos_err"]) < 1e-4 and max(out["ang_err"]) < 0.01 and max(out["grav_err"]) < 2e-4


@pytest.fixture(scope="module")
def compliance_rows():
    """PyBullet's compliance experiment (about 30 s), run once for its test and the report's."""
    return check_compliance()


@ENGINES
def test_compliance_matches_the_6x6_model(engine, compliance_rows):
    rows = compliance_rows if engine == "pybullet" else check_compliance(engine=engine)
    assert len(rows) == 2 * 4 * 2
    for row in rows:
        mask = compared_terms(row)
        assert mask.sum() >= 5
        ratio = row["sim"][mask] / row["model"][mask]
        assert np.all(np.abs(ratio - 1) < COMPLIANCE_TARGET[engine]), (row["gamma"], row["delta"], row["point"], ratio)
    # and the near-singular growth is real in the simulation
    lateral = {r["delta"]: r["sim"][0] for r in rows if r["gamma"] == 90 and r["point"] == "centre"}
    assert lateral[5] > 50 * lateral[60]


@ENGINES
def test_shape_sweep_holds_the_loops_and_the_pose(engine):
    out = check_shape_sweep(engine=engine)
    assert out["finite"]
    assert min(out["delta"]) < math.radians(2.5) and max(out["delta"]) > math.radians(59)
    assert max(out["closure"]) < 5e-4
    assert max(out["pose_err"]) < 5e-4


@ENGINES
def test_guard_flags_jams_quickly_and_reset_recovers(engine):
    out = check_guard(engine)
    con = out["conflict"]
    assert con["model_step"] is not None and con["flagged_step"] is not None
    assert abs(con["flagged_step"] - con["model_step"]) <= 2 and con["finite"]
    lim = out["limit"]
    assert lim["reached_step"] is not None and lim["flagged_step"] is not None
    assert lim["flagged_step"] - lim["reached_step"] <= 2 and lim["finite"]
    jam = out["shape_jam"]
    assert jam["model_infeasible_step"] is not None and jam["flagged_step"] is not None
    assert jam["flagged_step"] - jam["model_infeasible_step"] <= 2 and jam["finite"]
    assert out["conflict_recovered"] and out["limit_recovered"] and out["shape_jam_recovered"]


@ENGINES
def test_determinism(engine):
    out = check_determinism(engine=engine)
    assert out == {k: True for k in out}
    assert set(out) == {"two_instances_identical", "reset_replay_identical", "interleaved_identical", "moved"}


def test_validation_report(tmp_path, monkeypatch, compliance_rows):
    # every experiment runs for the report, the compliance one as its own test ran it
    monkeypatch.setattr(validate, "check_compliance", lambda engine: compliance_rows)
    assert validate.main(["--out", str(tmp_path), "--cases", "3"]) == 0
    text = (tmp_path / "validation.md").read_text()
    assert "## 2. Compliance" in text and "interleaved identical: True" in text and "## 6. Contact penetration" in text
    assert (tmp_path / "compliance.png").stat().st_size > 10_000
    assert (tmp_path / "shape_sweep.png").stat().st_size > 10_000


@ENGINES
def test_a_peg_pushed_into_the_holes_wall_sinks_less_than_0_05_mm(engine):
    out = validate.check_penetration(engine)
    assert out["wall_n"] == pytest.approx(8.0, rel=0.1)  # the side is at the wall: the wall takes the push
    assert 0.0 < out["steady_mm"] < 0.05 and out["peak_mm"] >= out["steady_mm"]

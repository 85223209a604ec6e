"""A design study's row against the analytic core, computed independently: the indices with the study's
characteristic length, the compliance at the tool's tip below the MP, the platform that ``b_over_a`` scales,
and a switch part's two shapes."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from pps_agents.design.evaluate import COMPLIANCE_TERMS, HOME_Z, design_of, evaluate_design
from pps_agents.design.study import DesignPoint, load_study

from pps_gym.core import Design, cartesian_compliance, complete_pose, global_indices
from pps_gym.sim import SimConfig

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def study():
    return replace(load_study(REPO / "configs" / "design" / "tiny.yaml"), episodes=1)


def _part(study, name):
    return next(p for p in study.parts if p.name == name)


def _point(**values: float) -> DesignPoint:
    return DesignPoint(tuple(values.items()))


def test_b_over_a_scales_the_platform_against_the_studys_base_and_changes_the_indices(study):
    track = _part(study, "track")
    designs = {r: design_of(study, track, _point(gamma_deg=60.0, delta_deg=60.0, b_over_a=r)) for r in (0.8, 1.2)}
    for ratio, design in designs.items():
        assert design.b == study.a and math.isclose(design.b / design.a, ratio)
    gci = {
        r: global_indices(d, norm="2", characteristic_length=study.characteristic_length).gci
        for r, d in designs.items()
    }
    assert gci[0.8] > 1.2 * gci[1.2]  # a larger platform against the same base: another mechanism


def test_a_designs_row_holds_the_cores_indices_and_the_compliance_at_the_tip_below_the_mp(study):
    track = _part(study, "track")
    row = evaluate_design(study, track, _point(gamma_deg=60.0, delta_deg=60.0, b_over_a=1.0)).row
    design = Design(0.125, 0.125, math.radians(60.0), math.radians(60.0))
    for norm in ("2", "fro"):
        g = global_indices(design, norm=norm, characteristic_length=study.characteristic_length)
        assert (row[f"gci_{norm}"], row[f"gpi_{norm}"], row[f"gsi_{norm}"]) == pytest.approx((g.gci, g.gpi, g.gsi))
    physics, length = SimConfig(), row["tool_length_mm"] / 1e3
    assert length == 0.094  # the task's tool
    pose = complete_pose(design, HOME_Z, 0.0, 0.0)
    below = cartesian_compliance(
        design, pose, physics.k_actuator, physics.k_constraint, pose[:3] - np.array([0.0, 0.0, length])
    )
    above = cartesian_compliance(
        design, pose, physics.k_actuator, physics.k_constraint, pose[:3] + np.array([0.0, 0.0, length])
    )
    for i, name in enumerate(COMPLIANCE_TERMS):
        assert row[f"c_{name}"] == pytest.approx(below[i, i])
    assert not np.isclose(row["c_x"], above[0, 0])  # the side of the MP matters: the tip is below it
    assert 0.05 < row["rms_error_mm"] < 5.0  # mm, not m: the stiff shape holds the 94 mm tool to about 0.1 mm


def test_the_studys_characteristic_length_reaches_the_indices(study):
    track = _part(study, "track")
    longer = replace(study, characteristic_length=0.25)
    design = design_of(study, track, _point(gamma_deg=60.0, delta_deg=60.0, b_over_a=1.0))
    g = global_indices(design, norm="2", characteristic_length=0.25)
    row = evaluate_design(longer, track, _point(gamma_deg=60.0, delta_deg=60.0, b_over_a=1.0)).row
    assert row["gci_2"] == pytest.approx(g.gci)
    assert row["gci_2"] != pytest.approx(global_indices(design, norm="2", characteristic_length=0.125).gci)


def test_a_switch_parts_row_has_the_indices_of_its_positioning_and_its_contact_shape(study):
    insert = _part(study, "insert")
    point = _point(gamma_deg=60.0, positioning_deg=60.0, contact_deg=3.0, b_over_a=1.0)
    row = evaluate_design(study, insert, point).row
    assert row["feasible"]
    for prefix, delta in (("pos_", 60.0), ("contact_", 3.0)):
        design = Design(0.125, 0.125, math.radians(delta), math.radians(60.0))
        g = global_indices(design, norm="2", characteristic_length=study.characteristic_length)
        assert row[f"{prefix}gci_2"] == pytest.approx(g.gci)
    assert row["pos_gci_2"] != pytest.approx(row["contact_gci_2"], rel=0.05)  # two shapes, two mechanisms
    assert 0.1 < row["positioning_error_mm"] < 10.0  # mm, from the episodes' metres
    assert row["contact_c_ry"] > 10 * row["pos_c_ry"]  # and the tool turns about its tip


def test_a_kept_row_is_read_and_its_design_never_evaluated_again(study, tmp_path, monkeypatch):
    import json

    from pps_agents.design import driver
    from pps_agents.design.rows import design_file

    point = _point(gamma_deg=60.0, delta_deg=60.0, b_over_a=1.0)
    calls = []
    monkeypatch.setattr(driver, "evaluate_design", lambda *args: calls.append(args) or evaluate_design(*args))
    row = driver._evaluate_or_read(study, "track", point, tmp_path)
    path = design_file(tmp_path, "track", point)
    assert len(calls) == 1 and json.loads(path.read_text())["row"] == row
    stamp = path.stat().st_mtime_ns

    def must_not_run(*args):
        raise AssertionError("a design whose row is kept was evaluated again")

    monkeypatch.setattr(driver, "evaluate_design", must_not_run)
    assert driver._evaluate_or_read(study, "track", point, tmp_path) == row
    assert path.stat().st_mtime_ns == stamp and not list(path.parent.glob("*.tmp*"))


def test_a_metric_interval_brackets_the_mean_and_a_constant_is_its_own():
    from pps_agents.design.evaluate import _interval

    rng = np.random.default_rng(0)
    low, high = _interval(np.array([1.0, 2.0, 3.0, 4.0]), rng)
    assert low < 2.5 < high and 1.0 <= low and high <= 4.0
    assert _interval(np.array([2.0, 2.0, 2.0]), rng) == (2.0, 2.0)

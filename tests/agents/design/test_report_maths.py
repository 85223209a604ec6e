"""The design report's mathematics on made-up numbers with known answers: the Pareto front and its
hypervolume, Spearman's interval, the best design's direction and spread, and the search report's line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from pps_agents.design import report
from pps_agents.design.report import _best, _best_spread, hypervolume, pareto_front, spearman_estimate
from pps_agents.design.study import load_study

REPO = Path(__file__).resolve().parents[3]


def test_the_front_keeps_the_lower_second_objective_of_a_tie_in_the_first():
    points = np.array([[1.0, 5.0], [1.0, 3.0], [2.0, 2.0], [3.0, 4.0], [np.nan, 0.0]])
    np.testing.assert_array_equal(pareto_front(points), [[1.0, 3.0], [2.0, 2.0]])


def test_the_hypervolume_of_a_known_front_and_of_a_point_beyond_the_reference():
    assert hypervolume(np.array([[1.0, 3.0], [2.0, 2.0]]), (4.0, 4.0)) == 1.0 * 1.0 + 2.0 * 2.0
    beyond = np.array([[1.0, 3.0], [2.0, 2.0], [11.0, 0.0]])  # (11, 0) is on the front but past the reference
    assert hypervolume(beyond, (10.0, 10.0)) == 1.0 * 7.0 + 8.0 * 8.0
    assert hypervolume(np.array([[12.0, 1.0]]), (10.0, 10.0)) == 0.0


def test_spearmans_interval_holds_the_estimate_strictly_and_a_constant_gives_nan():
    rng = np.random.default_rng(3)
    x = np.arange(20.0)
    y = x + rng.normal(0.0, 6.0, 20)
    rho, low, high = spearman_estimate(x, y)
    assert low < rho < high and 0.3 < rho < 1.0
    assert math.isclose(spearman_estimate(x, -x)[0], -1.0)
    assert all(math.isnan(v) for v in spearman_estimate(x, np.full(20, 2.0)))


def test_the_best_design_is_the_lowest_force_and_the_highest_success():
    rows = [
        {"feasible": True, "peak_force": 9.0, "success": 0.2},
        {"feasible": True, "peak_force": 3.0, "success": 0.5},
        {"feasible": True, "peak_force": 6.0, "success": 0.9},
        {"feasible": False, "peak_force": 1.0, "success": 1.0},  # an infeasible design is no optimum
    ]
    assert _best(rows, "peak_force", lower=True)["peak_force"] == 3.0
    assert _best(rows, "success", lower=False)["success"] == 0.9
    forces = {"a": {"peak_force": [1.0, 1.2, 0.9]}, "b": {"peak_force": [5.0, 5.5, 4.5]}}
    assert _best_spread(forces, "peak_force") == [("a", 1.0)]  # lower force wins every resample
    successes = {"a": {"success": [0.0, 0.0, 1.0]}, "b": {"success": [1.0, 1.0, 1.0]}}
    spread = dict(_best_spread(successes, "success"))
    assert spread["b"] > 0.9 and sum(spread.values()) <= 1.0  # higher success wins


def _rows(designs: dict[tuple[float, float], tuple[float, float]]) -> list[dict]:
    rows = []
    for (gamma, delta), (error, force) in designs.items():
        point = {"gamma_deg": gamma, "delta_deg": delta, "b_over_a": 1.0, "feasible": True}
        rows += [{**point, "part": "track", "rms_error_mm": error}, {**point, "part": "flush", "peak_force": force}]
    return rows


def test_the_search_report_gives_the_hypervolumes_of_a_known_front(tmp_path):
    study = load_study(REPO / "configs" / "design" / "tiny.yaml")
    grid, found = (
        _rows({(45.0, 60.0): (2.0, 8.0), (60.0, 60.0): (4.0, 4.0)}),
        _rows({(50.0, 20.0): (1.0, 9.0), (70.0, 30.0): (3.0, 3.0)}),
    )
    for folder, rows in ((tmp_path, grid), (tmp_path / "search", found)):
        for i, row in enumerate(rows):
            path = folder / "designs" / row["part"] / f"{i}.json"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps({"row": row, "episodes": {}}))
    text = report.write_search_report(study, tmp_path, "pps-design tiny --search").read_text()
    # reference (1.1 x 4, 1.1 x 9); grid: 2 x 1.9 + 0.4 x 5.9 = 6.16; search: 2 x 0.9 + 1.4 x 6.9 = 11.46
    assert "Hypervolume: search 11.46, grid 6.16 (2 designs), ratio 186.0%, on the reference point (4.4, 9.9)." in text
    assert "2 feasible designs of 3 trials" in text

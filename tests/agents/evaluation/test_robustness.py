"""pps-robust: the grid file's validation, the cells, resuming, and the two checks."""

from pathlib import Path

import pytest
import yaml
from pps_agents.evaluation import robustness
from pps_agents.evaluation.robustness import Cell, load_grid, passes, run_grid

GRID = {
    "env_id": "PPS-Insert-v0",
    "policies": ["stiff", "switch"],
    "reference": "switch",
    "episodes": 2,
    "seed": 3_999_000,
    "axes": {"clearance": {"key": "clearance", "levels": [3e-4]}},
}


def _write(tmp_path: Path, grid: dict) -> Path:
    path = tmp_path / "grid.yaml"
    path.write_text(yaml.safe_dump(grid))
    return path


def test_the_shipped_grid_loads_with_three_levels_per_axis():
    grid = load_grid(robustness.DEFAULT_GRID)
    assert len(grid.axes) >= 4 and all(len(a.levels) >= 3 for a in grid.axes)
    assert grid.reference in grid.policies and "pretrained" in grid.policies


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"axes": {}}, "axes"),
        ({"axes": {"clearance": {"key": "clearance", "levels": []}}}, "levels"),
        ({"axes": {"clearance": {"key": "a.b.c", "levels": [1]}}}, "key"),
        ({"reference": "compliant"}, "reference"),
        ({"policies": ["nonsense", "switch"]}, "nonsense"),
        ({"episodes": 0}, "episodes"),
        ({"axes": {"clearance": {"key": "clearance", "levels": [0.5]}}}, "clearance"),
        ({"axes": {"f": {"key": "randomisation.friction", "levels": [[0.9, 0.1]]}}}, "friction"),
    ],
)
def test_bad_grids_are_rejected_naming_what_is_wrong(tmp_path, change, message):
    with pytest.raises(ValueError, match=message):
        load_grid(_write(tmp_path, {**GRID, **change}))


def test_a_grid_runs_resumes_and_refuses_another_grid_in_its_folder(tmp_path, monkeypatch):
    grid = load_grid(_write(tmp_path, GRID))
    out = tmp_path / "out"
    cells = run_grid(grid, out, workers=1)
    assert [(c.axis, c.level, c.policy) for c in cells] == [
        ("defaults", "-", "stiff"),
        ("defaults", "-", "switch"),
        ("clearance", "0.0003", "stiff"),
        ("clearance", "0.0003", "switch"),
    ]
    assert all(c.episodes == 2 and c.successes == round(c.success * 2) for c in cells)
    assert all(c.success_low <= c.success <= c.success_high for c in cells)
    summary = (out / "summary.md").read_text()
    assert "| clearance | 0.0003 |" in summary and "- clearance: `clearance`" in summary
    assert "`stiff`: success >= 90% in" in summary

    def no_evaluation(*args, **kwargs):
        raise AssertionError("a finished cell was evaluated again")

    monkeypatch.setattr(robustness, "evaluate", no_evaluation)
    assert run_grid(grid, out, workers=1) == cells  # every cell is read back from cells.csv
    other = load_grid(_write(tmp_path, {**GRID, "episodes": 3}))
    with pytest.raises(ValueError, match="different grid"):
        run_grid(other, out, workers=1)


def test_the_checks_use_the_threshold_and_the_interval():
    ref = Cell("a", "1", "switch", 100, 95, 0.95, 0.89, 0.98, 10.0)
    close = Cell("a", "1", "p", 100, 91, 0.91, 0.84, 0.95, 8.0)  # upper bound 0.95 >= 0.95: within the interval
    worse = Cell("a", "1", "p", 100, 85, 0.85, 0.77, 0.91, 8.0)
    assert passes(close, ref, 0.9) == (True, True)
    assert passes(worse, ref, 0.9) == (False, False)


def test_a_perfect_cell_is_not_below_a_perfect_reference():
    from pps_agents.evaluation.robustness import _cells

    rows = [{"policy": p, "success": True, "peak_force": 5.0} for p in ("p", "switch") for _ in range(100)]
    cell, ref = _cells(rows, "a", "1", ("p", "switch"))
    assert cell.success_high == 1.0  # the Wilson formula alone gives 0.9999999999999999 here
    assert passes(cell, ref, 0.9) == (True, True)


def test_the_command_line_replaces_the_seed_block_and_refuses_a_bad_one(tmp_path, monkeypatch, capsys):
    seen = []

    def fake_run_grid(grid, out, workers, progress=True):
        seen.append(grid)
        (out / "summary.md").parent.mkdir(parents=True, exist_ok=True)
        (out / "summary.md").write_text("ok\n")

    monkeypatch.setattr(robustness, "run_grid", fake_run_grid)
    path = str(_write(tmp_path, GRID))
    assert robustness.main([path, "--seed", "3998000", "--out", str(tmp_path / "o"), "--no-progress"]) == 0
    assert seen[-1].seed == 3_998_000 and seen[-1].episodes == GRID["episodes"]
    assert robustness.main([path, "--seed", "-1", "--out", str(tmp_path / "o")]) == 2
    assert "--seed must be an integer in [0, 2^31 - 1e5), got -1" in capsys.readouterr().err
    assert len(seen) == 1

"""Robustness beyond the training distribution: policies evaluated on a grid of shifted conditions.

A grid file (``configs/robustness_insert.yaml``) names the task, the policies, the episodes and the
first seed (one held-out block, the same seeds in every cell), a reference policy, and the axes: each
axis one env kwarg (``clearance``) or section field (``randomisation.friction``) with at least one level.
One axis is shifted at a time, the others stay at the defaults; a first row evaluates the defaults.

Each cell is an ordinary :func:`pps_agents.evaluation.rollouts.evaluate` call. Cells are appended to
``cells.csv`` as they finish, and a rerun skips the cells already there, so a stopped grid resumes.
``summary.md`` holds the table and, per policy, the grid's two checks: success of at
least ``min_success`` in every cell, and never below the reference by more than the interval (the
policy's 95 % Wilson upper bound is at least the reference's success rate).

    pps-robust configs/robustness_insert.yaml --out out/robustness
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from dataclasses import astuple, dataclass, fields, replace
from pathlib import Path
from typing import Any

import yaml

from ..resources import package_path
from ..tasks import task
from .policies import resolve_policy
from .report import wilson_interval
from .rollouts import check_env_kwargs, evaluate

__all__ = ["Axis", "Cell", "RobustnessGrid", "cell_env_kwargs", "load_grid", "main", "passes", "run_grid"]

DEFAULT_GRID = package_path("configs", "robustness_insert.yaml")
DEFAULTS_ROW = ("defaults", "-")  # (axis, level) of the cell at the default conditions


@dataclass(frozen=True)
class Axis:
    """One shifted condition: ``key`` an env kwarg or ``section.field``, ``levels`` its values."""

    name: str
    key: str
    levels: tuple[Any, ...]
    note: str = ""


@dataclass(frozen=True)
class RobustnessGrid:
    """A validated grid file (see the module docstring)."""

    env_id: str
    policies: tuple[str, ...]
    reference: str
    episodes: int
    seed: int
    min_success: float
    axes: tuple[Axis, ...]


@dataclass(frozen=True)
class Cell:
    """One policy under one condition: success count and rate with its 95 % Wilson interval, mean peak
    contact force (N)."""

    axis: str
    level: str
    policy: str
    episodes: int
    successes: int
    success: float
    success_low: float
    success_high: float
    peak_force: float


CELL_COLUMNS = tuple(f.name for f in fields(Cell))


def cell_env_kwargs(key: str, level: Any) -> dict[str, Any]:
    """The env kwargs that set ``key`` (``name`` or ``section.field``) to ``level``."""
    section, _, field = key.partition(".")
    return {section: {field: level}} if field else {section: level}


def _axis(name: str, spec: Any) -> Axis:
    if not isinstance(spec, dict) or set(spec) - {"key", "levels", "note"} or "key" not in spec:
        raise ValueError(f"axes.{name} must be a mapping with 'key', 'levels' and an optional 'note', got {spec!r}")
    levels = spec.get("levels")
    if not isinstance(levels, list) or not levels:
        raise ValueError(f"axes.{name}.levels must be a non-empty list of values, got {levels!r}")
    key = spec["key"]
    if not isinstance(key, str) or not key or key.count(".") > 1:
        raise ValueError(f"axes.{name}.key must be an env kwarg or 'section.field', got {key!r}")
    return Axis(name, key, tuple(levels), str(spec.get("note", "")))


def _check_cells(grid: RobustnessGrid) -> None:
    """Build the env of every cell once, so that a bad level is reported before any episode runs."""
    for axis in grid.axes:
        for level in axis.levels:
            try:
                check_env_kwargs(cell_env_kwargs(axis.key, level), grid.env_id)
            except ValueError as exc:
                raise ValueError(f"axes.{axis.name}: level {level!r} of {axis.key}: {exc}") from None


def check_seed(seed: Any, name: str) -> int:
    """``seed``, the first of a held-out block of seeds; ``ValueError`` naming ``name`` unless an integer in
    [0, 2^31 - 1e5) (room for the block)."""
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**31 - 100_000:
        raise ValueError(f"{name} must be an integer in [0, 2^31 - 1e5), got {seed!r}")
    return seed


def load_grid(path: str | Path, check: bool = True) -> RobustnessGrid:
    """Read and validate a grid file; ``check`` also builds every cell's env once."""
    data = yaml.safe_load(Path(path).read_text())
    allowed = {"env_id", "policies", "reference", "episodes", "seed", "min_success", "axes"}
    if not isinstance(data, dict) or set(data) - allowed or not {"env_id", "axes"} <= set(data):
        raise ValueError(f"{path}: expected a mapping with keys from {sorted(allowed)} (env_id and axes required)")
    env_id = str(data["env_id"])
    task(env_id)  # a known task id
    policies = tuple(data.get("policies") or ())
    reference = str(data.get("reference", "switch"))
    if not policies or reference not in policies:
        raise ValueError(f"{path}: policies must be a non-empty list that holds the reference {reference!r}")
    episodes, seed, min_success = data.get("episodes", 100), data.get("seed"), data.get("min_success", 0.9)
    if isinstance(episodes, bool) or not isinstance(episodes, int) or not 1 <= episodes <= 100_000:
        raise ValueError(f"{path}: episodes must be an integer in [1, 100000], got {episodes!r}")
    seed = check_seed(seed, f"{path}: seed (the first of a held-out block)")
    if not isinstance(min_success, int | float) or not 0 <= min_success <= 1:
        raise ValueError(f"{path}: min_success must be a number in [0, 1], got {min_success!r}")
    if not isinstance(data["axes"], dict) or not data["axes"]:
        raise ValueError(f"{path}: axes must map axis names to {{key, levels}}")
    axes = tuple(_axis(name, a) for name, a in data["axes"].items())
    grid = RobustnessGrid(env_id, policies, reference, episodes, seed, float(min_success), axes)
    check_policies(grid)
    if check:
        _check_cells(grid)
    return grid


def check_policies(grid: RobustnessGrid) -> None:
    """Every policy is one of the task's scripted policies or a saved run (``find_run`` names the choices)."""
    scripted = task(grid.env_id).policies
    for p in grid.policies:
        resolve_policy(p, scripted)


def _guard_out(grid: RobustnessGrid, out: Path) -> None:
    """``out`` holds this grid's cells or none: a resumed grid must be the same grid."""
    saved = out / "grid.yaml"
    text = yaml.safe_dump(
        {**{k: v for k, v in grid.__dict__.items() if k != "axes"}, "policies": list(grid.policies),
         "axes": {a.name: {"key": a.key, "levels": list(a.levels)} for a in grid.axes}},
        sort_keys=False,
    )  # fmt: skip
    if saved.exists() and saved.read_text() != text:
        raise ValueError(f"{out} holds the cells of a different grid ({saved}); choose another --out")
    saved.write_text(text)


def _cells(rows: list[dict[str, Any]], axis: str, level: str, policies: tuple[str, ...]) -> list[Cell]:
    out = []
    for policy in policies:
        sel = [r for r in rows if r["policy"] == policy]
        wins = sum(bool(r["success"]) for r in sel)
        low, high = wilson_interval(wins, len(sel))
        force = sum(float(r["peak_force"]) for r in sel) / len(sel)
        out.append(Cell(axis, level, policy, len(sel), wins, wins / len(sel), low, high, force))
    return out


def _read_cells(path: Path) -> list[Cell]:
    if not path.exists():
        return []
    with open(path) as fh:
        return [
            Cell(r["axis"], r["level"], r["policy"], int(r["episodes"]), int(r["successes"]), float(r["success"]),
                 float(r["success_low"]), float(r["success_high"]), float(r["peak_force"]))
            for r in csv.DictReader(fh)
        ]  # fmt: skip


def _append(path: Path, cells: list[Cell]) -> None:
    new = not path.exists()
    with open(path, "a", newline="") as fh:
        writer = csv.writer(fh)
        if new:
            writer.writerow(CELL_COLUMNS)
        for c in cells:
            writer.writerow(astuple(c))


def grid_conditions(grid: RobustnessGrid) -> list[tuple[str, str, dict[str, Any]]]:
    """(axis, level label, env kwargs) of every cell, the defaults first."""
    out: list[tuple[str, str, dict[str, Any]]] = [(*DEFAULTS_ROW, {})]
    for axis in grid.axes:
        out += [(axis.name, json.dumps(level), cell_env_kwargs(axis.key, level))
                for level in axis.levels]  # fmt: skip
    return out


def run_grid(grid: RobustnessGrid, out: Path, workers: int = 2, progress: bool = False) -> list[Cell]:
    """Evaluate every cell not yet in ``out/cells.csv``; return all cells and write ``summary.md``."""
    out.mkdir(parents=True, exist_ok=True)
    _guard_out(grid, out)
    path = out / "cells.csv"
    done = {(c.axis, c.level) for c in _read_cells(path)}
    scripted = task(grid.env_id).policies
    policies = [resolve_policy(spec, scripted) for spec in grid.policies]  # looked up once for every cell
    for axis, level, env_kwargs in grid_conditions(grid):
        if (axis, level) in done:
            continue
        if progress:
            print(f"{axis} = {level}", file=sys.stderr, flush=True)
        rows = evaluate(grid.env_id, list(policies), grid.episodes, grid.seed, workers, env_kwargs, 0, progress)
        _append(path, _cells(rows, axis, level, grid.policies))
    cells = _read_cells(path)
    (out / "summary.md").write_text(report(grid, cells))
    return cells


def passes(cell: Cell, reference: Cell, min_success: float) -> tuple[bool, bool]:
    """(success >= min_success, not below the reference by more than the interval: the cell's Wilson
    upper bound is at least the reference's success rate)."""
    return cell.success >= min_success, cell.success_high >= reference.success


def report(grid: RobustnessGrid, cells: list[Cell]) -> str:
    """The grid as a markdown table (success with its interval and mean peak force per policy) and, per
    policy other than the reference, the cells that fail either check."""
    by = {(c.axis, c.level, c.policy): c for c in cells}
    conds = [(a, lv) for a, lv, _ in grid_conditions(grid) if (a, lv, grid.reference) in by]
    lines = [
        f"# Robustness of {', '.join(grid.policies)} on {grid.env_id}",
        "",
        f"{grid.episodes} episodes per cell, seeds {grid.seed}-{grid.seed + grid.episodes - 1} in every cell; "
        "one axis shifted at a time. Success (95 % Wilson interval) / mean peak contact force (N).",
        "",
        *[f"- {a.name}: `{a.key}`{'; ' + a.note if a.note else ''}" for a in grid.axes],
        "",
        "| axis | level | " + " | ".join(grid.policies) + " |",
        "|---|---|" + "---|" * len(grid.policies),
    ]
    for a, lv in conds:
        row = [f"{by[a, lv, p].success:.1%} ({by[a, lv, p].success_low:.1%}-{by[a, lv, p].success_high:.1%}) / "
               f"{by[a, lv, p].peak_force:.1f}" for p in grid.policies]  # fmt: skip
        lines.append(f"| {a} | {lv} | " + " | ".join(row) + " |")
    lines.append("")
    for p in grid.policies:
        if p == grid.reference:
            continue
        checks = {(a, lv): passes(by[a, lv, p], by[a, lv, grid.reference], grid.min_success) for a, lv in conds}
        low = [f"{a}={lv}" for (a, lv), ok in checks.items() if not ok[0]]
        below = [f"{a}={lv}" for (a, lv), ok in checks.items() if not ok[1]]
        lines.append(
            f"- `{p}`: success >= {grid.min_success:.0%} in {len(conds) - len(low)} of {len(conds)} cells"
            + (f" (not in {', '.join(low)})" if low else "")
            + f"; not below `{grid.reference}` by more than the interval in {len(conds) - len(below)} of {len(conds)}"
            + (f" (below in {', '.join(below)})" if below else "")
        )
    return "\n".join(lines) + "\n"


def _parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="pps-robust", description="evaluate policies on a grid of shifted conditions")
    parser.add_argument("grid", nargs="?", default=str(DEFAULT_GRID), help="grid file (default: the Insert grid)")
    parser.add_argument("--out", type=Path, default=Path("out/robustness"))
    parser.add_argument("--policies", nargs="+", help="replace the grid's policies (the reference is kept)")
    parser.add_argument("--episodes", type=int, help="replace the grid's episodes per cell")
    parser.add_argument("--seed", type=int, help="replace the grid's first seed (a fresh block of held-out seeds)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--no-progress", action="store_true")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-robust``."""
    args = _parse(argv)
    try:
        grid = load_grid(args.grid)
        if args.policies:
            extra = tuple(p for p in args.policies if p != grid.reference)
            grid = replace(grid, policies=(*extra, grid.reference))
        if args.episodes is not None:
            if args.episodes < 1:
                raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
            grid = replace(grid, episodes=args.episodes)
        if args.seed is not None:
            grid = replace(grid, seed=check_seed(args.seed, "--seed"))
        check_policies(grid)
        run_grid(grid, args.out, args.workers, progress=not args.no_progress)
    except ValueError as exc:
        print(f"pps-robust: error: {exc}", file=sys.stderr)
        return 2
    print((args.out / "summary.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""A design study file, parsed once into a frozen :class:`DesignStudy` whose errors name the key and the range.

A study evaluates designs of the 3-PPS through tasks (scripted policies on seeded episodes) and the analytic
core. Its ``parts`` each name a task, the scripted policy that runs it, how the shape is used and the designs
(a grid); an optional ``search`` runs a budgeted multi-objective search over one part's continuous variables.

Design variables (angles in degrees in the file, radians inside):

- ``gamma_deg``: the base tilt gamma, (0, 90];
- ``delta_deg``: the shape delta at which a ``shape: fixed`` part runs its task (the env's ``fixed_shape``);
- ``positioning_deg`` and ``contact_deg``: the shapes a ``shape: switch`` part positions and inserts in;
- ``b_over_a``: the base side over the moving platform's, the core's b/a (:class:`~pps_gym.core.Design`); the
  base side is the study's ``a``, held fixed, and the platform's side is ``a / b_over_a``.

``tool: task`` keeps the task's own tool; ``tool: rcc`` puts the tool tip at the design's remote centre of
compliance (:func:`~pps_agents.design.evaluate.tool_length`), and a design whose centre lies outside the env's
``TOOL_LENGTH_RANGE`` is recorded as infeasible, not left out.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pps_gym import task_ids
from pps_gym.envs.robot import SHAPE_RANGE

from ..tasks import task

__all__ = ["ANGLES", "VARIABLES", "DesignPoint", "DesignStudy", "SearchSpec", "TaskPart", "load_study"]

#: the design variables and their allowed ranges (degrees for the angles)
VARIABLES: dict[str, tuple[float, float]] = {
    "gamma_deg": (1.0, 90.0),
    "delta_deg": (math.degrees(SHAPE_RANGE[0]), math.degrees(SHAPE_RANGE[1])),
    "positioning_deg": (math.degrees(SHAPE_RANGE[0]), math.degrees(SHAPE_RANGE[1])),
    "contact_deg": (math.degrees(SHAPE_RANGE[0]), math.degrees(SHAPE_RANGE[1])),
    "b_over_a": (0.5, 1.5),
}
#: the design variables that are angles, in degrees (converted to radians for the core)
ANGLES = ("gamma_deg", "delta_deg", "positioning_deg", "contact_deg")
#: the variables each way of using the shape needs
SHAPE_VARIABLES = {
    "fixed": ("gamma_deg", "delta_deg", "b_over_a"),
    "switch": ("gamma_deg", "positioning_deg", "contact_deg", "b_over_a"),
}
TOOLS = ("task", "rcc")
DIRECTIONS = ("maximize", "minimize")
SAMPLERS = ("nsga2", "tpe")


@dataclass(frozen=True)
class DesignPoint:
    """One design of a part: the variables' values (degrees for the angles, as in the file)."""

    values: tuple[tuple[str, float], ...]

    def __getitem__(self, name: str) -> float:
        return dict(self.values)[name]

    def as_dict(self) -> dict[str, float]:
        return dict(self.values)

    @property
    def key(self) -> str:
        """A name for the point's files: ``gamma_deg=60,delta_deg=30,...``."""
        return ",".join(f"{k}={v:g}" for k, v in self.values)


@dataclass(frozen=True)
class TaskPart:
    """A task of the study: ``env_id`` run by its scripted ``policy``, the shape used ``fixed`` (the design's
    delta held) or ``switch`` (positioning and contact shapes), the tool (``task`` or ``rcc``) and the grid."""

    name: str
    env_id: str
    policy: str
    shape: str
    tool: str
    grid: tuple[tuple[str, tuple[float, ...]], ...]

    def points(self) -> list[DesignPoint]:
        """Every design of the grid, in the grid's order."""
        names = [k for k, _ in self.grid]
        return [
            DesignPoint(tuple(zip(names, combo, strict=True)))
            for combo in itertools.product(*(v for _, v in self.grid))
        ]


@dataclass(frozen=True)
class SearchSpec:
    """A budgeted multi-objective search: each trial is one design, evaluated on every part of ``parts`` (fixed
    shape parts, so that a design is one (gamma, delta, b/a)); ``variables`` are searched in their ranges
    (degrees for the angles), ``fixed`` hold; ``objectives`` are ``part.column`` of the design rows with their
    directions. Optuna's ``sampler`` runs through Ray Tune's ``OptunaSearch`` for ``trials`` designs."""

    parts: tuple[str, ...]
    variables: tuple[tuple[str, tuple[float, float]], ...]
    fixed: tuple[tuple[str, float], ...]
    objectives: tuple[tuple[str, str], ...]
    trials: int
    sampler: str = "nsga2"
    seed: int = 0


@dataclass(frozen=True)
class DesignStudy:
    """A validated study file (see the module docstring)."""

    parts: tuple[TaskPart, ...]
    episodes: int
    seed: int
    a: float = 0.125
    characteristic_length: float = 0.125
    cpus_per_trial: int = 1
    max_failures: int = 2
    search: SearchSpec | None = None
    #: a design counts for a task's optimum, its trade-off and the search only if its success rate is at least this
    success_floor: float = 0.9
    source: str = field(default="", compare=False)

    def part(self, name: str) -> TaskPart:
        for p in self.parts:
            if p.name == name:
                return p
        raise ValueError(f"part must be one of {[p.name for p in self.parts]}, got {name!r}")

    @property
    def n_designs(self) -> int:
        return sum(len(p.points()) for p in self.parts)


def _number(name: str, value: Any, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not low <= value <= high:
        raise ValueError(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")
    return float(value)


def _integer(name: str, value: Any, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    return value


def _keys(
    name: str, data: Any, required: set[str], optional: frozenset[str] | set[str] = frozenset()
) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ValueError(f"{name} must be a mapping, got {data!r}")
    missing, unknown = sorted(required - set(data)), sorted(set(data) - required - set(optional))
    if missing or unknown:
        raise ValueError(
            f"{name}: missing keys {missing}, unknown keys {unknown}; allowed: {sorted(required | set(optional))}"
        )
    return data


def _grid(name: str, data: Any, shape: str) -> tuple[tuple[str, tuple[float, ...]], ...]:
    wanted = SHAPE_VARIABLES[shape]
    grid = _keys(f"{name}.grid", data, set(wanted))
    out = []
    for var in wanted:
        values = grid[var]
        if not isinstance(values, list) or not values or len(set(values)) != len(values):
            raise ValueError(f"{name}.grid.{var} must be a non-empty list of distinct numbers, got {values!r}")
        out.append((var, tuple(_number(f"{name}.grid.{var}[]", v, *VARIABLES[var]) for v in values)))
    return tuple(out)


def _part(i: int, data: Any) -> TaskPart:
    name = f"parts[{i}]"
    part = _keys(name, data, {"name", "env_id", "policy", "shape", "tool", "grid"})
    if part["env_id"] not in task_ids():
        raise ValueError(f"{name}.env_id must be one of {sorted(task_ids())}, got {part['env_id']!r}")
    policies = task(part["env_id"]).policies
    if part["policy"] not in policies:
        raise ValueError(f"{name}.policy must be one of {list(policies)} ({part['env_id']}), got {part['policy']!r}")
    if part["shape"] not in SHAPE_VARIABLES:
        raise ValueError(f"{name}.shape must be one of {list(SHAPE_VARIABLES)}, got {part['shape']!r}")
    if part["shape"] == "switch" and part["env_id"] != "PPS-Insert-v0":
        raise ValueError(f"{name}.shape switch needs a policy with positioning and contact shapes (PPS-Insert-v0)")
    if part["tool"] not in TOOLS:
        raise ValueError(f"{name}.tool must be one of {list(TOOLS)}, got {part['tool']!r}")
    return TaskPart(
        str(part["name"]),
        part["env_id"],
        part["policy"],
        part["shape"],
        part["tool"],
        _grid(name, part["grid"], part["shape"]),
    )


def _search(data: Any, parts: tuple[TaskPart, ...]) -> SearchSpec:
    s = _keys("search", data, {"parts", "variables", "fixed", "objectives", "trials"}, {"sampler", "seed"})
    by_name = {p.name: p for p in parts}
    names = s["parts"]
    if not isinstance(names, list) or not names or any(n not in by_name or by_name[n].shape != "fixed" for n in names):
        fixed_parts = [p.name for p in parts if p.shape == "fixed"]
        raise ValueError(f"search.parts must be a non-empty list of the fixed-shape parts {fixed_parts}, got {names!r}")
    wanted = set(SHAPE_VARIABLES["fixed"])
    variables, fixed = s["variables"], s["fixed"] or {}
    if not isinstance(variables, dict) or not isinstance(fixed, dict) or set(variables) | set(fixed) != wanted:
        raise ValueError(f"search.variables and search.fixed must split the variables {sorted(wanted)} between them")
    if set(variables) & set(fixed):
        raise ValueError(f"search.variables and search.fixed share {sorted(set(variables) & set(fixed))}")
    ranges = []
    for var, rng in variables.items():
        if not isinstance(rng, list) or len(rng) != 2:
            raise ValueError(f"search.variables.{var} must be [low, high], got {rng!r}")
        low, high = (_number(f"search.variables.{var}", v, *VARIABLES[var]) for v in rng)
        if not low < high:
            raise ValueError(f"search.variables.{var} must have low < high, got {rng!r}")
        ranges.append((var, (low, high)))
    objectives = s["objectives"]
    if not isinstance(objectives, dict) or len(objectives) < 2 or any(d not in DIRECTIONS for d in objectives.values()):
        raise ValueError(
            f"search.objectives must map two or more columns PART.COLUMN to one of {list(DIRECTIONS)}, "
            f"got {objectives!r}"
        )
    for key in objectives:
        if not isinstance(key, str) or key.partition(".")[0] not in names or not key.partition(".")[2]:
            raise ValueError(f"search.objectives: {key!r} must be PART.COLUMN with PART one of {names}")
    sampler = s.get("sampler", "nsga2")
    if sampler not in SAMPLERS:
        raise ValueError(f"search.sampler must be one of {list(SAMPLERS)}, got {sampler!r}")
    return SearchSpec(
        tuple(names),
        tuple(ranges),
        tuple((k, _number(f"search.fixed.{k}", v, *VARIABLES[k])) for k, v in fixed.items()),
        tuple(objectives.items()),
        _integer("search.trials", s["trials"], 2, 10_000),
        sampler,
        _integer("search.seed", s.get("seed", 0), 0, 2**31 - 1),
    )


def load_study(path: str | Path) -> DesignStudy:
    """Read and validate a study file; errors name the file, the key and what is allowed."""
    try:
        data = _keys(
            "the study",
            yaml.safe_load(Path(path).read_text()),
            {"parts", "episodes", "seed"},
            {"a", "characteristic_length", "cpus_per_trial", "max_failures", "search", "success_floor"},
        )
        if not isinstance(data["parts"], list) or not data["parts"]:
            raise ValueError("parts must be a non-empty list of task parts")
        parts = tuple(_part(i, p) for i, p in enumerate(data["parts"]))
        if len({p.name for p in parts}) != len(parts):
            raise ValueError("parts must have distinct names")
        return DesignStudy(
            parts=parts,
            episodes=_integer("episodes", data["episodes"], 1, 100_000),
            seed=_integer("seed", data["seed"], 0, 2**31 - 1 - 100_000),
            a=_number("a", data.get("a", 0.125), 0.01, 1.0),
            characteristic_length=_number(
                "characteristic_length", data.get("characteristic_length", 0.125), 1e-4, 10.0
            ),
            cpus_per_trial=_integer("cpus_per_trial", data.get("cpus_per_trial", 1), 1, 64),
            max_failures=_integer("max_failures", data.get("max_failures", 2), 0, 100),
            search=None if data.get("search") is None else _search(data["search"], parts),
            success_floor=_number("success_floor", data.get("success_floor", 0.9), 0.0, 1.0),
            source=str(path),
        )
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None

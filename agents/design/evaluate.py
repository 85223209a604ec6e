"""One design of a study part, evaluated: the core's indices and the tool point's compliance, and the part's
scripted policy on the study's seeded episodes (the same episodes for every design of every part)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import gymnasium as gym
import numpy as np

from pps_gym.core import (
    Design,
    InfeasiblePoseError,
    cartesian_compliance,
    complete_pose,
    compliance_centre,
    global_indices,
)
from pps_gym.envs import env_class
from pps_gym.envs.pps_env import TOOL_LENGTH_RANGE
from pps_gym.sim import SimConfig

from ..evaluation.report import wilson_interval
from ..evaluation.rollouts import run_episode
from ..scripted.insert import InsertScriptedPolicy
from ..tasks import task
from .study import DesignPoint, DesignStudy, TaskPart

__all__ = ["HOME_Z", "RCC_SHAPE_DEG", "DesignResult", "design_of", "evaluate_design", "tool_length"]

#: m: the envs' home height of the MP centre, where the indices' workspace and the tool are taken
HOME_Z = 0.3
#: the shape at which the remote centre of compliance is located: near the singular shape, where the MP turns
#: about it (the centre's limit as delta -> 0 is G; at the default design 93.3 mm here, sqrt(3)/4 a tan(gamma) =
#: 93.75 mm in the limit, the default tool 94 mm)
RCC_SHAPE_DEG = 1.0
#: what each task's results are called in a design row: the episode row's column (pps-eval's episodes.csv,
#: already in mm and deg for a task without a contact report), its name here, its scale
METRICS: dict[str, tuple[tuple[str, str, float], ...]] = {
    "PPS-Track-v0": (("rms_tracking_error", "rms_error_mm", 1.0), ("max_tracking_error", "max_error_mm", 1.0)),
    "PPS-Flush-v0": (
        ("peak_contact_force", "peak_force", 1.0),
        ("rms_force_error", "rms_force_error", 1.0),
        ("alignment_error", "alignment_error_deg", 1.0),
    ),
    "PPS-Insert-v0": (
        ("positioning_error", "positioning_error_mm", 1e3),
        ("peak_force", "peak_force", 1.0),
        ("rms_contact_force", "rms_contact_force", 1.0),
    ),
}
COMPLIANCE_TERMS = ("x", "y", "z", "rx", "ry", "rz")
NORMS: tuple[Literal["2", "fro"], ...] = ("2", "fro")  # the indices' matrix norms (the paper's is the 2-norm)
RESAMPLES = 2000


@dataclass(frozen=True)
class DesignResult:
    """A design's row (flat: the point, feasibility, indices, compliance and the task's results with 95 %
    intervals) and its per-episode values of each result (for the study's bootstrap of the argmax)."""

    row: dict[str, Any]
    episodes: dict[str, list[float]]


def design_of(study: DesignStudy, part: TaskPart, point: DesignPoint) -> Design:
    """The design a point names: the base side (the core's ``b``) is the study's ``a``, and the moving platform's
    side (the core's ``a``) is the base's over ``b_over_a``, so that the core's b/a is the point's; its shape and
    tilt. The base is held fixed and the platform scaled: the platform's size enters the Jacobian, the base's does
    not."""
    delta = point["delta_deg"] if part.shape == "fixed" else point["positioning_deg"]
    base = study.a
    return Design(base / point["b_over_a"], base, math.radians(delta), math.radians(point["gamma_deg"]))


def tool_length(design: Design, physics: SimConfig) -> float:
    """The remote centre of compliance of ``design`` (m below the MP centre) at ``RCC_SHAPE_DEG``, with the
    simulator's springs: where a ``tool: rcc`` part puts the tool tip."""
    near = design.with_shape(delta=math.radians(RCC_SHAPE_DEG))
    pose = complete_pose(near, HOME_Z, 0.0, 0.0)
    return compliance_centre(near, pose, physics.k_actuator, physics.k_constraint)


def _indices(design: Design, characteristic_length: float, prefix: str) -> dict[str, float]:
    out = {}
    for norm in NORMS:
        g = global_indices(design, norm=norm, characteristic_length=characteristic_length)
        out.update({f"{prefix}gci_{norm}": g.gci, f"{prefix}gpi_{norm}": g.gpi, f"{prefix}gsi_{norm}": g.gsi})
    return out


def _compliance(design: Design, length: float, physics: SimConfig, prefix: str) -> dict[str, float]:
    pose = complete_pose(design, HOME_Z, 0.0, 0.0)
    tip = pose[:3] - np.array([0.0, 0.0, length])
    c = cartesian_compliance(design, pose, physics.k_actuator, physics.k_constraint, tip)
    return {f"{prefix}c_{name}": float(c[i, i]) for i, name in enumerate(COMPLIANCE_TERMS)}


def _interval(values: np.ndarray, rng: np.random.Generator) -> tuple[float, float]:
    if len(values) < 2 or np.ptp(values) == 0:
        return float(values.mean()), float(values.mean())
    means = values[rng.integers(0, len(values), (RESAMPLES, len(values)))].mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(low), float(high)


def _results(
    study: DesignStudy, part: TaskPart, env: Any, policy: Any
) -> tuple[dict[str, Any], dict[str, list[float]]]:
    rows = [run_episode(env, policy, part.policy, study.seed + i, part.env_id) for i in range(study.episodes)]
    k = sum(r["success"] for r in rows)
    low, high = wilson_interval(k, len(rows))
    out: dict[str, Any] = {"success": k / len(rows), "success_low": low, "success_high": high}
    out["physics_faults"] = sum(r.get("outcome") == "physics" or r.get("physics_ok") is False for r in rows)
    episodes = {"success": [float(r["success"]) for r in rows]}
    rng = np.random.default_rng(study.seed)
    for column, name, scale in METRICS[part.env_id]:
        values = np.array([float(r[column]) * scale for r in rows])
        out[name] = float(values.mean())
        out[f"{name}_low"], out[f"{name}_high"] = _interval(values, rng)
        episodes[name] = values.tolist()
    return out, episodes


def _env_and_policy(
    study: DesignStudy, part: TaskPart, point: DesignPoint, design: Design, length: float | None
) -> tuple[Any, Any]:
    kwargs: dict[str, Any] = {"design": design}
    if length is not None:
        kwargs["tool_length"] = length
    if part.shape == "fixed":
        kwargs["fixed_shape"] = math.radians(point["delta_deg"])
    env = gym.make(part.env_id, **kwargs)
    if part.shape == "switch":
        shapes = (math.radians(point["positioning_deg"]), math.radians(point["contact_deg"]))
        return env, InsertScriptedPolicy(part.policy, env, shapes=shapes)
    return env, task(part.env_id).scripted_policy(part.policy, env)


def _infeasible(row: dict[str, Any], reason: str) -> DesignResult:
    return DesignResult({**row, "feasible": False, "reason": reason}, {})


def evaluate_design(study: DesignStudy, part: TaskPart, point: DesignPoint) -> DesignResult:
    """Evaluate one design of ``part``: infeasible designs (the tool's centre out of reach, no pose at home)
    come back with ``feasible`` False and the reason."""
    row: dict[str, Any] = {"part": part.name, "env_id": part.env_id, "policy": part.policy, **point.as_dict()}
    physics = SimConfig()
    try:
        design = design_of(study, part, point)
        length = tool_length(design, physics) if part.tool == "rcc" else None
    except (InfeasiblePoseError, ValueError) as exc:
        return _infeasible(row, f"no remote centre of compliance: {exc}")
    spec = env_class(part.env_id).task_class.tool
    tool = length if length is not None else spec.length
    row["tool_length_mm"] = tool * 1e3
    if not TOOL_LENGTH_RANGE[0] <= tool <= TOOL_LENGTH_RANGE[1]:
        low, high = (x * 1e3 for x in TOOL_LENGTH_RANGE)
        return _infeasible(
            row,
            f"the remote centre of compliance is {tool * 1e3:.0f} mm below the MP centre, outside the "
            f"{low:g}-{high:g} mm a tool reaches",
        )
    if tool <= spec.width:  # a tool is longer than it is wide (ToolSpec)
        return _infeasible(
            row,
            f"the remote centre of compliance is {tool * 1e3:.0f} mm below the MP centre, within the task's "
            f"{spec.width * 1e3:g} mm tool width",
        )
    try:
        shapes = (
            [("", design)]
            if part.shape == "fixed"
            else [("pos_", design), ("contact_", design.with_shape(delta=math.radians(point["contact_deg"])))]
        )
        for prefix, d in shapes:
            row.update(_indices(d, study.characteristic_length, prefix))
            row.update(_compliance(d, tool, physics, prefix))
        env, policy = _env_and_policy(study, part, point, design, length)
    except (InfeasiblePoseError, ValueError) as exc:
        return _infeasible(row, f"infeasible at home: {exc}")
    try:
        results, episodes = _results(study, part, env, policy)
    finally:
        env.close()
    return DesignResult({**row, "feasible": True, "reason": "", **results}, episodes)

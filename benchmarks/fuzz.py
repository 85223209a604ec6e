"""A long fuzz of PPS-Insert-v0: adversarial actions, resets and scenarios, checked on every step.

``python -m benchmarks.fuzz --physics-steps 1000000`` (``make fuzz``) runs episodes in both control
modes with bang-bang, out-of-range, huge, random and constant actions, malformed actions (NaN, inf,
wrong shape: they must raise ``ValueError`` and change nothing), seeded and explicit (edge-of-range)
scenarios, and resets at random moments. After every step it checks:

- no unexpected exception; the observation finite and inside ``observation_space``; the reward finite;
- a step whose guard reports a fault (``physics_ok`` False) ends the episode;
- a check of the physics from the outside finds no fault that the guard left unflagged: in free space
  (the tip 2 mm above the hole top, no contact), the estimated peg tip (forward kinematics of the
  measured inputs) within 10 mm of the simulated one (the guard's own limit is 5 mm: this checks that
  it holds); the tip not through the fixture's walls or floor; the MP slower than 1 m/s; all finite;
- memory stays flat (resident set size after a warm-up against the end).

Prints a report and exits non-zero if any check failed.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import re
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pps_gym.envs.thresholds import CONTACT_FORCE, FREE_SPACE_HEIGHT
from pps_gym.sim import HoleSpec

__all__ = ["FuzzReport", "fuzz", "main"]

TIP_MISMATCH = 0.01  # m: in free space, the forward kinematics of the measured inputs against the simulated tip
WALL_MARGIN = 0.001  # m: how far the tip may pass a wall or the floor before it counts as through it
MAX_MP_SPEED = 1.0  # m/s: far above anything the 0.02 m/s actuators can drive
STRATEGIES = ("bang_bang", "out_of_range", "huge", "uniform", "constant_extreme", "zero")
MALFORMED = (np.array([np.nan, 0, 0, 0]), np.array([np.inf, 0, 0, 0]), np.zeros(3), np.zeros((2, 4)))


@dataclass
class FuzzReport:
    """What one fuzz run did and found (lists hold descriptions of failed checks)."""

    physics_steps: int = 0
    env_steps: int = 0
    episodes: int = 0
    resets: Counter = field(default_factory=Counter)
    strategies: Counter = field(default_factory=Counter)
    malformed_rejected: int = 0
    faults_flagged: Counter = field(default_factory=Counter)
    failures: list[str] = field(default_factory=list)
    rss_start_mb: float = 0.0  # after the warm-up (the first 5 % of the steps)
    rss_end_mb: float = 0.0  # the largest sample after the warm-up (one per episode)
    seconds: float = 0.0

    def merge(self, other: FuzzReport) -> None:
        for name in ("physics_steps", "env_steps", "episodes", "malformed_rejected"):
            setattr(self, name, getattr(self, name) + getattr(other, name))
        for name in ("resets", "strategies", "faults_flagged"):
            getattr(self, name).update(getattr(other, name))
        self.failures += other.failures
        self.rss_start_mb = max(self.rss_start_mb, other.rss_start_mb)
        self.rss_end_mb = max(self.rss_end_mb, other.rss_end_mb)
        self.seconds = max(self.seconds, other.seconds)

    @property
    def memory_growth_mb(self) -> float:
        return self.rss_end_mb - self.rss_start_mb


def rss_mb() -> float:
    """Resident set size of this process, MB (Linux /proc)."""
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def _edge_scenario(rng: np.random.Generator, env: Any) -> dict[str, Any]:
    """An explicit scenario at or beyond the randomisation's edges (still valid for ``InsertScenario``)."""
    r = env.unwrapped.randomisation
    side = rng.choice([-1.0, 1.0], size=2)
    return {
        "hole_offset": [float(side[0] * r.hole_offset_x * rng.uniform(1.0, 2.0)), float(side[1] * r.hole_offset_y)],
        "start_height": float(rng.choice([0.0, r.start_height[1], 0.05])),
        "hole_tilt": [float(side[0] * r.hole_tilt / 5), float(side[1] * r.hole_tilt * rng.uniform(1.0, 2.0))],
        "friction": float(rng.choice([0.0, 1.0, 2.0])),
        "position_error": list(rng.normal(0.0, 0.003, 3)),
        "angle_error": list(rng.normal(0.0, 0.02, 2)),
    }


def _action(strategy: str, rng: np.random.Generator, step: int, state: dict[str, Any]) -> np.ndarray:
    if strategy == "bang_bang":
        if step % state.setdefault("period", int(rng.integers(1, 10))) == 0:
            state["sign"] = rng.choice([-1.0, 1.0], size=4)
        return state["sign"]
    if strategy == "out_of_range":
        return rng.uniform(-1e3, 1e3, 4)
    if strategy == "huge":
        return rng.choice([-1.0, 1.0], size=4) * 10.0 ** rng.uniform(10, 300, 4)
    if strategy == "uniform":
        return rng.uniform(-1.0, 1.0, 4)
    if strategy == "constant_extreme":
        return state.setdefault("constant", rng.choice([-1.0, 1.0], size=4))
    return np.zeros(4)


def independent_fault(env: Any, previous_position: np.ndarray | None) -> str:
    """A fault the simulation shows by measures other than the guard's own, or '' (see the module doc).
    ``previous_position`` is the MP centre (m) after the last step, for its speed."""
    unwrapped = env.unwrapped
    sim = unwrapped.robot.sim
    pose = sim.platform_pose()
    if not np.all(np.isfinite(pose)):
        return "non-finite MP pose"
    tip, _ = sim.tool_tip()
    lateral, depth = unwrapped.task.hole_state(tip)
    # compared at the tip: the compliant shapes swing the MP about the remote centre of compliance there
    # (free-space MP rotations of 0.1-0.2 rad at delta = 2 deg), which the measured inputs cannot show.
    # In free space only: in or near the hole at delta = 2 deg a 6-10 N contact moved the tip 4-10 mm
    # from the rigid estimate (nonlinearly: the linear compliance predicted 4-8 mm), and the peg stays
    # deflected between contacts
    free = depth < -FREE_SPACE_HEIGHT and float(np.linalg.norm(sim.contact_wrench(unwrapped.task.hole))) < CONTACT_FORCE
    if free:
        mismatch = float(np.linalg.norm(unwrapped.robot.tracker.tool_point() - tip))
        if mismatch > TIP_MISMATCH:
            return f"peg tip {mismatch * 1e3:.1f} mm from the forward kinematics of its measured inputs in free space"
    if previous_position is not None:
        speed = float(np.linalg.norm(pose[:3] - previous_position)) / unwrapped.dt
        if speed > MAX_MP_SPEED:
            return f"MP speed {speed:.2f} m/s"
    spec = HoleSpec(clearance=unwrapped.task.hole_clearance)  # the episode's hole, as the task built it
    if depth > spec.depth + WALL_MARGIN:
        return f"peg tip {depth * 1e3:.1f} mm below the hole top: through the floor"
    bore = (unwrapped.robot.tool.width + spec.clearance) / 2 * np.sqrt(2.0)  # half-diagonal of the bore
    if depth > WALL_MARGIN and bore + WALL_MARGIN < lateral < spec.outer / 2:
        return f"peg tip {lateral * 1e3:.1f} mm off the axis at {depth * 1e3:.1f} mm depth: inside a wall"
    return ""


def _check_step(
    env: Any, obs: np.ndarray, reward: float, terminated: bool, info: dict[str, Any], where: str
) -> list[str]:
    """The per-step checks of the module doc that need no simulator access."""
    failures = []
    if not np.all(np.isfinite(obs)) or not env.observation_space.contains(obs):
        failures.append(f"{where}: observation outside its space or not finite")
    if not np.isfinite(reward):
        failures.append(f"{where}: reward {reward!r} not finite")
    if not info["physics_ok"] and not terminated:
        failures.append(f"{where}: guard fault {info['physics_reason']!r} did not end the episode")
    return failures


def _malformed_step(env: Any, rng: np.random.Generator, report: FuzzReport, where: str) -> None:
    """A malformed action must raise ValueError and leave the episode where it was."""
    before = env.unwrapped.robot.sim.platform_pose()
    try:
        env.step(MALFORMED[int(rng.integers(len(MALFORMED)))])
        report.failures.append(f"{where}: a malformed action was accepted")
    except ValueError:
        report.malformed_rejected += 1
    if not np.array_equal(before, env.unwrapped.robot.sim.platform_pose()):
        report.failures.append(f"{where}: a rejected action moved the robot")


def _reset(env: Any, rng: np.random.Generator, report: FuzzReport) -> np.ndarray:
    if rng.random() < 0.3:
        report.resets["explicit scenario"] += 1
        obs, _ = env.reset(seed=int(rng.integers(2**31)), options={"scenario": _edge_scenario(rng, env)})
    else:
        report.resets["seeded"] += 1
        obs, _ = env.reset(seed=int(rng.integers(2**31)))
    return obs


def _episode(env: Any, rng: np.random.Generator, report: FuzzReport, mode: str) -> None:
    """One fuzzed episode: a strategy, malformed actions now and then, maybe an early reset."""
    obs = _reset(env, rng, report)
    strategy = STRATEGIES[int(rng.integers(len(STRATEGIES)))]
    report.strategies[strategy] += 1
    report.episodes += 1
    substeps = env.unwrapped.robot.config.substeps
    cut = int(rng.integers(1, 200)) if rng.random() < 0.2 else None  # an early reset
    state: dict[str, Any] = {}
    previous = env.unwrapped.robot.sim.platform_pose()[:3]
    for step in range(10**6):
        where = f"{mode} episode {report.episodes} ({strategy}) step {step}"
        if rng.random() < 0.01:
            _malformed_step(env, rng, report, where)
        obs, reward, terminated, truncated, info = env.step(_action(strategy, rng, step, state))
        report.env_steps += 1
        report.physics_steps += substeps
        report.failures += _check_step(env, obs, float(reward), terminated, info, where)
        if not info["physics_ok"]:
            report.faults_flagged[re.split(r"\s[-+]?\d", info["physics_reason"])[0]] += 1  # the reason's words
        else:
            fault = independent_fault(env, previous)
            if fault:
                report.failures.append(f"{where}: unflagged fault: {fault}")
        previous = env.unwrapped.robot.sim.platform_pose()[:3]
        if terminated or truncated or step + 1 == cut:
            return


def fuzz_worker(job: tuple[int, int]) -> FuzzReport:
    """Fuzz until ``physics_steps`` physics steps, from ``seed``; both control modes, alternating at random."""
    physics_steps, seed = job
    import gymnasium as gym

    import pps_gym  # noqa: F401

    rng = np.random.default_rng(seed)
    envs = {mode: gym.make("PPS-Insert-v0", control_mode=mode) for mode in ("actuator", "pose")}
    report = FuzzReport()
    start = time.perf_counter()
    warm_up = max(physics_steps // 20, 1)
    try:
        while report.physics_steps < physics_steps:
            mode = "actuator" if rng.random() < 0.5 else "pose"
            try:
                _episode(envs[mode], rng, report, mode)
            except Exception as exc:  # the fuzz's finding: record it and go on with a fresh episode
                report.failures.append(f"{mode} episode {report.episodes}: {type(exc).__name__}: {exc}")
            if report.physics_steps >= warm_up:
                sample = rss_mb()
                report.rss_start_mb = report.rss_start_mb or sample
                report.rss_end_mb = max(report.rss_end_mb, sample)
    finally:
        for env in envs.values():
            env.close()
    report.seconds = time.perf_counter() - start
    return report


def fuzz(physics_steps: int, workers: int = 2, seed: int = 0) -> FuzzReport:
    """Fuzz for ``physics_steps`` physics steps in all, split over ``workers`` processes."""
    jobs = [(-(-physics_steps // workers), seed + 1000 * k) for k in range(workers)]
    if workers <= 1:
        return fuzz_worker(jobs[0])
    total = FuzzReport()
    with mp.get_context("spawn").Pool(workers) as pool:
        for part in pool.map(fuzz_worker, jobs):
            total.merge(part)
    return total


def format_report(report: FuzzReport, max_growth_mb: float) -> str:
    lines = [
        f"physics steps {report.physics_steps:,} ({report.env_steps:,} env steps, {report.episodes:,} episodes) "
        f"in {report.seconds:.0f} s",
        f"resets: {dict(report.resets)}; action strategies: {dict(report.strategies)}",
        f"malformed actions rejected: {report.malformed_rejected}",
        f"guard faults (each ended its episode): {dict(report.faults_flagged) or 'none'}",
        f"memory (largest worker): {report.rss_start_mb:.0f} MB after the warm-up, at most {report.rss_end_mb:.0f} MB "
        f"after it (growth {report.memory_growth_mb:+.1f} MB, allowed {max_growth_mb:g} MB)",
        f"failed checks: {len(report.failures)}",
        *(f"  - {f}" for f in report.failures[:20]),
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.fuzz", description="fuzz PPS-Insert-v0")
    parser.add_argument("--physics-steps", type=int, default=1_000_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-growth-mb", type=float, default=20.0, help="allowed memory growth per worker")
    args = parser.parse_args(argv)
    if args.physics_steps < 1 or args.workers < 1:
        parser.error("--physics-steps and --workers must be >= 1")
    report = fuzz(args.physics_steps, args.workers, args.seed)
    print(format_report(report, args.max_growth_mb))
    ok = not report.failures and report.memory_growth_mb <= args.max_growth_mb
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

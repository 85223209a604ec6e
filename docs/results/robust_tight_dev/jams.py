"""How the misses at clearance 0.2 mm end (development seeds 2200-2259).

Run from the repository root: `.venv/bin/python docs/results/robust_tight_dev/jams.py [SPEC ...]` (default:
pretrained). For each policy: the missed episodes and, over them, the range of the tip's last depth below the
hole top (mm), its distance from the hole axis (mm; the radial clearance is 0.1 mm) and its parts along x (the compliant direction) and y, the contact force over
the last 50 steps (N) and the last shape (deg); how many of the misses ended past the success depth; then the hole tilt about y (deg) in the missed and in the
inserted episodes.
"""

import sys

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode

import pps_gym  # noqa: F401

SEEDS = range(2200, 2260)


def _episode(env, policy, seed):
    obs, info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    tilt_y = float(np.degrees(info["scenario"].hole_tilt[1]))
    trace = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        off = _offset(env.unwrapped)
        trace.append((info["depth"], info["tip_lateral_error"], info["contact_force"], np.degrees(info["delta"]), *off))
        if terminated or truncated:
            return info["is_success"], tilt_y, np.array(trace)


def _offset(unwrapped):
    """The tip's offset from the hole axis along x and y (m): the mechanism is compliant along x only."""
    tip, _ = unwrapped.robot.sim.tool_tip()
    lateral, _ = unwrapped.task.axis_offset(tip)
    return abs(lateral[0]), abs(lateral[1])


def _span(values, scale=1.0):
    v = np.asarray(values) * scale
    return f"{v.min():.2f}-{v.max():.2f} (median {np.median(v):.2f})"


env = gym.make("PPS-Insert-v0", clearance=2e-4)
for spec in sys.argv[1:] or ["pretrained"]:
    policy = load_policy(spec, env.unwrapped)
    runs = [_episode(env, policy, seed) for seed in SEEDS]
    missed = [t for ok, _, t in runs if not ok]
    tilt_missed = [abs(y) for ok, y, _ in runs if not ok]
    tilt_inserted = [abs(y) for ok, y, _ in runs if ok]
    deep = sum(t[-1, 0] >= 0.015 for t in missed)
    print(f"{spec}: {len(missed)} of {len(runs)} missed; {deep} of them past the success depth (15 mm), farther off the axis than the clearance")
    if missed:
        print(f"  last depth {_span([t[-1, 0] for t in missed], 1e3)} mm; off the axis {_span([t[-1, 1] for t in missed], 1e3)} mm")
        print(f"  of it along x {_span([t[-1, 4] for t in missed], 1e3)} mm, along y {_span([t[-1, 5] for t in missed], 1e3)} mm")
        print(f"  force over the last 50 steps {_span([t[-50:, 2].mean() for t in missed])} N; last shape {_span([t[-1, 3] for t in missed])} deg")
        print(f"  |hole tilt about y|: missed {np.mean(tilt_missed):.2f} deg, inserted {np.mean(tilt_inserted):.2f} deg (means)")

"""Where the shipped policy's peak contact force arises, and whether a slower landing lowers it.

Run from the repository root: `.venv/bin/python docs/results/contacts_dev/peak_phase.py [SPEC]` (default:
pretrained), development seeds 3700-3899 at the default conditions; output in peak_phase.txt.

1. For each episode, the control step of the peak contact force, sorted into three phases: the first touch
   (the peak within ``TOUCH_STEPS`` control steps of the first step above ``TOUCH`` N), on the chamfer (later,
   the tip still above the hole top) and in the hole (later, the tip below it); the count, mean peak and share
   of the summed peak force of each. Also the first touch's tip lateral error (the true tip's distance from
   the hole axis) and shape, and the mean peak by quartile of that error.
2. A probe on seeds 3700-3799: the same policy with its three actuator actions scaled by ``scale`` while the
   estimated tip is less than ``band`` above the estimated hole top and nothing has touched yet (a slower
   landing); the success rate and mean peak force for each (scale, band).
"""

import itertools
import sys

import gymnasium as gym
import numpy as np
from pps_agents.scripted.insert import height_above_hole_estimate
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode

import pps_gym  # noqa: F401

SEEDS = range(3700, 3900)
PROBE_SEEDS = range(3700, 3800)
TOUCH = 0.5  # N: the first step above it is the first touch
TOUCH_STEPS = 2  # control steps after the first touch that still count as the touch
SLOW_LANDINGS = ((1.0, 0.0), (0.5, 0.002), (0.3, 0.002), (0.5, 0.003))  # (action scale, band above the top, m)


def _episode(env, policy, seed, scale=1.0, band=0.0):
    """(per-step contact force (N), depth (m), tip lateral error (m), shape (deg)) arrays and the last info."""
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    trace, touched = [], False
    while True:
        action = np.array(policy(obs), dtype=float)
        if not touched and height_above_hole_estimate(obs) < band:
            action[:3] *= scale
        obs, _, terminated, truncated, info = env.step(action)
        touched = touched or info["contact_force"] > TOUCH
        trace.append((info["contact_force"], info["depth"], info["tip_lateral_error"], np.degrees(info["delta"])))
        if terminated or truncated:
            return np.array(trace), info


def _phase(trace):
    """(phase name, peak force (N), lateral error at the first touch (mm), shape at the first touch (deg))."""
    force, depth, lateral, delta = trace.T
    k = int(force.argmax())
    first = int(np.argmax(force > TOUCH)) if (force > TOUCH).any() else k
    if k - first <= TOUCH_STEPS:
        phase = "at the first touch"
    else:
        phase = "on the chamfer" if depth[k] < 0 else "in the hole"
    return phase, force[k], lateral[first] * 1e3, delta[first]


def main(args):
    spec = args[0] if args else "pretrained"
    env = gym.make("PPS-Insert-v0")
    policy = load_policy(spec, env)
    rows = [_phase(_episode(env, policy, s)[0]) for s in SEEDS]
    peaks = np.array([r[1] for r in rows])
    print(f"{spec}, seeds {SEEDS.start}-{SEEDS.stop - 1}: mean peak {peaks.mean():.2f} N")
    for name in ("at the first touch", "on the chamfer", "in the hole"):
        p = np.array([r[1] for r in rows if r[0] == name])
        share = p.sum() / peaks.sum()
        print(f"  peak {name}: {len(p)} episodes, mean {p.mean():.2f} N, {share:.0%} of the summed peak")
    lateral, delta = np.array([r[2] for r in rows]), np.array([r[3] for r in rows])
    print(f"  at the first touch: median tip lateral error {np.median(lateral):.2f} mm, ", end="")
    print(f"shape {np.median(delta):.1f} deg")
    edges = np.quantile(lateral, [0.0, 0.25, 0.5, 0.75, 1.0])
    for lo, hi in itertools.pairwise(edges):
        inside = (lateral >= lo) & (lateral <= hi)
        print(f"  lateral error {lo:.2f}-{hi:.2f} mm: mean peak {peaks[inside].mean():.2f} N")
    print(f"slower landings, seeds {PROBE_SEEDS.start}-{PROBE_SEEDS.stop - 1}:")
    for scale, band in SLOW_LANDINGS:
        infos = [_episode(env, policy, s, scale, band)[1] for s in PROBE_SEEDS]
        success = np.mean([i["is_success"] for i in infos])
        peak = np.mean([i["peak_contact_force"] for i in infos])
        landing = f"actions x {scale:g} within {band * 1e3:g} mm above the estimated top"
        print(f"  {landing}: {success:.0%}, mean peak {peak:.2f} N")
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

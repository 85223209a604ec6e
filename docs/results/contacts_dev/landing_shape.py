"""What-if: does the shipped policy press less at its first touch if it lands in a more compliant shape?

Run from the repository root: `.venv/bin/python docs/results/contacts_dev/landing_shape.py [SPEC]` (default:
pretrained), development seeds 3900-3999 at the default conditions; output in landing_shape.txt.

peak_phase.py found that 77 % of the summed peak force is the first touch on the chamfer, and that the shipped
policy touches at a median shape of 10.7 deg. Here the policy's shape action is overridden by -1 (towards the
most compliant shape, 2 deg, at the full rate) from the first step on which the estimated tip is less than
``band`` above the estimated hole top, for the rest of the episode; its three actuator actions are left alone.
First it prints the core's compliance at the peg tip at the home pose for a few shapes: along x and y it hardly
changes with the shape, so a lateral error at the touch costs about the same force at any shape. Then, per
band (0: the policy unchanged), the success rate, the mean peak contact force, the median shape
at the first touch (the first step at or above ``CONTACT_FORCE`` N), the median time to insertion and the mean shape in
free space.
"""

import sys

import gymnasium as gym
import numpy as np
from pps_agents.scripted.insert import height_above_hole_estimate
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode

import pps_gym  # noqa: F401
from pps_gym.core.stiffness import cartesian_compliance
from pps_gym.envs.thresholds import CONTACT_FORCE

SEEDS = range(3900, 4000)
BANDS = (0.0, 0.003, 0.006, 0.010, 0.020)  # m above the estimated hole top where the shape goes compliant
SHAPE_ACTION = 3
COMPLIANCE_SHAPES = (2.0, 4.0, 10.0, 20.0, 40.0, 60.0)  # deg


def _tip_compliance(robot):
    """Lines: the core's compliance (m/N) along x, y and z at the peg tip of the home pose, per shape."""
    pose, tip = robot.sim.home_pose, robot.sim.home_pose[:3] + robot.tool_offset
    lines = []
    for deg in COMPLIANCE_SHAPES:
        design = robot.shape_design(np.radians(deg))
        c = cartesian_compliance(design, pose, robot.config.k_actuator, robot.config.k_constraint, point=tip)
        lines.append(f"  delta {deg:g} deg: x {c[0, 0]:.3g}, y {c[1, 1]:.3g}, z {c[2, 2]:.3g} m/N")
    return lines


def _episode(env, policy, seed, band):
    """(success, peak force (N), shape at the first touch (deg), time to insertion (s), mean free shape (deg))."""
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    compliant, touch_shape, free_shapes, steps = False, np.nan, [], 0
    while True:
        steps += 1
        action = np.array(policy(obs), dtype=float)
        compliant = compliant or (band > 0.0 and height_above_hole_estimate(obs) < band)
        if compliant:
            action[SHAPE_ACTION] = -1.0
        obs, _, terminated, truncated, info = env.step(action.astype(np.float32))
        delta = np.degrees(info["delta"])
        if info["contact_force"] >= CONTACT_FORCE and np.isnan(touch_shape):
            touch_shape = delta
        if np.isnan(touch_shape):
            free_shapes.append(delta)
        if terminated or truncated:
            time = steps * env.unwrapped.dt if info["is_success"] else np.nan
            return info["is_success"], info["peak_contact_force"], touch_shape, time, np.mean(free_shapes)


def main(args):
    spec = args[0] if args else "pretrained"
    env = gym.make("PPS-Insert-v0")
    policy = load_policy(spec, env)
    print("compliance at the peg tip, home pose:", *_tip_compliance(env.unwrapped.robot), sep="\n")
    print(f"{spec}, seeds {SEEDS.start}-{SEEDS.stop - 1}, the shape action -1 from BAND above the estimated top:")
    for band in BANDS:
        rows = np.array([_episode(env, policy, s, band) for s in SEEDS], dtype=float)
        success, peak, touch, time, free = rows.T
        print(
            f"  band {band * 1e3:g} mm: {success.mean():.0%}, mean peak {peak.mean():.2f} N, shape at the first "
            f"touch {np.nanmedian(touch):.1f} deg, time to insertion {np.nanmedian(time):.2f} s, "
            f"mean shape in free space {np.mean(free):.1f} deg",
            flush=True,
        )
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

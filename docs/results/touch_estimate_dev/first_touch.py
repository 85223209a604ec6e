"""How the shipped policy arrives at its first touch, and which of it goes with the peak force.

Run from the repository root: `.venv/bin/python docs/results/touch_estimate_dev/first_touch.py [SPEC]`
(default: pretrained), development seeds 6000-6099 at the default conditions; output in first_touch.txt.

touch_estimate.py and slow_landing.py found that neither a touch-refined hole estimate nor a slower landing
lowers the peak by more than 0.9 N. Here, for each episode, the control step before the first touch (the first
step whose true contact force is at least ``CONTACT_FORCE``) gives the true tip's speed towards the hole axis and along
it (mm per control step) and the shape's rate (deg per control step); with the depth and lateral error at the
touch and the episode's peak contact force. Prints the means, the mean peak by tercile of each speed and for a
shape still turning or arrived at the touch, and, for the first ``SHOWN`` episodes, the steps around the touch.
"""

import itertools
import sys

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode
from touch_estimate import SEEDS

import pps_gym  # noqa: F401
from pps_gym.envs.thresholds import CONTACT_FORCE

SHAPE_TURNING = 1.0  # deg per control step: the shape is still turning (its limit is 4.58)
SHOWN = 3  # episodes whose steps around the touch are printed


def _trace(env, policy, seed):
    """Per control step: (contact force N, depth m, delta deg, tip lateral offset from the axis (3,) m)."""
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    task, rows = env.unwrapped.task, []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        offset, depth = task.axis_offset(env.unwrapped.robot.sim.tool_tip()[0])
        rows.append((info["contact_force"], depth, np.degrees(info["delta"]), *offset))
        if terminated or truncated:
            return np.array(rows)


def _arrival(rows):
    """(lateral speed towards the axis, descent speed (mm/step), shape rate (deg/step), depth (mm), lateral
    error (mm) at the touch, peak (N), shape at the touch (deg)); None if the peg never touches or touches
    within the first two steps."""
    force = rows[:, 0]
    touched = force >= CONTACT_FORCE
    k = int(np.argmax(touched))
    if not touched[k] or k < 2:
        return None
    lateral = np.linalg.norm(rows[:, 3:], axis=1)
    return (
        (lateral[k - 2] - lateral[k - 1]) * 1e3,
        (rows[k - 1, 1] - rows[k - 2, 1]) * 1e3,
        abs(rows[k - 1, 2] - rows[k - 2, 2]),
        rows[k, 1] * 1e3,
        lateral[k] * 1e3,
        force.max(),
        rows[k, 2],
    )


def main(args):
    spec = args[0] if args else "pretrained"
    env = gym.make("PPS-Insert-v0")
    policy = load_policy(spec, env)
    traces = [_trace(env, policy, s) for s in SEEDS]
    rows = np.array([a for a in map(_arrival, traces) if a is not None])
    names = ("lateral speed to the axis", "descent speed")
    peak = rows[:, 5]
    print(f"{spec}, seeds {SEEDS.start}-{SEEDS.stop - 1}: {len(rows)} episodes touch; mean peak {peak.mean():.2f} N")
    depth, lateral = np.median(rows[:, 3]), np.median(rows[:, 4])
    print(f"  at the touch: depth {depth:.2f} mm, lateral error {lateral:.2f} mm (medians)")
    for j, name in enumerate(names):
        edges = np.quantile(rows[:, j], [0, 1 / 3, 2 / 3, 1])
        parts = []
        for lo, hi in itertools.pairwise(edges):
            inside = (rows[:, j] >= lo) & (rows[:, j] <= hi)
            parts.append(f"{lo:.2f}-{hi:.2f}: {peak[inside].mean():.1f} N")
        print(f"  step before the touch, {name} (mean {rows[:, j].mean():.2f} mm/step); mean peak by tercile: ", end="")
        print("; ".join(parts))
    turning = rows[:, 2] >= SHAPE_TURNING
    for label, sign, inside in (("still turning", ">=", turning), ("arrived", "<", ~turning)):
        print(
            f"  shape {label} at the touch (rate {sign} {SHAPE_TURNING:g} deg/step): {inside.sum()} episodes, "
            f"mean peak {peak[inside].mean():.2f} N, median shape {np.median(rows[inside, 6]):.1f} deg"
        )
    for seed, rows_ in list(zip(SEEDS, traces, strict=True))[:SHOWN]:
        k = int(np.argmax(rows_[:, 0] >= CONTACT_FORCE))
        print(f"  seed {seed}, steps {k - 3} to {k + 2} (force N, depth mm, delta deg, lateral mm):")
        for i in range(max(k - 3, 0), min(k + 3, len(rows_))):
            f, d, delta = rows_[i, :3]
            print(f"    {i:3d}: {f:5.1f}  {d * 1e3:6.2f}  {delta:5.1f}  {np.linalg.norm(rows_[i, 3:]) * 1e3:5.2f}")
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

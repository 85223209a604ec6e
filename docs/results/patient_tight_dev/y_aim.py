"""Where the tip meets the hole at clearance 0.2 mm: does a policy aim at the hole estimate along y?

Run from the repository root: `.venv/bin/python docs/results/patient_tight_dev/y_aim.py [SPEC ...]` (default:
pretrained early_switch), development seeds 2900-2959. For each policy and each of x and y, the tip's offset from
the true hole axis at the first touch (contact force above 0.5 N) is fitted by least squares as
``a * (-hole offset) + b * (estimate error) + c``: a policy that does not move along that axis from its start has
a = 1, b = 0; one that goes to the estimate has a = 0, b = 1. Then the median size of the offset at the first touch
and at the end, and the success rate. The hole offset along y is drawn within +-0.5 mm, the estimate's error has a
standard deviation of 1 mm along each axis.
"""

import sys

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy
from touch_episode import touch_and_end

import pps_gym  # noqa: F401

SEEDS = range(2900, 2960)


def _offset(unwrapped):
    tip, _ = unwrapped.robot.sim.tool_tip()
    lateral, _ = unwrapped.task.axis_offset(tip)
    return lateral[:2]


def _episode(env, policy, seed):
    """(hole offset (2,), estimate error (2,), offset at the first touch (2,), offset at the end (2,), success)."""
    touch, end, reset_info, info = touch_and_end(env, policy, seed, _offset)
    scenario = reset_info["scenario"]
    return scenario.hole_offset[:2], scenario.position_error[:2], touch, end, info["is_success"]


def _fit(hole, error, offset):
    design = np.column_stack([-hole, error, np.ones_like(hole)])
    coef, *_ = np.linalg.lstsq(design, offset, rcond=None)
    return coef


def main(specs):
    env = gym.make("PPS-Insert-v0", clearance=2e-4)
    for spec in specs:
        policy = load_policy(spec, env)
        rows = [_episode(env, policy, s) for s in SEEDS]
        hole, error, touch, end = (np.array([r[i] for r in rows]) for i in range(4))
        success = np.mean([r[4] for r in rows])
        print(f"{spec}: {success:.0%} of {len(rows)} inserted")
        for axis, name in enumerate("xy"):
            a, b, c = _fit(hole[:, axis], error[:, axis], touch[:, axis])
            print(
                f"  {name}: offset at first touch = {a:.2f} x (-hole offset) + {b:.2f} x estimate error "
                f"{c * 1e3:+.2f} mm; |offset| at first touch median {np.median(abs(touch[:, axis])) * 1e3:.2f} mm, "
                f"at the end {np.median(abs(end[:, axis])) * 1e3:.2f} mm"
            )
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:] or ["pretrained", "early_switch"])

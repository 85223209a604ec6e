"""What-if: does the shipped policy press less when touch refines the hole estimate it is given?

Run from the repository root: `.venv/bin/python docs/results/touch_estimate_dev/touch_estimate.py [SPEC]`
(default: pretrained), development seeds 6000-6099 at the default conditions; output in touch_estimate.txt.

contacts_dev/peak_phase.py found most of the peak force at the first touch on the chamfer, growing with the
tip's lateral error; contacts_dev/touch_admittance.py added an admittance to the policy's actions, which the
policy can undo a step later, as it still steers to the hole estimate it sees. Here, as the scripted
policies' admittance (``pps_agents.baselines``) moves their tip target, touch moves the estimate instead:
while the measured contact force along the estimated hole axis is above ``SENSED_CONTACT_FORCE``, each control
step shifts the hole position estimate the policy observes (and so its tip-to-hole vector) by ``gain`` x the
lateral part of the contact force on the peg (world frame, m per N per step). The chamfer pushes the peg toward
the hole axis, so the estimate walks toward the true hole. Prints, per gain, the success rate, the mean peak
contact force, the mean episode length and the mean delta in free space and in contact. The policy is not retrained.
"""

import sys
import time

import gymnasium as gym
import numpy as np
from pps_agents.scripted.insert import SENSED_CONTACT_FORCE, height_above_hole_estimate, sensed_contact
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode

import pps_gym  # noqa: F401
from pps_gym.envs.tasks.insert import OBS_LAYOUT
from pps_gym.envs.thresholds import CONTACT_FORCE

SEEDS = range(6000, 6100)
GAINS = (0.0, 3e-5, 6e-5, 1e-4, 2e-4, 4e-4)  # m of estimate shift per N of lateral contact force, per step
SHIFTED = ("hole_position_estimate", "tip_to_hole_estimate")  # the entries that carry the hole position
SLOW_BELOW = 0.003  # m below the estimated hole top where a slow landing ends


def _refine(obs, shift, gain):
    """The new shift (m, world) after this observation's touch, and the observation with it applied."""
    f_ext, axis = sensed_contact(obs)
    if float(f_ext @ axis) > SENSED_CONTACT_FORCE:
        shift = shift + gain * (f_ext - (f_ext @ axis) * axis)
    seen = np.array(obs, dtype=np.float32)
    for name in SHIFTED:
        seen[OBS_LAYOUT[name].slice] += shift.astype(np.float32)
    return shift, seen


def _episode(env, policy, seed, gain, scale=1.0, band=0.0):
    """(success, peak force (N), steps, mean delta in free space and in contact (deg)) of one episode with the
    touch refinement at ``gain`` and, with ``scale`` < 1, the policy's actuator actions scaled by it while the
    estimated tip is between ``band`` above and ``SLOW_BELOW`` below the estimated hole top (slow_landing.py)."""
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    shift, free, contact, steps = np.zeros(3), [], [], 0
    while True:
        shift, seen = _refine(obs, shift, gain)
        action = np.array(policy(seen), dtype=np.float32)
        if -SLOW_BELOW < height_above_hole_estimate(obs) < band:
            action[:3] *= scale
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
        (contact if info["contact_force"] >= CONTACT_FORCE else free).append(np.degrees(info["delta"]))
        if terminated or truncated:
            peak = info["peak_contact_force"]
            return info["is_success"], peak, steps, np.mean(free or np.nan), np.mean(contact or np.nan)


def measure(env, policy, **setting):
    """The episodes of ``SEEDS`` under ``setting`` (:func:`_episode`'s keywords), as one line of results."""
    start = time.time()
    rows = np.array([_episode(env, policy, s, **setting) for s in SEEDS], dtype=float)
    success, peak, steps, free, contact = rows.T
    return (
        f"{success.mean():.0%} success, mean peak {peak.mean():.2f} N, {steps.mean():.0f} steps, delta "
        f"{np.nanmean(free):.1f} deg free / {np.nanmean(contact):.1f} deg in contact ({time.time() - start:.0f} s)"
    )


def main(args):
    spec = args[0] if args else "pretrained"
    env = gym.make("PPS-Insert-v0")
    policy = load_policy(spec, env)
    for gain in GAINS:
        line = measure(env, policy, gain=gain)
        print(f"{spec}, seeds {SEEDS.start}-{SEEDS.stop - 1}, touch gain {gain:g} m/N per step: {line}", flush=True)
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

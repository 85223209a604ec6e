"""What-if: does the shipped policy press less when it lands slowly over a band wide enough for its estimate?

Run from the repository root: `.venv/bin/python docs/results/touch_estimate_dev/slow_landing.py [SPEC]`
(default: pretrained), development seeds 6000-6099 at the default conditions; output in slow_landing.txt.

touch_estimate.py found that refining the hole estimate by touch changes the peak by under 0.2 N: the peak is
reached at the first contact step, before any correction acts. Traces of the first contact steps show single-step
spikes (8-38 N, then 0) at lateral errors inside the clearance: impacts of a peg arriving at about 14 mm/s. The
first touch comes 3-5 mm above the estimated hole top in most episodes (the chamfer is 3 mm tall, and the
estimated tip is the forward kinematics of the measured inputs, not the deflected peg), so the slow landing of
contacts_dev/peak_phase.py, 2 mm above the estimate, began after most touches. Here the policy's three actuator
actions are scaled by ``scale`` while the estimated tip is between ``band`` above and ``SLOW_BELOW`` below the
estimated hole top, with the touch refinement of touch_estimate.py at ``gain`` (``SLOW_BELOW`` and the episode are
touch_estimate.py's). Prints, per (scale, band, gain),
the success rate, the mean peak contact force, the mean episode length and the mean delta in free space and in
contact. The policy is not retrained.
"""

import itertools
import sys

import gymnasium as gym
from pps_agents.evaluation.policies import load_policy
from touch_estimate import SEEDS, measure

import pps_gym  # noqa: F401

SCALES = (1.0, 0.5, 0.25)  # the policy's actuator actions over the landing band
BANDS = (0.006, 0.010)  # m above the estimated hole top where the slow landing starts
GAINS = (0.0, 1e-4)  # touch refinement, m per N per step


def main(args):
    spec = args[0] if args else "pretrained"
    env = gym.make("PPS-Insert-v0")
    policy = load_policy(spec, env)
    for scale, band, gain in itertools.product(SCALES, BANDS, GAINS):
        if scale == 1.0 and band != BANDS[0]:
            continue  # no slowing: the band does not matter
        line = measure(env, policy, gain=gain, scale=scale, band=band)
        print(
            f"{spec}, seeds {SEEDS.start}-{SEEDS.stop - 1}, actions x {scale:g} from {band * 1e3:g} mm above, "
            f"touch gain {gain:g}: {line}",
            flush=True,
        )
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

"""What-if: does the shipped policy press less at its first touch with a lateral admittance and a slow landing?

Run from the repository root: `.venv/bin/python docs/results/contacts_dev/touch_admittance.py [SPEC]` (default:
pretrained), development seeds 3900-3999 at the default conditions; output in touch_admittance.txt.

peak_phase.py found that 77 % of the summed peak force is the first touch on the chamfer, that it grows with
the tip's lateral error there, and that a slower landing alone does not soften it. The core's compliance at the
tip explains why: along x and y it is 7.5e-5 to 8.2e-5 m/N at every shape (the shape changes it along z and about
y), so sliding the tip 0.5 mm sideways into the hole takes about 7 N however slowly it comes. What could lower
it is moving the commanded tip along the lateral force. Here, in contact (a measured force above
``IN_CONTACT``), each control step moves the commanded tip by ``gain`` x the measured lateral force (MP frame),
the sensor's raw reading, which is the reaction (``pps_agents.baselines`` negates it): a negative gain yields
to the chamfer's push, a positive one presses against it. The tip moves by tilting the commanded pose (psi
moves it along y, theta against x, over the peg's length); the actuator inputs of that pose are added to the
policy's actions. With ``scale`` < 1 the policy's actuator actions are also scaled while the estimated tip is
between ``BAND`` above and ``SLOW_BELOW`` below the estimated hole top. Prints, per (gain, scale), the
success rate and the mean peak contact force. The policy is not retrained.
"""

import itertools
import sys

import gymnasium as gym
import numpy as np
from pps_agents.scripted.insert import height_above_hole_estimate
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode

import pps_gym  # noqa: F401
from pps_gym.core import InfeasiblePoseError, forward_position, inverse_position
from pps_gym.envs.robot import ACTUATOR_SPEED

SEEDS = range(3900, 4000)
IN_CONTACT = 1.0  # N: measured force magnitude above which the admittance acts
GAINS = (0.0, 3e-5, -3e-5, 1e-4, -1e-4)  # m of tip motion per N of measured lateral force, per control step
SCALES = (1.0, 0.3)  # the policy's actuator actions near the hole top
BAND = 0.002  # m above the estimated hole top where the slow landing starts
SLOW_BELOW = 0.003  # m below the estimated hole top where it ends


def _correction(robot, gain):
    """The actuator action (3,) that moves the commanded tip by ``gain`` x the measured lateral force."""
    if gain == 0.0 or np.linalg.norm(robot.ft[:3]) < IN_CONTACT:
        return np.zeros(3)
    move = gain * robot.ft[:2]  # m, MP frame, about the world's at these small tilts
    length = robot.tool.length
    design = robot.shape_design(robot.delta_cmd)
    try:
        pose = forward_position(design, robot.l_cmd, guess=robot.tracker.pose)
        l_new = np.asarray(inverse_position(design, pose[2], pose[3] + move[1] / length, pose[4] - move[0] / length))
    except InfeasiblePoseError:
        return np.zeros(3)
    return (l_new - robot.l_cmd) / (ACTUATOR_SPEED * robot.dt)


def _episode(env, policy, seed, gain, scale):
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    robot = env.unwrapped.robot
    while True:
        action = np.array(policy(obs), dtype=float)
        height = height_above_hole_estimate(obs)  # m
        if -SLOW_BELOW < height < BAND:
            action[:3] *= scale
        action[:3] = np.clip(action[:3] + _correction(robot, gain), -1.0, 1.0)
        obs, _, terminated, truncated, info = env.step(action.astype(np.float32))
        if terminated or truncated:
            return info["is_success"], info["peak_contact_force"]


def main(args):
    spec = args[0] if args else "pretrained"
    env = gym.make("PPS-Insert-v0")
    policy = load_policy(spec, env)
    for scale, gain in itertools.product(SCALES, GAINS):
        rows = np.array([_episode(env, policy, s, gain, scale) for s in SEEDS], dtype=float)
        print(
            f"{spec}, seeds {SEEDS.start}-{SEEDS.stop - 1}, actions x {scale:g} near the top, lateral gain "
            f"{gain:g} m/N per step: {rows[:, 0].mean():.0%} success, mean peak {rows[:, 1].mean():.2f} N",
            flush=True,
        )
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

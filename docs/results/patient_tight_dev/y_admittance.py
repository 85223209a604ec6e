"""What-if: the shipped policy with an admittance along y added to its actions in contact.

Run from the repository root: `.venv/bin/python docs/results/patient_tight_dev/y_admittance.py SEED EPISODES
CLEARANCE SIGNAL GAIN [GAIN ...]` (CLEARANCE in m; SIGNAL force_y or torque_x; GAIN in rad per N, or per N m, per
control step). In contact (a measured force above 2 N) each step tilts the commanded pose about x by GAIN x the
measured force along the moving platform's y (or its torque about x), which moves the tip along y; the actuator
inputs of that pose are added to the policy's action. The policy is not retrained: this only asks whether an
active y correction in contact frees the 0.2 mm jams. Prints, per gain, the success rate and the mean peak
contact force.
"""

import sys

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy
from pps_agents.ppo.trained import start_episode

import pps_gym  # noqa: F401
from pps_gym.core import InfeasiblePoseError, forward_position, inverse_position
from pps_gym.envs.robot import ACTUATOR_SPEED

IN_CONTACT = 2.0  # N


SIGNALS = {"force_y": 1, "torque_x": 3}  # index in the F/T reading (MP frame)


def _correction(robot, gain, signal):
    """The action (3,) that tilts the commanded pose about x by ``gain`` x the reading ``signal`` (rad), zero
    out of contact."""
    force = robot.ft[:3]
    if np.linalg.norm(force) < IN_CONTACT or gain == 0.0:
        return np.zeros(3)
    design = robot.shape_design(robot.delta_cmd)
    try:
        pose = forward_position(design, robot.l_cmd, guess=robot.tracker.pose)
        l_new = np.asarray(inverse_position(design, pose[2], pose[3] + gain * robot.ft[SIGNALS[signal]], pose[4]))
    except InfeasiblePoseError:
        return np.zeros(3)
    return (l_new - robot.l_cmd) / (ACTUATOR_SPEED * robot.dt)


def _episode(env, policy, seed, gain, signal):
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    robot = env.unwrapped.robot
    while True:
        action = np.array(policy(obs), dtype=float)
        action[:3] = np.clip(action[:3] + _correction(robot, gain, signal), -1.0, 1.0)
        obs, _, terminated, truncated, info = env.step(action.astype(np.float32))
        if terminated or truncated:
            return info["is_success"], info["peak_contact_force"]


def main(seed, episodes, clearance, signal, gains, spec="pretrained"):
    env = gym.make("PPS-Insert-v0", clearance=clearance)
    policy = load_policy(spec, env)
    for gain in gains:
        rows = np.array([_episode(env, policy, s, gain, signal) for s in range(seed, seed + episodes)], dtype=float)
        print(
            f"{spec}, clearance {clearance * 1e3:.2f} mm, {signal} gain {gain:g} per step, "
            f"seeds {seed}-{seed + episodes - 1}: {rows[:, 0].mean():.0%} success, mean peak {rows[:, 1].mean():.1f} N",
            flush=True,
        )
    env.close()


if __name__ == "__main__":
    main(int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), sys.argv[4], [float(g) for g in sys.argv[5:]])

"""When the peak contact force comes, and how each policy first touches the fixture (development seeds 2000-2019).

Run from the repository root: `.venv/bin/python docs/results/robust_force_dev/first_touch.py`. For each policy:
the mean peak force (N), the steps from the first contact (force > 0.5 N) to the peak, the largest force in
the first two contact steps (N), the tip's speed along the hole axis in the step before contact (mm/s) and the
shape at the first contact (deg).
"""

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy

import pps_gym  # noqa: F401

env = gym.make("PPS-Insert-v0")
for spec in ["pretrained", "stiff", "compliant", "switch"]:
    policy = load_policy(spec, env.unwrapped)
    peaks, to_peak, first, speed, shape = [], [], [], [], []
    for seed in range(2000, 2020):
        obs, info = env.reset(seed=seed)
        policy.reset(obs)
        depth, force, delta = [info["depth"]], [], []
        while True:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            depth.append(info["depth"])
            force.append(info["contact_force"])
            delta.append(np.degrees(info["delta"]))
            if terminated or truncated:
                break
        f = np.array(force)
        t0 = int(np.argmax(f > 0.5))
        peaks.append(f.max())
        to_peak.append(int(np.argmax(f)) - t0)
        first.append(f[t0 : t0 + 2].max())
        speed.append((depth[t0] - depth[t0 - 1]) / env.unwrapped.dt * 1e3)
        shape.append(delta[t0])
    print(
        f"{spec}: peak {np.mean(peaks):.1f} N; steps from first contact to peak {to_peak} "
        f"({sum(k <= 1 for k in to_peak)} of 20 within the first two); first two contact steps {np.mean(first):.1f} N; "
        f"speed before contact {np.mean(speed):.1f} mm/s; shape at first contact {np.mean(shape):.1f} deg"
    )

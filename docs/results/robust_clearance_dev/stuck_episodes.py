"""Where the stuck episodes of the clearance fine-tune stop at clearance 0.2 mm (development seeds 2000-2049).

Run from the repository root after `make train-robust-clearance` and
`pps-eval runs/ppo_insert_robust_clearance pretrained --episodes 50 --seed 2000 --env-set clearance=2e-4
--out out/dev_clear02`: `.venv/bin/python docs/results/robust_clearance_dev/stuck_episodes.py`.
"""

import csv

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy

import pps_gym  # noqa: F401  (registers the envs)

rows = [
    r
    for r in csv.DictReader(open("out/dev_clear02/episodes.csv"))
    if r["outcome"] == "stuck" and "clearance" in r["policy"]
]
env = gym.make("PPS-Insert-v0", clearance=2e-4)
pol = load_policy("runs/ppo_insert_robust_clearance", env.unwrapped)
for r in rows:
    seed = int(r["seed"])
    obs, info = env.reset(seed=seed)
    pol.reset(obs)
    depths = []
    lat = []
    f = []
    d = []
    for t in range(200):
        obs, rew, term, trunc, info = env.step(pol(obs))
        depths.append(info["depth"])
        lat.append(info["tip_lateral_error"])
        f.append(info["contact_force"])
        d.append(np.degrees(info["delta"]))
        if term or trunc:
            break
    print(
        seed,
        f"max depth {max(depths) * 1e3:.1f} mm, end depth {depths[-1] * 1e3:.1f}, lateral {lat[-1] * 1e3:.2f} mm, "
        f"force {f[-1]:.1f} N, delta {d[-1]:.1f}, steps {t + 1}",
    )

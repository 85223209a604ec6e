"""The scripted policies' lateral admittance gain against their peak contact force, on development seeds.

Development seeds 2400-2439 (40 episodes per row, the env's defaults). Run from the repository root:
`.venv/bin/python docs/results/admittance_dev/tune.py`; its output is `tune.txt`. Each row is one scripted
policy of `pps_agents.baselines` with one lateral admittance gain (m per N per control step: how far the tip
target yields per step along the lateral contact force): success, mean peak contact force (N), the mean
largest force in the first two contact steps and after them (N), and the mean episode length (steps).
6e-5 is the gain of `stiff`, `compliant` and `switch`; 2e-4 is `early_switch`'s.
"""

import gymnasium as gym
import numpy as np
from pps_agents.scripted.insert import POLICIES, InsertScriptedPolicy

import pps_gym  # noqa: F401

SEEDS = range(2400, 2440)
GAINS = (6e-5, 1.2e-4, 2e-4, 3e-4)
CONTACT = 0.5  # N: the first contact step, as peak_limit_dev/what_if.py


def episode(env, policy: ScriptedPolicy, seed: int) -> tuple[bool, np.ndarray]:
    """One seeded episode: success, and the contact force (N) after each step."""
    obs, _ = env.reset(seed=seed)
    policy.reset(obs)
    force = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        force.append(info["contact_force"])
        if terminated or truncated:
            return bool(info["is_success"]), np.array(force)


def row(env, kind: str, gain: float) -> str:
    policy = ScriptedPolicy(kind, env, admittance=gain)
    results = []
    for seed in SEEDS:
        success, f = episode(env, policy, seed)
        t0 = int(np.argmax(f > CONTACT))
        later = f[t0 + 2 :].max() if len(f) > t0 + 2 else 0.0
        results.append((success, f.max(), f[t0 : t0 + 2].max(), later, len(f)))
    s, peak, first, after, steps = np.array(results, dtype=float).T
    return (
        f"{kind}, admittance {gain:.1e}: success {s.mean():.0%}, peak {peak.mean():.1f} N, "
        f"first two contact steps {first.mean():.1f} N, after them {after.mean():.1f} N, "
        f"length {steps.mean():.0f} steps"
    )


if __name__ == "__main__":
    env = gym.make("PPS-Insert-v0")
    for kind in POLICIES:
        for gain in GAINS:
            print(row(env, kind, gain), flush=True)

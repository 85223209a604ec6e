"""How low the shipped policy's peak contact force goes if it approaches the hole mouth slowly.

Development seeds 2300-2339 (the seeds of early_compliance.py).

Run from the repository root: `.venv/bin/python docs/results/peak_limit_dev/slow_approach.py`. A what-if, not a
policy: the shipped policy acts, except that from 6 mm above the hole mouth (info "depth" > -6 mm) its z action
(pose control: the commanded platform height's rate, 0.02 m/s at 1; negative descends) is raised to at least -c,
a descent of at most c * 20 mm/s, and, in the variants marked so, its shape action is forced to -1 there too
(early_compliance.py's best height); "no push above F" instead raises the z action to at least 0 while the
contact force exceeds F N. The scripted policies descend at 8 mm/s (c = 0.4). For each variant: success, mean
peak force (N), the largest force in the first two contact steps (N), the mean episode length (steps) and the
mean z action before the first contact.
"""

import gymnasium as gym
import numpy as np
from pps_agents.policies import make_policy

import pps_gym  # noqa: F401

SEEDS = range(2300, 2340)
CONTACT = 0.5  # N, as first_touch.py
NEAR = 0.006  # m above the hole mouth


def episode(env, policy, seed: int, cap: float | None, early: bool, push: float | None):
    """One seeded episode: success, contact force (N) and z action per step."""
    obs, info = env.reset(seed=seed)
    policy.reset(obs)
    force, z = [], []
    while True:
        action = np.array(policy(obs), dtype=np.float32)
        if info["depth"] > -NEAR:
            if cap is not None:
                action[0] = max(action[0], -cap)
            if early:
                action[3] = -1.0
        if push is not None and info["contact_force"] > push:
            action[0] = max(action[0], 0.0)
        obs, _, terminated, truncated, info = env.step(action)
        force.append(info["contact_force"])
        z.append(action[0])
        if terminated or truncated:
            return bool(info["is_success"]), np.array(force), np.array(z)


def summary(env, cap: float | None = None, early: bool = False, push: float | None = None) -> str:
    policy = make_policy("pretrained", env.unwrapped)
    rows = []
    for seed in SEEDS:
        success, f, z = episode(env, policy, seed, cap, early, push)
        t0 = int(np.argmax(f > CONTACT))
        rows.append((success, f.max(), f[t0 : t0 + 2].max(), len(f), z[:t0].mean() if t0 else np.nan))
    s, peak, first, steps, z_free = (np.array(c, dtype=float) for c in zip(*rows, strict=True))
    label = "pretrained"
    label += "" if cap is None else f", descent <= {cap * 20:g} mm/s from 6 mm"
    label += ", compliant from 6 mm" if early else ""
    label += "" if push is None else f", no push above {push:g} N"
    return (
        f"{label}: success {s.mean():.0%}, peak {peak.mean():.1f} N, first two contact steps {first.mean():.1f} N, "
        f"length {steps.mean():.0f} steps, z action before contact {np.nanmean(z_free):+.2f}"
    )


env = gym.make("PPS-Insert-v0")
variants = [{}, {"push": 8.0}, {"cap": 0.4}, {"cap": 0.2}, {"cap": 0.4, "early": True}, {"cap": 0.2, "early": True}]
for kwargs in variants:
    print(summary(env, **kwargs), flush=True)

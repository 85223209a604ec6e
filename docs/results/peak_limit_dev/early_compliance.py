"""How low the shipped policy's peak contact force goes if it turns compliant before it touches.

Development seeds 2300-2339.

Run from the repository root: `.venv/bin/python docs/results/peak_limit_dev/early_compliance.py`. A what-if, not a
policy: the shipped policy acts, except that its shape action is replaced by -1 (turn compliant at the actuator's
full speed, 2 rad/s) from the step the tip is within H mm above the hole mouth (info "depth" > -H mm); H = 0 is the
policy itself. For each H: success, mean peak force (N), the largest force in the first two contact steps (N) and
after them (N), the shape at the first contact and the mean shape before it (deg; the issue's free-space mean).
`stiff` and `compliant` are the references on the same seeds.
"""

import gymnasium as gym
import numpy as np
from pps_agents.policies import make_policy

import pps_gym  # noqa: F401

SEEDS = range(2300, 2340)
CONTACT = 0.5  # N, as first_touch.py


def episode(env, policy, seed: int, height: float | None) -> tuple[bool, np.ndarray, np.ndarray]:
    """One seeded episode: success, contact force (N) and shape (deg) per step."""
    obs, info = env.reset(seed=seed)
    policy.reset(obs)
    force, delta = [], []
    while True:
        action = np.array(policy(obs), dtype=np.float32)
        if height is not None and info["depth"] > -height:
            action[3] = -1.0
        obs, _, terminated, truncated, info = env.step(action)
        force.append(info["contact_force"])
        delta.append(np.degrees(info["delta"]))
        if terminated or truncated:
            return bool(info["is_success"]), np.array(force), np.array(delta)


def summary(env, spec: str, height: float | None) -> str:
    policy = make_policy(spec, env.unwrapped)
    rows = []
    for seed in SEEDS:
        success, f, d = episode(env, policy, seed, height)
        t0 = int(np.argmax(f > CONTACT))
        later = f[t0 + 2 :].max() if len(f) > t0 + 2 else 0.0
        rows.append((success, f.max(), f[t0 : t0 + 2].max(), later, d[t0], d[:t0].mean() if t0 else np.nan))
    s, peak, first, later, touch, free = (np.array(c, dtype=float) for c in zip(*rows, strict=True))
    label = spec if height is None else f"{spec}, compliant from {height * 1e3:.0f} mm"
    return (
        f"{label}: success {s.mean():.0%}, peak {peak.mean():.1f} N, first two contact steps {first.mean():.1f} N, "
        f"after them {later.mean():.1f} N, shape at first contact {touch.mean():.1f} deg, "
        f"before it {np.nanmean(free):.1f} deg"
    )


env = gym.make("PPS-Insert-v0")
for spec, height in [("stiff", None), ("compliant", None), ("pretrained", None)] + [
    ("pretrained", h * 1e-3) for h in (3, 6, 10, 20)
]:
    print(summary(env, spec, height), flush=True)

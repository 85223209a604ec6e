"""What would lower the shipped policy's peak contact force: the policy with its actions changed near the hole.

Development seeds 2300-2339. Run from the repository root: `.venv/bin/python docs/results/peak_limit_dev/what_if.py`
(4 min on 2026-12-17); its output is `what_if.txt`. A what-if, not a policy: the shipped policy acts, and each variant
changes its action before the step with one or more modifiers:
- "compliant from H mm": the shape action is -1 (turn compliant at the actuator's full speed, 2 rad/s) from the
  step the tip is within H mm above the hole mouth (info "depth" > -H mm);
- "descent <= c mm/s from 6 mm": from 6 mm above the mouth the z action (pose control: the commanded platform
  height's rate, 20 mm/s at 1; negative descends) is raised so that the descent is at most c mm/s. The scripted
  policies descend at 8 mm/s;
- "no push above F N": the z action is raised to at least 0 while the contact force exceeds F N.
For each variant: success, mean peak force (N), the largest force in the first two contact steps (N) and after
them (N), the shape at the first contact and the mean shape before it (deg; the issue's free-space mean), the mean
episode length (steps) and the mean z action before the first contact. `stiff` and `compliant` are the references
on the same seeds.
"""

from collections.abc import Callable

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy

import pps_gym  # noqa: F401

SEEDS = range(2300, 2340)
CONTACT = 0.5  # N, as robust_force_dev/first_touch.py
NEAR = 0.006  # m above the hole mouth
Z_RATE = 0.02  # m/s of platform height at z action 1
Z, SHAPE = 0, 3  # action indices

Modifier = Callable[[np.ndarray, dict], None]  # changes the action in place, given the last step's info


def compliant_from(height: float) -> Modifier:
    def modify(action: np.ndarray, info: dict) -> None:
        if info["depth"] > -height:
            action[SHAPE] = -1.0

    return modify


def descent_at_most(speed: float) -> Modifier:
    def modify(action: np.ndarray, info: dict) -> None:
        if info["depth"] > -NEAR:
            action[Z] = max(action[Z], -speed / Z_RATE)

    return modify


def no_push_above(force: float) -> Modifier:
    def modify(action: np.ndarray, info: dict) -> None:
        if info["contact_force"] > force:
            action[Z] = max(action[Z], 0.0)

    return modify


def episode(env, policy, seed: int, modifiers: list[Modifier]) -> tuple[bool, np.ndarray, np.ndarray, np.ndarray]:
    """One seeded episode: success, and per step the contact force (N), shape (deg) and z action."""
    obs, info = env.reset(seed=seed)
    policy.reset(obs)
    force, delta, z = [], [], []
    while True:
        action = np.array(policy(obs), dtype=np.float32)
        for modify in modifiers:
            modify(action, info)
        obs, _, terminated, truncated, info = env.step(action)
        force.append(info["contact_force"])
        delta.append(np.degrees(info["delta"]))
        z.append(action[Z])
        if terminated or truncated:
            return bool(info["is_success"]), np.array(force), np.array(delta), np.array(z)


def summary(env, label: str, spec: str, modifiers: list[Modifier]) -> str:
    policy = load_policy(spec, env.unwrapped)
    rows = []
    for seed in SEEDS:
        success, f, d, z = episode(env, policy, seed, modifiers)
        t0 = int(np.argmax(f > CONTACT))
        later = f[t0 + 2 :].max() if len(f) > t0 + 2 else 0.0
        before = (d[:t0].mean(), z[:t0].mean()) if t0 else (np.nan, np.nan)
        rows.append((success, f.max(), f[t0 : t0 + 2].max(), later, d[t0], *before, len(f)))
    s, peak, first, later, touch, free, z_free, steps = (np.array(c, dtype=float) for c in zip(*rows, strict=True))
    return (
        f"{label}: success {s.mean():.0%}, peak {peak.mean():.1f} N, first two contact steps {first.mean():.1f} N, "
        f"after them {later.mean():.1f} N, shape at first contact {touch.mean():.1f} deg, "
        f"before it {np.nanmean(free):.1f} deg, length {steps.mean():.0f} steps, "
        f"z action before contact {np.nanmean(z_free):+.2f}"
    )


VARIANTS: list[tuple[str, str, list[Modifier]]] = [
    ("stiff", "stiff", []),
    ("compliant", "compliant", []),
    ("pretrained", "pretrained", []),
    *[(f"pretrained, compliant from {h} mm", "pretrained", [compliant_from(h * 1e-3)]) for h in (3, 6, 10, 20)],
    ("pretrained, no push above 8 N", "pretrained", [no_push_above(8.0)]),
    *[(f"pretrained, descent <= {c} mm/s from 6 mm", "pretrained", [descent_at_most(c * 1e-3)]) for c in (8, 4)],
    *[
        (
            f"pretrained, descent <= {c} mm/s and compliant from 6 mm",
            "pretrained",
            [descent_at_most(c * 1e-3), compliant_from(NEAR)],
        )
        for c in (8, 4)
    ],
]

if __name__ == "__main__":
    env = gym.make("PPS-Insert-v0")
    for label, spec, modifiers in VARIANTS:
        print(summary(env, label, spec, modifiers), flush=True)

"""The scripted Insert policies' lateral admittance gain against their peak contact force, on development seeds.

Each row is one scripted policy of PPS-Insert-v0 with one lateral admittance gain (m per N per control step: how
far the tip target yields per step along the lateral contact force): success, the mean peak contact force (N),
the mean largest force in the first two contact steps and after them (N), and the mean episode length (steps).
6e-5 is the gain of ``stiff``, ``compliant`` and ``switch``; 2e-4 is ``early_switch``'s.

Run from the repository root: ``.venv/bin/python experiments/contact_model/tune_admittance.py >
experiments/contact_model/results/tune_admittance.txt`` (development seeds 2400-2439, about 2 minutes).
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np
from pps_agents.scripted.insert import POLICIES, InsertScriptedPolicy

import pps_gym  # noqa: F401  (registers the envs)

GAINS = (6e-5, 1.2e-4, 2e-4, 3e-4)  # m per N per control step
CONTACT = 0.5  # N: the first step whose contact force exceeds this is the first contact step


def episode(env: gym.Env, policy: InsertScriptedPolicy, seed: int) -> tuple[bool, np.ndarray]:
    """One seeded episode: success, and the contact force (N) after each step."""
    obs, _ = env.reset(seed=seed)
    policy.reset(obs)
    force = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        force.append(info["contact_force"])
        if terminated or truncated:
            return bool(info["is_success"]), np.array(force)


def row(env: gym.Env, kind: str, gain: float, seeds: range) -> str:
    """One policy at one gain over ``seeds``, as one line of text."""
    policy = InsertScriptedPolicy(kind, env, admittance=gain)
    results = []
    for seed in seeds:
        success, force = episode(env, policy, seed)
        first = int(np.argmax(force > CONTACT))
        later = force[first + 2 :].max() if len(force) > first + 2 else 0.0
        results.append((success, force.max(), force[first : first + 2].max(), later, len(force)))
    s, peak, touch, after, steps = np.array(results, dtype=float).T
    return (
        f"{kind}, admittance {gain:.1e}: success {s.mean():.0%}, peak {peak.mean():.1f} N, "
        f"first two contact steps {touch.mean():.1f} N, after them {after.mean():.1f} N, "
        f"length {steps.mean():.0f} steps"
    )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=2400, help="the first development seed")
    parser.add_argument("--episodes", type=int, default=40, help="episodes per row")
    parser.add_argument("--policies", nargs="+", default=list(POLICIES), choices=POLICIES)
    parser.add_argument("--gains", nargs="+", type=float, default=list(GAINS))
    args = parser.parse_args(argv)
    seeds = range(args.seed, args.seed + args.episodes)
    print(f"development seeds {seeds.start}-{seeds.stop - 1}, {args.episodes} episodes per row", flush=True)
    env = gym.make("PPS-Insert-v0")
    for kind in args.policies:
        for gain in args.gains:
            print(row(env, kind, gain, seeds), flush=True)
    env.close()


if __name__ == "__main__":
    main()

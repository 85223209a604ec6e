"""Seeded reference rollouts of PPS-Insert-v0 (observations, rewards, info values) for a regression test.

``python -m tests.envs.rollouts --write`` records them into ``tests/envs/data/insert_rollouts.npz``: only
when the env's behaviour is meant to change (say so in the commit). ``--case NAME`` records that case alone
and keeps the others as they were recorded: for a new shipped policy, ``--write --case pretrained``.
``test_insert_regression.py`` checks that the env still produces them (bit for bit on the CPU that recorded
them, to a tight tolerance on others), so refactors cannot change the task unnoticed.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np

import pps_gym  # noqa: F401

DATA = Path(__file__).resolve().parent / "data" / "insert_rollouts.npz"
INFO_FLOATS = ("contact_force", "peak_contact_force", "positioning_error", "tip_lateral_error", "depth", "delta",
               "stiffness")  # fmt: skip
INFO_BOOLS = ("is_success", "physics_ok")
#: (name, policy, control mode, seed): scripted shape policies, the shipped policy and seeded random actions
CASES = (
    ("stiff", "stiff", "actuator", 424_000),
    ("compliant", "compliant", "actuator", 424_001),
    ("switch", "switch", "actuator", 424_002),
    ("pretrained", "pretrained", "actuator", 424_003),
    ("random_actuator", "random", "actuator", 424_004),
    ("random_pose", "random", "pose", 424_005),
)


def rollout(policy: str, control_mode: str, seed: int) -> dict[str, np.ndarray]:
    """One seeded episode: per step the observation, reward, terminated, truncated and info values."""
    from pps_agents.evaluation.policies import load_policy

    env = gym.make("PPS-Insert-v0", control_mode=control_mode)
    rng = np.random.default_rng(seed)
    act = None if policy == "random" else load_policy(policy, env)
    obs, info = env.reset(seed=seed)
    if act is not None:
        act.reset(obs)
    rows: dict[str, list] = {"obs": [obs], "reward": [], "done": [], "info": []}
    while True:
        action = rng.uniform(-1, 1, 4).astype(np.float32) if act is None else act(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        rows["obs"].append(obs)
        rows["reward"].append(reward)
        rows["done"].append((terminated, truncated))
        rows["info"].append([info[k] for k in INFO_FLOATS] + [float(info[k]) for k in INFO_BOOLS])
        if terminated or truncated:
            break
    env.close()
    return {k: np.asarray(v, dtype=np.float64) for k, v in rows.items()}


def record(names: tuple[str, ...] | None = None) -> dict[str, np.ndarray]:
    """The arrays of the cases ``names`` (default: every case), keyed ``<case>/<array>``."""
    out = {}
    for name, policy, mode, seed in CASES:
        if names is None or name in names:
            for key, value in rollout(policy, mode, seed).items():
                out[f"{name}/{key}"] = value
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"record into {DATA}")
    parser.add_argument("--case", choices=[c[0] for c in CASES], help="record this case only, keep the others")
    args = parser.parse_args()
    if args.case is None:
        data = record()
    else:
        with np.load(DATA) as kept:
            data = {k: kept[k] for k in kept.files if not k.startswith(f"{args.case}/")}
        data.update(record((args.case,)))
    if args.write:
        DATA.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(DATA, **data)
        print(f"wrote {DATA} ({DATA.stat().st_size / 1e3:.0f} kB)")
    for name, *_ in CASES:
        print(name, len(data[f"{name}/reward"]), "steps")


if __name__ == "__main__":
    main()

"""Training throughput and the cost of a simulated second, as ratios measured in the same run.

Targets:

- (a) the env's real-time factor (simulated s per wall s, one process, random actions) for the default
  physics and for the earlier settings (``LEGACY_SIM_CONFIG``: 1 ms steps, 0.5 kg links), interleaved;
- (b) PPO training env steps/s (collection plus updates, ``benchmarks.profile_train``) with the default
  config's 2 worker processes against one process's env steps/s with random actions: >= 1.6x;
- (d) the same short training (a warm start of 30 demonstrations, then PPO) with today's setup and with
  the earlier one (1 ms physics, 2 envs in SB3's ``SubprocVecEnv``, 1024 steps per env and rollout,
  torch's default threads):
  the same-run ratio behind ``make train``'s speed-up (target: >= 3x);
- (c) PPS-Insert-v0 against panda-gym's ``PandaPickAndPlace-v3`` (also PyBullet and 40 ms per env
  step), random actions, one process, interleaved: >= 1.0 (stretch goal 2.0). panda-gym is optional (``.[bench]``).
"""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import yaml

import pps_gym  # noqa: F401
from pps_gym.sim import LEGACY_SIM_CONFIG, SimConfig

from .bench_env import random_actions, single_rate
from .profile_train import profile

ENV_ID = "PPS-Insert-v0"
PANDA_ID = "PandaPickAndPlace-v3"


def random_rate(env: gym.Env, n_steps: int, seed: int = 0) -> float:
    """Env steps/s of ``env`` under uniform random actions in [-1, 1]^4, resetting when an episode ends."""
    return single_rate(env, random_actions(np.random.default_rng(seed), n_steps))


def interleaved(envs: dict[str, gym.Env], n_steps: int, rounds: int) -> dict[str, list[float]]:
    """Env steps/s of each env per round, the envs measured in turn (order alternating by round)."""
    for env in envs.values():
        env.reset(seed=0)
    out: dict[str, list[float]] = {name: [] for name in envs}
    for k in range(rounds):
        for name in list(envs)[:: 1 if k % 2 == 0 else -1]:
            out[name].append(random_rate(envs[name], n_steps, seed=k))
    return out


def real_time_factors(n_steps: int = 300, rounds: int = 5) -> dict[str, float]:
    """(a): simulated seconds per wall second of the env, default physics and the earlier settings."""
    envs = {
        "default": gym.make(ENV_ID),
        "legacy": gym.make(ENV_ID, sim_config=dataclasses.asdict(LEGACY_SIM_CONFIG)),
    }
    period = envs["default"].unwrapped.dt
    rates = interleaved(envs, n_steps, rounds)
    for env in envs.values():
        env.close()
    ratios = [d / lg for d, lg in zip(rates["default"], rates["legacy"], strict=True)]
    return {
        "rtf_default": float(np.median(rates["default"])) * period,
        "rtf_legacy": float(np.median(rates["legacy"])) * period,
        "rtf_ratio": float(np.median(ratios)),
    }


def training_scaling(train_steps: int = 16384, n_steps: int = 300, rounds: int = 5) -> dict[str, float]:
    """(b): PPO training env steps/s (default config without the warm start or evaluation) against one
    process's env steps/s with random actions, measured before and after the training."""
    env = gym.make(ENV_ID)
    env.reset(seed=0)
    single = [random_rate(env, n_steps, seed=k) for k in range(rounds // 2 + 1)]
    overrides = [
        f"n_timesteps={train_steps}",
        f"eval_freq={10 * train_steps}",
        f"checkpoint_freq={10 * train_steps}",
        "pretrain=null",
    ]
    prof = profile(overrides)
    single += [random_rate(env, n_steps, seed=k) for k in range(rounds // 2 + 1, rounds + 1)]
    env.close()
    one = float(np.median(single))
    return {
        "single_steps_per_s": one,
        "train_steps_per_s": prof.train_steps_per_s,
        "train_scaling": prof.train_steps_per_s / one,
    }


def _legacy_physics_override() -> str:
    """``env_kwargs.sim_config=...``: the fields in which ``LEGACY_SIM_CONFIG`` differs from the default
    (the env sets ``substeps`` itself), as a YAML mapping."""
    legacy, default = dataclasses.asdict(LEGACY_SIM_CONFIG), dataclasses.asdict(SimConfig())
    changed = {k: v for k, v in legacy.items() if v != default[k] and k != "substeps"}
    return "env_kwargs.sim_config=" + yaml.safe_dump(changed, default_flow_style=True, width=10**6).strip()


def _torch_default_threads() -> int:
    """Torch's own default of intra-op threads (what the earlier pps-train left unset)."""
    import torch

    return int(torch.get_num_threads())


#: Torch's default thread count, read when this module is imported (before a profile sets it).
TORCH_DEFAULT_THREADS = _torch_default_threads()

#: The training setup before the throughput work: 1 ms physics, two SB3 SubprocVecEnv
#: workers, 1024 steps per env and rollout, torch's default threads.
EARLIER_TRAINING = [
    "n_envs=2",
    "vec_env=subproc",
    "hyperparameters.n_steps=1024",
    f"torch_threads={TORCH_DEFAULT_THREADS}",
    _legacy_physics_override(),
]


def versus_earlier_training(train_steps: int = 16384, demo_episodes: int = 30) -> dict[str, float]:
    """(d): training env steps/s (collection plus updates) of the default config and of the earlier setup,
    both after the same short warm start, one after the other."""
    common = [f"n_timesteps={train_steps}", f"eval_freq={10 * train_steps}", f"checkpoint_freq={10 * train_steps}"]
    common.append(f"pretrain.episodes={demo_episodes}")
    now = profile(common)
    earlier = profile([*common, *EARLIER_TRAINING])
    return {
        "now_train_steps_per_s": now.train_steps_per_s,
        "earlier_train_steps_per_s": earlier.train_steps_per_s,
        "training_speedup": now.train_steps_per_s / earlier.train_steps_per_s,
    }


def versus_panda(n_steps: int = 300, rounds: int = 5) -> dict[str, float] | None:
    """(c): PPS-Insert-v0 env steps/s over PandaPickAndPlace-v3's, one process; None without panda-gym."""
    try:
        import panda_gym  # noqa: F401
    except ImportError:
        return None
    envs = {"pps": gym.make(ENV_ID), "panda": gym.make(PANDA_ID)}
    panda_period = envs["panda"].unwrapped.sim.dt
    rates = interleaved(envs, n_steps, rounds)
    for env in envs.values():
        env.close()
    ratios = [p / q for p, q in zip(rates["pps"], rates["panda"], strict=True)]
    return {
        "pps_steps_per_s": float(np.median(rates["pps"])),
        "panda_steps_per_s": float(np.median(rates["panda"])),
        "panda_period": float(panda_period),
        "pps_over_panda": float(np.median(ratios)),
        "pps_over_panda_min": float(min(ratios)),
        "pps_over_panda_max": float(max(ratios)),
    }


def run(n_steps: int = 300, rounds: int = 5) -> dict[str, float]:
    """Measure and print the figures."""
    a = real_time_factors(n_steps, rounds)
    b = training_scaling(n_steps=n_steps, rounds=rounds)
    d = versus_earlier_training()
    c = versus_panda(n_steps, rounds)
    legacy = LEGACY_SIM_CONFIG
    print(f"training throughput; medians of {rounds} rounds")
    print(
        f"  (a) real-time factor, one process, random actions: {a['rtf_default']:.1f} (default physics) against "
        f"{a['rtf_legacy']:.1f} (dt {legacy.dt * 1e3:g} ms, {legacy.carriage_mass:g}/{legacy.constraint_link_mass:g} "
        f"kg links); ratio {a['rtf_ratio']:.2f}"
    )
    print(
        f"  (b) PPO training, default config, 2 worker processes: {b['train_steps_per_s']:,.0f} env steps/s "
        f"(collection + updates) against {b['single_steps_per_s']:,.0f} for one process: "
        f"{b['train_scaling']:.2f}x (target >= 1.6)"
    )
    print(
        f"  (d) the same short training (30-episode warm start, then PPO): {d['now_train_steps_per_s']:,.0f} env "
        f"steps/s now against {d['earlier_train_steps_per_s']:,.0f} with the earlier setup (1 ms physics, 2 "
        f"SubprocVecEnv workers, {TORCH_DEFAULT_THREADS} torch threads): {d['training_speedup']:.2f}x "
        "(target for make train: >= 3x)"
    )
    if c is None:
        print("  (c) PandaPickAndPlace-v3: skipped (pip install '.[bench]' for panda-gym)")
    else:
        print(
            f"  (c) {ENV_ID} {c['pps_steps_per_s']:,.0f} env steps/s against {PANDA_ID} "
            f"{c['panda_steps_per_s']:,.0f} ({c['panda_period'] * 1e3:g} ms per step, as ours): "
            f"{c['pps_over_panda']:.2f}x (target >= 1.0, stretch 2.0; rounds {c['pps_over_panda_min']:.2f}-"
            f"{c['pps_over_panda_max']:.2f})"
        )
    return {**a, **b, **d, **(c or {})}


if __name__ == "__main__":
    run()

# A heavier contact-force penalty for the policy shipped until 2026-12-18: PPO fine-tuning of runs/ppo_insert_robust
# (the friction fine-tune of configs/ppo_insert_robust.yaml) with reward_weights.force 1.0 instead of 0.2 (five times as
# heavy, as the from-scratch ablation configs/sweeps/scratch_force.yaml), friction still drawn from
# [0.2, 1.0]. The shipped policy's peak force comes mostly from its first touch of the fixture (the peak in the
# first two contact steps in 14 of 20 development episodes), a cost the default weight barely prices
# (0.2 x (10 N - 5 N) / 10 N per step against a success bonus of 10). `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_force.yaml`.
base: ppo_insert_robust.yaml
PPS-Insert-v0:
  n_timesteps: 300000        # fine-tuning steps
  init_from: runs/ppo_insert_robust   # the friction fine-tune of configs/ppo_insert_robust.yaml (shipped until 2026-12-18)
  env_kwargs:
    reward_weights:
      force: 1.0             # per step, minus force x (contact force - 5 N) / 10 N

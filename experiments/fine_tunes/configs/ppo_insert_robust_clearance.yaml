# Domain randomisation over the hole clearance, on top of friction: PPO fine-tuning of the policy shipped
# until 2026-12-18 (the friction fine-tune of configs/ppo_insert_robust.yaml, runs/ppo_insert_robust) with the diametral clearance
# drawn per episode from 0.2, 0.3, 0.4 and 0.5 mm (Randomisation.clearances: a hole body for each, built
# once) and the friction from [0.2, 1.0]. pps-robust's tightest clearance cell (0.2 mm) was the shipped
# policy's one miss. The hyperparameters are the base config's conservative ones. `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_clearance.yaml`.
base: ppo_insert_robust.yaml
PPS-Insert-v0:
  n_timesteps: 300000        # fine-tuning steps
  init_from: runs/ppo_insert_robust   # the friction fine-tune of configs/ppo_insert_robust.yaml (shipped until 2026-12-18)
  env_kwargs:
    randomisation:
      clearances: [2.0e-4, 3.0e-4, 4.0e-4, 5.0e-4]   # m, diametral: one hole body each, one drawn per episode

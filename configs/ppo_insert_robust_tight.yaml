# Tight clearances: the clearance fine-tune (configs/ppo_insert_robust_clearance.yaml, runs/ppo_insert_robust_clearance)
# fine-tuned again with four of the six clearances drawn at 0.3 mm or tighter (0.15-0.5 mm), friction in [0.2, 1.0].
# At 0.2 mm every policy's misses are jams: the tip 0.1-1 mm into the hole, 0.15-0.35 mm off its axis, pressing
# 10-18 N at the compliant shape until the time limit (scripted policies too: compliant 77 %, stiff 40 %, switch
# 85 % on development seeds 2200-2259). The hyperparameters are the base config's. `make train-robust-tight`.
PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 300000        # fine-tuning steps
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]     # the base policy's
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.99
  hyperparameters:
    learning_rate: 0.0001
    n_steps: 128
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    max_grad_norm: 0.5
    target_kl: 0.02
  pretrain: null
  init_from: runs/ppo_insert_robust_clearance   # make train-robust-clearance
  env_kwargs:
    randomisation:
      friction: [0.2, 1.0]
      clearances: [1.5e-4, 2.0e-4, 2.5e-4, 3.0e-4, 4.0e-4, 5.0e-4]   # m, diametral: one drawn per episode
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000          # training evaluations, on the training distribution
  checkpoint_freq: 50000

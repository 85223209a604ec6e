# A heavier contact-force penalty for the shipped policy: PPO fine-tuning of agents/pretrained (the friction
# fine-tune of configs/ppo_insert_robust.yaml) with reward_weights.force 1.0 instead of 0.2 (five times as
# heavy, as the from-scratch ablation configs/sweeps/scratch_force.yaml), friction still drawn from
# [0.2, 1.0]. The shipped policy's peak force comes mostly from its first touch of the fixture (the peak in the
# first two contact steps in 14 of 20 development episodes), a cost the default weight barely prices
# (0.2 x (10 N - 5 N) / 10 N per step against a success bonus of 10). `make train-robust-force`.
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
  init_from: pretrained     # the shipped policy: the friction fine-tune of configs/ppo_insert_robust.yaml
  env_kwargs:
    reward_weights:
      force: 1.0             # per step, minus force x (contact force - 5 N) / 10 N
    randomisation:
      friction: [0.2, 1.0]
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000          # training evaluations, on the training distribution
  checkpoint_freq: 50000

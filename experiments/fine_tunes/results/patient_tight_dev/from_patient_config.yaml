PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 300000
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.999
  hyperparameters:
    learning_rate: 0.0001
    n_steps: 128
    batch_size: 256
    n_epochs: 5
    gamma: 0.999
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    max_grad_norm: 0.5
    target_kl: 0.02
  pretrain: null
  init_from: runs/ppo_insert_robust_patient
  env_kwargs:
    randomisation:
      friction:
      - 0.2
      - 1.0
      clearances:
      - 0.00015
      - 0.0002
      - 0.00025
      - 0.0003
      - 0.0004
      - 0.0005
    reward_weights:
      peak: 8.0
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000
  critic_warmup: 25000
seed: 0

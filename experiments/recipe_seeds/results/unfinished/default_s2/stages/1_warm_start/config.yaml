PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
    log_std_init: -1.5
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
  env_kwargs:
    reward_weights:
      free_shape: 0.1
      peak: 8.0
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000
  pretrain:
    epochs: 40
    learning_rate: 0.001
    policy: switch
    episodes: 300
  init_from: null
  torch_threads: 1
  vec_env_kwargs:
    n_workers: 2
    pin_cpus: false
  curriculum: null
  residual: null
  critic_warmup: null
  schedule_min_timesteps: null
seed: 2

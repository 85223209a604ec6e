PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 409600
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
    log_std_init: -1.0
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.99
  hyperparameters:
    learning_rate: lin_3e-4
    n_steps: 128
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    max_grad_norm: 0.5
    target_kl: 0.02
  env_kwargs:
    control_mode: pose
    start_shapes:
    - 0.0349066
    - 0.0872665
    - 0.1745329
    - 0.3490659
    - 0.5235988
    - 0.7853982
    - 1.0471976
    - 1.3089969
    - 1.5707963
  vec_env: dummy
  eval_freq: 50000
  eval_episodes: 50
  eval_seed: 900000
  checkpoint_freq: 50000
  pretrain: null
  init_from: null
  torch_threads: 1
  vec_env_kwargs: null
  curriculum:
    start: 0.0
    step: 0.1
    success_threshold: 0.7
    window: 200
  residual: null
  critic_warmup: null
  schedule_min_timesteps: 1000000
seed: 8

# PPO on PPS-Insert-v0, rl-zoo3 style: one file per algorithm, keyed by env id.
# Override from the command line: pps-train --set hyperparameters.learning_rate=1e-4 --n-timesteps 500000
PPS-Insert-v0:
  n_envs: 2
  n_timesteps: 2000000
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [256, 256]
    log_std_init: -0.5
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.99
  hyperparameters:
    learning_rate: 0.0003
    n_steps: 1024
    batch_size: 256
    n_epochs: 10
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    max_grad_norm: 0.5
  env_kwargs: {}
  vec_env: subproc
  eval_freq: 20000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000

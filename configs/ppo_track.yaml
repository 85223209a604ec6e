# PPO on PPS-Track-v0 from scratch, rl-zoo3 style (keyed by env id): pps-train --config configs/ppo_track.yaml
# Not tuned: these are SB3's usual PPO settings on this project's vector env; no run to convergence has
# been made with them (the docs' tasks page says what was measured).
PPS-Track-v0:
  n_envs: 16
  n_timesteps: 500000
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]
    log_std_init: -1.0
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.99
  hyperparameters:
    learning_rate: 0.0003
    n_steps: 128
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    max_grad_norm: 0.5
    target_kl: 0.02
  pretrain: null
  env_kwargs: {}
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000

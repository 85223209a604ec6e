# rl-zoo3 hyperparameters for PPS-Insert-v0, derived from configs/ppo_insert.yaml by
# `python -m pps_agents.zoo config` (a test keeps them equal). PPO from scratch: the zoo has no
# warm start. Train: python -m rl_zoo3.train --algo ppo --env PPS-Insert-v0 --gym-packages pps_gym \
#   -conf configs/rl_zoo3/ppo.yml
PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=0.99)
  policy_kwargs:
    net_arch:
    - 128
    - 128
    log_std_init: -1.5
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

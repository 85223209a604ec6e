# The clearance fine-tune (configs/ppo_insert_robust_clearance.yaml) with a price on the episode's peak contact
# force: PPO fine-tuning of agents/pretrained with the clearance drawn from 0.2-0.5 mm, friction from
# [0.2, 1.0] and reward_weights.peak 4.0 (minus 4 x (peak - 5 N) / 10 N per episode, paid as the peak rises:
# 2.0 for a 10 N touch, against the success bonus of 10). The shipped policy's peak is mostly its first
# touch, which it makes while still turning to the compliant shape (14 deg on average in development
# episodes); the per-step force penalty five times as heavy (configs/ppo_insert_robust_force.yaml) barely
# lowered it. The one change from the clearance fine-tune is the peak weight. `make train-robust-peak`.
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
      peak: 4.0              # minus 4 x the rise of the episode's peak force above 5 N, / 10 N
    randomisation:
      friction: [0.2, 1.0]
      clearances: [2.0e-4, 3.0e-4, 4.0e-4, 5.0e-4]   # m, diametral: one hole body each, one drawn per episode
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000          # training evaluations, on the training distribution
  checkpoint_freq: 50000

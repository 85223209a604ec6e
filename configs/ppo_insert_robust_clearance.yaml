# Domain randomisation over the hole clearance, on top of friction: PPO fine-tuning of the shipped policy
# (agents/pretrained: the friction fine-tune of configs/ppo_insert_robust.yaml) with the diametral clearance
# drawn per episode from 0.2, 0.3, 0.4 and 0.5 mm (Randomisation.clearances: a hole body for each, built
# once) and the friction from [0.2, 1.0]. pps-robust's tightest clearance cell (0.2 mm) was the shipped
# policy's one miss. The hyperparameters are the base config's conservative ones. `make train-robust-clearance`.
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
    randomisation:
      friction: [0.2, 1.0]
      clearances: [2.0e-4, 3.0e-4, 4.0e-4, 5.0e-4]   # m, diametral: one hole body each, one drawn per episode
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000          # training evaluations, on the training distribution
  checkpoint_freq: 50000

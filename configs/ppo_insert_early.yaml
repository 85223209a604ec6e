# The warm start from `early_switch` instead of `switch`: the base config (configs/ppo_insert.yaml) with the
# behaviour-cloning demonstrations of the scripted policy that turns compliant before the peg touches and
# yields sideways 3.3 times as readily (pps_agents.baselines), and the peg-hole friction drawn per episode
# from [0.2, 1.0] from the start (the shipped policy got it from a fine-tuning run). `make train-early`.
PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 1000000       # environment steps in all, demonstrations included
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]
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
  pretrain:                  # null for PPO from scratch
    policy: early_switch
    episodes: 300
    epochs: 40
    learning_rate: 0.001
  env_kwargs:
    randomisation:
      friction: [0.2, 1.0]
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000

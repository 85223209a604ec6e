# PPO on PPS-Insert-v0, rl-zoo3 style: one file per algorithm, keyed by env id.
# Override from the command line: pps-train --set hyperparameters.learning_rate=1e-4 --n-timesteps 500000
# A behaviour-cloning warm start from the scripted `switch` policy, then PPO with conservative steps (small
# learning rate, clip range and exploration noise, so that the first updates do not undo the warm start).
# It is the first stage of the shipped policy's recipe (configs/ppo_insert_recipe.yaml, `make train`).
# Collection: 16 envs in 2 worker processes (pps_agents.ppo.vec_env.PinnedSubprocVecEnv: 8 envs each, pinned one
# per CPU), 128 steps each per rollout (2048 per update).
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
    policy: switch
    episodes: 300
    epochs: 40
    learning_rate: 0.001
  env_kwargs: {}
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000

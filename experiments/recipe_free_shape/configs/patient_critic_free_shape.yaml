# The recipe's third stage (patient_critic, configs/ppo_insert_recipe.yaml) with each free-space step away
# from the star shape priced (reward_weights.free_shape 0.2), run alone from a recipe run's second stage:
#   pps-train --config experiments/recipe_free_shape/configs/patient_critic_free_shape.yaml --seed S \
#     --set init_from=RUN/stages/2_friction
PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 450000
  policy: AsymmetricMlpPolicy
  policy_kwargs:
    net_arch: [128, 128]
    log_std_init: -1.5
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
  env_kwargs:
    randomisation:
      friction: [0.2, 1.0]
    reward_weights:
      peak: 8.0
      free_shape: 0.2
    critic_observation: true
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000
  checkpoint_freq: 50000
  pretrain: null
  critic_warmup: 50000

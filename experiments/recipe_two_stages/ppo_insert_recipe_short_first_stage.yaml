# The shipped recipe (configs/ppo_insert_recipe.yaml) with its first stage cut from 1 000 000 to 520 000 env steps
# (demonstrations included: 244 PPO updates instead of 479), its two fine-tunes as they are; about 1 470 000 env
# steps in all, against the recipe's 1 950 000.
base: ../../configs/ppo_insert.yaml
PPS-Insert-v0:
  stages:
    - name: warm_start
      n_timesteps: 520000
      env_kwargs:
        reward_weights:
          free_shape: 0.1
          peak: 8.0
    - name: friction
      n_timesteps: 500000
      env_kwargs:
        randomisation:
          friction: [0.2, 1.0]
    - name: patient_critic
      n_timesteps: 450000
      policy: AsymmetricMlpPolicy
      critic_warmup: 50000
      normalize:
        gamma: 0.999
      hyperparameters:
        gamma: 0.999
      env_kwargs:
        critic_observation: true

# The shipped recipe (configs/ppo_insert_recipe.yaml) with its two fine-tunes merged into one: the friction
# range of the second stage and the discount and asymmetric critic of the third, together from the policy of the
# first stage, for 500 000 env steps; 1 500 000 env steps in all, against the recipe's 1 950 000.
base: ../../configs/ppo_insert.yaml
PPS-Insert-v0:
  stages:
    - name: warm_start
      env_kwargs:
        reward_weights:
          free_shape: 0.1
          peak: 8.0
    - name: friction_patient_critic
      n_timesteps: 500000
      policy: AsymmetricMlpPolicy
      critic_warmup: 50000
      normalize:
        gamma: 0.999
      hyperparameters:
        gamma: 0.999
      env_kwargs:
        randomisation:
          friction: [0.2, 1.0]
        critic_observation: true

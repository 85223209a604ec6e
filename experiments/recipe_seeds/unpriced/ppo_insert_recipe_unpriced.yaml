# The shipped recipe as it was until the prices moved into its first stage (configs/ppo_insert_recipe.yaml now):
# the same three stages, with the peak force priced in the last stage only and the free-space shape not at all.
# Its seeds 1-2 left the star shape early in free space (experiments/recipe_seeds/README.md); the study of why
# is experiments/recipe_free_shape. Kept so that the sweeps of both studies still name what they trained.
base: ../../../configs/ppo_insert.yaml
PPS-Insert-v0:
  stages:
    - name: warm_start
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
        reward_weights:
          peak: 8.0
        critic_observation: true

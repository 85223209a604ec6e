# The earlier recipe (../recipe_seeds/unpriced/ppo_insert_recipe_unpriced.yaml) with every stage's free-space
# steps priced by how far the shape is from the star shape (reward_weights.free_shape 0.2, PPS-Insert-v0's
# RewardWeights), over training seeds 0-2, one trial at a time on both CPUs; each final policy and the scripted
# policies on the 200 held-out episodes 5900000-5900199, a block no development looked at.
#   pps-sweep experiments/recipe_free_shape/sweep.yaml --out out/recipe_free_shape \
#     --records experiments/recipe_free_shape/results
base_config: ../recipe_seeds/unpriced/ppo_insert_recipe_unpriced.yaml
seeds: [0, 1, 2]
variants:
  free_shape:
    env_kwargs.reward_weights.free_shape: 0.2
cpus_per_trial: 2
max_failures: 2
evaluation: {episodes: 200, seed: 5900000}

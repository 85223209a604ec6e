# The shipped recipe (configs/ppo_insert_recipe.yaml) with both prices in every stage from the first PPO step:
# free-space steps priced by how far the shape is from the star shape at half the first probe's weight
# (reward_weights.free_shape 0.1) and the episode's peak contact force priced as the last stage prices it
# (reward_weights.peak 8.0), so that both pulls act while the switch is formed. Training seeds 0-2, one trial at
# a time on both CPUs; each final policy and the scripted policies on the 200 held-out episodes 6100000-6100199,
# a block no development looked at.
#   pps-sweep experiments/recipe_free_shape/sweep_with_peak.yaml --out out/recipe_free_shape_peak \
#     --records experiments/recipe_free_shape/results/with_peak
base_config: ppo_insert_recipe.yaml
seeds: [0, 1, 2]
variants:
  free_shape_and_peak:
    env_kwargs.reward_weights.free_shape: 0.1
    env_kwargs.reward_weights.peak: 8.0
cpus_per_trial: 2
max_failures: 2
evaluation: {episodes: 200, seed: 6100000}

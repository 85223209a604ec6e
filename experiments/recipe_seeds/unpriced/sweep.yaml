# The earlier recipe (ppo_insert_recipe_unpriced.yaml, beside this file) over training seeds 0-2, one trial at a
# time on both CPUs, each final policy and the scripted policies on the 200 held-out episodes 5800000-5800199.
#   pps-sweep experiments/recipe_seeds/unpriced/sweep.yaml --out out/sweep_seeds_unpriced \
#     --records experiments/recipe_seeds/unpriced/results
base_config: ppo_insert_recipe_unpriced.yaml
seeds: [0, 1, 2]
cpus_per_trial: 2
max_failures: 2
evaluation: {episodes: 200, seed: 5800000}

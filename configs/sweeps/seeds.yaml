# The shipped policy's recipe (configs/ppo_insert_recipe.yaml, three stages, 1 950 000 env steps) over training
# seeds 0-2, one trial at a time on both CPUs (about an hour each here), each final policy and the scripted
# policies evaluated on the 200 held-out episodes 6600000-6600199. The shipped policy is seed 0's (`make ship`).
#   pps-sweep configs/sweeps/seeds.yaml --out out/sweep_seeds --records experiments/recipe_seeds/results
#   (make sweep-seeds; the kept records of finished trials are restored first, so only missing trials train)
base_config: ppo_insert_recipe.yaml
seeds: [0, 1, 2]
cpus_per_trial: 2
max_failures: 2
evaluation: {episodes: 200, seed: 6600000}

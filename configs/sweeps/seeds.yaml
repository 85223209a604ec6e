# The shipped policy's recipe (configs/ppo_insert_recipe.yaml, three stages, 1 950 000 env steps) over training
# seeds 0-2, one trial at a time on both CPUs (about 45 min each here), each final policy and the scripted policies
# evaluated on the 200 held-out episodes 5800000-5800199. The shipped policy is seed 0's (`make ship`).
#   pps-sweep configs/sweeps/seeds.yaml --out out/sweep_seeds        (make sweep-seeds)
base_config: ppo_insert_recipe.yaml
seeds: [0, 1, 2]
cpus_per_trial: 2
max_failures: 2
evaluation: {episodes: 200, seed: 5800000}

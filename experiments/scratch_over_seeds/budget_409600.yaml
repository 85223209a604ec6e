# PPO from scratch (configs/ppo_insert_scratch.yaml) at a shorter budget, 409 600 env steps (the linear
# learning-rate decay then reaches 0 at 409 600), over training seeds 3-8, none of them used by the project before.
# The final evaluation is on block 5700000-5700199, the block of the 1 M sweep over the same seeds (sweep_1m.yaml).
#   pps-sweep experiments/scratch_over_seeds/budget_409600.yaml --out out/scratch_budget_409600
base_config: ppo_insert_scratch.yaml
n_timesteps: 409600
seeds: [3, 4, 5, 6, 7, 8]
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 5700000}

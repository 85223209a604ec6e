# PPO from scratch (configs/ppo_insert_scratch.yaml) at a shorter budget, 409 600 env steps, over training seeds
# 3-8 (none used by the project before), two ways:
#   decay_over_budget: lin_3e-4 falls to 0 over the 409 600 steps (rl-zoo3's lin_, the config before it had
#     schedule_min_timesteps; these trials ran under the name "default" and their records were renamed);
#   default: the config as shipped, whose schedule_min_timesteps 1000000 makes the run the first 409 600 steps
#     of the 1 M schedule.
# The final evaluation is on block 5700000-5700199, the block of the 1 M sweep over the same seeds (sweep_1m.yaml).
#   pps-sweep experiments/scratch_over_seeds/budget_409600.yaml --out out/scratch_budget_409600
base_config: ppo_insert_scratch.yaml
n_timesteps: 409600
seeds: [3, 4, 5, 6, 7, 8]
variants:
  decay_over_budget: {schedule_min_timesteps: null}
  default: {}
baseline: decay_over_budget
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 5700000}

# PPO from scratch (configs/ppo_insert_scratch.yaml) at its budget of 1 M env steps over eight training seeds,
# 3-10: the config was developed on seeds 0-2; of these, only seed 5 had been trained before, once by hand, and
# evaluated on other episodes.
# The final evaluation is on block 5700000-5700199, used by no other figure.
#   pps-sweep experiments/scratch_over_seeds/sweep_1m.yaml --out out/scratch_1m
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [3, 4, 5, 6, 7, 8, 9, 10]
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 5700000}

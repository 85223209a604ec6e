# Ablation: the behaviour-cloning warm start on and off, 5 training seeds each, 1 M env steps per trial.
#   pps-sweep configs/sweeps/warm_start.yaml --out out/sweep_warm_start
base_config: ppo_insert.yaml
n_timesteps: 1000000
seeds: [0, 1, 2, 3, 4]
variants:
  warm_start: {}                 # the default config
  from_scratch: {pretrain: null} # PPO from a random policy, the same hyperparameters
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3100000}
baseline: warm_start

# The default config (configs/ppo_insert.yaml: warm start + PPO, 1 M env steps) over 5 training seeds.
#   pps-sweep configs/sweeps/seeds.yaml --out out/sweep_seeds      (see the README for the run time)
# One CPU per trial: two trials at a time on a 2-core machine, each stepping its 16 envs in its own
# process (more throughput than one trial on both cores: benchmarks/bench_sweep.py).
base_config: ppo_insert.yaml
n_timesteps: 1000000
seeds: [0, 1, 2, 3, 4]
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3000000}   # held-out seeds, used by no other sweep or figure
baseline: default

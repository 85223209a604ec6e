# Ablation of the from-scratch config (configs/ppo_insert_scratch.yaml): the success-driven curriculum off,
# at the same budget (1 M env steps) as configs/sweeps/scratch_seeds.yaml (the full config, seeds 0-2),
# evaluated on the held-out episodes on which those policies were re-evaluated
# (pps-eval out/sweep_scratch_seeds/runs/default_s0 ... --episodes 200 --seed 3500000).
#   pps-sweep configs/sweeps/scratch_ablation.yaml --out out/sweep_scratch_ablation
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1]
variants:
  no_curriculum: {curriculum: null}   # the full task from the first step
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3500000}   # the held-out seeds of configs/sweeps/scratch_target.yaml
baseline: no_curriculum

# Ablation of the curriculum: the from-scratch config (configs/ppo_insert_scratch.yaml, with its start shapes)
# with the success-driven curriculum off, so that training runs the full task from the first step, at the same
# budget (1 M env steps) as configs/sweeps/scratch_start_shape.yaml (the full config, seeds 0-2), evaluated on
# the same held-out episodes.
#   pps-sweep configs/sweeps/scratch_ablation.yaml --out out/sweep_scratch_ablation
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1]
variants:
  no_curriculum: {curriculum: null}   # the full task from the first step
cpus_per_trial: 1          # both trials side by side, each stepping its envs in-process (288 env steps/s on 2026-12-17, against 477 for one trial alone on both cores)
max_failures: 2
evaluation: {episodes: 200, seed: 4000000}   # the held-out seeds of configs/sweeps/scratch_start_shape.yaml
baseline: no_curriculum

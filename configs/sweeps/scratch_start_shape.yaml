# Ablation of shape exploration: PPO from scratch on PPS-Insert-v0 (configs/ppo_insert_scratch.yaml: pose
# control, success-driven curriculum, linear learning-rate decay, no demonstrations, shape rates) with every
# training episode starting at one of nine shapes from 2 to 90 deg, drawn uniformly (env_kwargs.start_shapes,
# rad: 2, 5, 10, 20, 30, 45, 60, 75, 90 deg), instead of at the star shape (60 deg), so that every seed
# meets contact at compliant shapes early; the training evaluations and the final evaluation start at 60 deg,
# as the task does. Three training seeds at 1 M env steps; the final policies are evaluated on a fresh
# held-out block.
#   pps-sweep configs/sweeps/scratch_start_shape.yaml --out out/sweep_scratch_start_shape   (see the README)
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1, 2]
variants:
  start_shapes:
    env_kwargs.start_shapes: [0.0349066, 0.0872665, 0.1745329, 0.3490659, 0.5235988, 0.7853982, 1.0471976, 1.3089969, 1.5707963]
cpus_per_trial: 2          # one trial at a time on both cores (a pinned vec env): 477 env steps/s on 2026-12-17, against 288 with 1 CPU (envs in-process)
max_failures: 2
evaluation: {episodes: 200, seed: 4000000}   # held-out seeds, used by no other sweep or figure
baseline: start_shapes

# Ablation of the shape action: PPO from scratch on PPS-Insert-v0 (configs/ppo_insert_scratch.yaml: pose
# control, success-driven curriculum, linear learning-rate decay, no demonstrations) with the shape action
# naming the shape to reach (shape_action: target, as VICES' gains-as-actions) instead of its rate, over
# three training seeds at 1 M env steps; the final policies are evaluated on held-out seeds. Measured
# 2026-12-15: worse than the rate (README), so the config keeps the rate.
#   pps-sweep configs/sweeps/scratch_target.yaml --out out/sweep_scratch_target   (see the README for the run time)
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1, 2]
variants:
  shape_target: {env_kwargs.shape_action: target, env_kwargs.start_shapes: null}   # at 60 deg, as then
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3500000}   # held-out seeds, shared only with the ablations of this config
baseline: shape_target

# Ablation of pose control at the full budget: the from-scratch config (configs/ppo_insert_scratch.yaml, with
# its curriculum and start shapes) in actuator control (each action moves one actuator's target; descending
# needs all three together) instead of pose control, for 1 M env steps like configs/sweeps/scratch_start_shape.yaml
# (the full config, seeds 0-2), evaluated on the same held-out episodes. The 300 000-step version is
# configs/sweeps/scratch_pose_ablation.yaml.
#   pps-sweep configs/sweeps/scratch_pose_ablation_1m.yaml --out out/sweep_scratch_pose_ablation_1m
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1]
variants:
  actuator_control: {env_kwargs.control_mode: actuator}
cpus_per_trial: 2          # one trial at a time on both cores (a pinned vec env), faster than two side by side
max_failures: 2
evaluation: {episodes: 200, seed: 4000000}   # the held-out seeds of configs/sweeps/scratch_start_shape.yaml
baseline: actuator_control

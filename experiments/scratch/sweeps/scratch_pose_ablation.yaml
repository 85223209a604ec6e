# Ablation of pose control at a reduced budget: the from-scratch config (configs/ppo_insert_scratch.yaml, with
# its curriculum and start shapes) in actuator control (each action moves one actuator's target; descending
# needs all three together) instead of pose control, for 300 000 env steps, where the config's three seeds
# were at 84-88 % in their training evaluations. Its learning rate decays to 0 over the 300 000 steps (the
# config's is still at 70 % there), which favours the ablation. The comparison is the config's own 300 000-step
# checkpoints on the same held-out episodes:
#   pps-sweep configs/sweeps/scratch_pose_ablation.yaml --out out/sweep_scratch_pose_ablation
#   pps-eval out/sweep_scratch_start_shape/runs/start_shapes_s{0,1,2}@300000 --episodes 200 --seed 4200000
base_config: ppo_insert_scratch.yaml
n_timesteps: 300000
seeds: [0, 1]
variants:
  actuator_control: {env_kwargs.control_mode: actuator}
cpus_per_trial: 2          # one trial at a time on both cores (a pinned vec env), faster than two side by side
max_failures: 2
evaluation: {episodes: 200, seed: 4200000}   # held-out seeds, used for nothing else
baseline: actuator_control

# The start-shape and pose-control ablations (configs/sweeps/scratch_seeds.yaml and
# scratch_pose_ablation_1m.yaml) re-run with the contact fix of 2026-12-18 (SimConfig.contact_breaking_threshold
# 0.2 mm), one training seed each, at the config's budget of 1 M env steps, on a fresh held-out block: does
# each piece still buy what it bought with the stale contacts? The config itself (scratch_start_shape.yaml,
# seeds 0-2, with the fix) is evaluated on the same block with pps-eval (see the README).
#   pps-sweep configs/sweeps/scratch_pieces_fix.yaml --out out/sweep_scratch_pieces_fix
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0]
variants:
  at_60deg: {env_kwargs.start_shapes: null}            # every training episode at 60 deg: no start shapes
  actuator_control: {env_kwargs.control_mode: actuator}  # each action moves one actuator: no pose control
cpus_per_trial: 2          # one trial at a time on both cores (a pinned vec env)
max_failures: 2
evaluation: {episodes: 200, seed: 5200000}   # fresh on 2026-12-18
baseline: at_60deg

# The from-scratch config over three training seeds: PPO on PPS-Insert-v0 (configs/ppo_insert_scratch.yaml:
# pose control, success-driven curriculum, linear learning-rate decay, no demonstrations, shape rates), every
# training episode starting at one of nine shapes from 2 to 90 deg (env_kwargs.start_shapes); the training
# evaluations and the final evaluation start at 60 deg, as the task does. Three training seeds at the config's
# budget of 1 M env steps; the final policies are evaluated on a fresh held-out block. Also the ablation of
# the start shapes: configs/sweeps/scratch_seeds.yaml is the same config with every episode starting at 60 deg
# (run 2026-12-15 and 2026-12-17, see the README). Run on 2026-12-17 with the contact breaking threshold
# before the contact fix, again on 2026-12-18 with it.
#   pps-sweep configs/sweeps/scratch_start_shape.yaml --out out/sweep_scratch_start_shape   (see the README)
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1, 2]
variants:
  start_shapes: {}         # the config as it is
cpus_per_trial: 2          # one trial at a time on both cores (a pinned vec env): 477 env steps/s on 2026-12-17, against 288 with 1 CPU (envs in-process)
max_failures: 2
evaluation: {episodes: 200, seed: 4800000}   # held-out seeds, fresh on 2026-12-18 (the run of 2026-12-17, with the stale
                                             # contacts, used 4000000, shared with scratch_ablation.yaml)
baseline: start_shapes

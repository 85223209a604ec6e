# Ablation of the force penalty: PPO from scratch on PPS-Insert-v0 (configs/ppo_insert_scratch.yaml: pose
# control, success-driven curriculum, linear learning-rate decay, no demonstrations, shape rates) with the
# contact-force term five times as heavy (reward_weights.force 1.0 instead of 0.2: minus 1 per step per 10 N
# above 5 N), over three training seeds at 1 M env steps; the final policies are evaluated on the held-out
# seeds of the other ablations of this config, so that the rate policies of scratch_seeds.yaml can be
# re-evaluated on the same episodes.
#   pps-sweep configs/sweeps/scratch_force.yaml --out out/sweep_scratch_force   (see the README for the run time)
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1, 2]
variants:
  force_1: {env_kwargs.reward_weights: {force: 1.0}, env_kwargs.start_shapes: null}   # at 60 deg, as then
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3500000}   # held-out seeds, shared only with the ablations of this config
baseline: force_1

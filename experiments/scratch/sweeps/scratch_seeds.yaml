# PPO from scratch on PPS-Insert-v0 (configs/ppo_insert_scratch.yaml: pose control, success-driven
# curriculum, linear learning-rate decay, no demonstrations) over three training seeds at the config's budget
# of 1 M env steps, with the final evaluation of each final policy on held-out seeds.
#   pps-sweep configs/sweeps/scratch_seeds.yaml --out out/sweep_scratch_seeds   (see the README for the run time)
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0, 1, 2]
variants:
  default: {env_kwargs.start_shapes: null}   # every episode at 60 deg, as the config was then
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3300000}   # held-out seeds, used by no other sweep or figure
baseline: default

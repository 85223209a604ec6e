# PPO from scratch on PPS-Insert-v0 (configs/ppo_insert_scratch.yaml: pose control, success-driven
# curriculum, no demonstrations) over training seeds, with the final evaluation on held-out seeds.
#   pps-sweep configs/sweeps/scratch.yaml --out out/sweep_scratch      (see the README for the run time)
# The first from-scratch results (2026-12-15, seeds 1-2): a constant learning rate and 20 training-evaluation
# episodes, which the config has since replaced with lin_3e-4 and 50 (configs/sweeps/scratch_seeds.yaml).
base_config: ppo_insert_scratch.yaml
n_timesteps: 800000
seeds: [1, 2]
variants:
  default: {hyperparameters.learning_rate: 0.0003, eval_episodes: 20, env_kwargs.start_shapes: null}   # every episode at 60 deg, as then
cpus_per_trial: 1
max_failures: 2
evaluation: {episodes: 200, seed: 3200000}   # held-out seeds, used by no other sweep or figure
baseline: default

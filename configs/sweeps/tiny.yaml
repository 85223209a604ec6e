# A tiny sweep for trying pps-sweep out (and the tests' shape): 2 trials of 3000 env steps, about 1 min.
base_config: ppo_insert.yaml
n_timesteps: 3000
seeds: [0, 1]
variants:
  default:
    pretrain: {policy: switch, episodes: 4, epochs: 1, learning_rate: 0.001}
    eval_freq: 1024
    eval_episodes: 2
    n_envs: 2
    hyperparameters.n_steps: 256
    hyperparameters.batch_size: 128
    hyperparameters.n_epochs: 1
cpus_per_trial: 1
max_failures: 1
evaluation: {episodes: 4, seed: 3000000}
baseline: default

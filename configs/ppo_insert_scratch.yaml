# PPO on PPS-Insert-v0 from scratch (no demonstrations, no scripted actions), in pose control (actions move
# the commanded z, psi, theta: one action descends), with a success-driven curriculum
# (pps_agents.ppo.callbacks.CurriculumCallback): training starts with the hole straight below the tip and a
# success depth of 2 mm, and each stage (+0.1) widens the hole's offsets, tilt, estimate noise and
# disturbances and deepens the success depth towards 15 mm, whenever 70 % of the last 200 training
# episodes succeed; evaluation always runs the full task. Every training episode starts at one of nine
# shapes from 2 to 90 deg, drawn uniformly (env_kwargs.start_shapes, rad: 2, 5, 10, 20, 30, 45, 60, 75,
# 90 deg), so that every seed meets contact at compliant shapes early; the training evaluations start at
# 60 deg, as the task does. The learning rate decays linearly to 0 (rl-zoo3's lin_3e-4) over at least
# 1 M env steps (schedule_min_timesteps): a shorter --n-timesteps trains the first part of the 1 M schedule
# instead of decaying faster, which at 409 600 steps left one seed of six too little learning after the
# curriculum to switch (mean peak force IQM 13.5 N over seeds 3-8; with the floor 6 of 6 switch, 11.7 N).
# 409 600 is about the shortest budget at which every seed tried switches, with no margin; at the config's
# 1 M steps 8 of 8 switch (9.47 N) (experiments/scratch_over_seeds/).
# The training evaluations (50 episodes) pick nothing. How it does over training seeds: experiments/scratch/,
# experiments/scratch_over_seeds/.
PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 1000000
  schedule_min_timesteps: 1000000
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]
    log_std_init: -1.0
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.99
  hyperparameters:
    learning_rate: lin_3e-4
    n_steps: 128
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    max_grad_norm: 0.5
    target_kl: 0.02
  pretrain: null
  curriculum:
    start: 0.0
    step: 0.1
    success_threshold: 0.7
    window: 200
  env_kwargs:
    control_mode: pose
    start_shapes: [0.0349066, 0.0872665, 0.1745329, 0.3490659, 0.5235988, 0.7853982, 1.0471976, 1.3089969, 1.5707963]
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 50
  eval_seed: 900000
  checkpoint_freq: 50000

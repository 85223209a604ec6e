# Domain randomisation over friction for the shipped policy: PPO fine-tuning of the warm-started policy
# (`make train`, configs/ppo_insert.yaml, in runs/ppo_insert) on PPS-Insert-v0 with the peg-hole friction
# drawn per episode from [0.2, 1.0] instead of the default [0.2, 0.4]. At high friction that policy stops
# short of the success depth (it commands the depth that is enough at the default friction; the springs
# hold the peg back), so pps-robust's friction cells were its largest miss. `init_from` starts from the
# base policy's parameters (its exploration noise too) and normalisation; the hyperparameters are the base
# config's conservative ones. `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust.yaml` (shipped until 2026-12-18).
PPS-Insert-v0:
  n_envs: 16
  n_timesteps: 500000        # fine-tuning steps
  policy: MlpPolicy
  policy_kwargs:
    net_arch: [128, 128]     # the base policy's
  normalize:
    norm_obs: true
    norm_reward: true
    clip_obs: 10.0
    gamma: 0.99
  hyperparameters:
    learning_rate: 0.0001
    n_steps: 128
    batch_size: 256
    n_epochs: 5
    gamma: 0.99
    gae_lambda: 0.95
    clip_range: 0.1
    ent_coef: 0.0
    max_grad_norm: 0.5
    target_kl: 0.02
  pretrain: null
  init_from: runs/ppo_insert
  env_kwargs:
    randomisation:
      friction: [0.2, 1.0]
  vec_env: pinned
  eval_freq: 50000
  eval_episodes: 20
  eval_seed: 900000          # training evaluations, on the training distribution
  checkpoint_freq: 50000

env_id: PPS-Insert-v0
seed: 2
stages:
- name: warm_start
  folder: stages/1_warm_start
  config:
    n_envs: 16
    n_timesteps: 1000000
    policy: MlpPolicy
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -1.5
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
    env_kwargs:
      reward_weights:
        free_shape: 0.1
        peak: 8.0
    vec_env: pinned
    eval_freq: 50000
    eval_episodes: 20
    eval_seed: 900000
    checkpoint_freq: 50000
    pretrain:
      epochs: 40
      learning_rate: 0.001
      policy: switch
      episodes: 300
    init_from: null
    torch_threads: 1
    vec_env_kwargs:
      n_workers: 2
      pin_cpus: false
    curriculum: null
    residual: null
    critic_warmup: null
    schedule_min_timesteps: null
  seconds: 1707.7
  finished: true
  env_steps: 1000968
- name: friction
  folder: stages/2_friction
  config:
    n_envs: 16
    n_timesteps: 500000
    policy: MlpPolicy
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -1.5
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
    env_kwargs:
      reward_weights:
        free_shape: 0.1
        peak: 8.0
      randomisation:
        friction:
        - 0.2
        - 1.0
    vec_env: pinned
    eval_freq: 50000
    eval_episodes: 20
    eval_seed: 900000
    checkpoint_freq: 50000
    pretrain: null
    init_from: null
    torch_threads: 1
    vec_env_kwargs:
      n_workers: 2
      pin_cpus: false
    curriculum: null
    residual: null
    critic_warmup: null
    schedule_min_timesteps: null
  seconds: 884.1
  finished: true
  env_steps: 1502728
- name: patient_critic
  folder: stages/3_patient_critic
  config:
    n_envs: 16
    n_timesteps: 450000
    policy: AsymmetricMlpPolicy
    policy_kwargs:
      net_arch:
      - 128
      - 128
      log_std_init: -1.5
    normalize:
      norm_obs: true
      norm_reward: true
      clip_obs: 10.0
      gamma: 0.999
    hyperparameters:
      learning_rate: 0.0001
      n_steps: 128
      batch_size: 256
      n_epochs: 5
      gamma: 0.999
      gae_lambda: 0.95
      clip_range: 0.1
      ent_coef: 0.0
      max_grad_norm: 0.5
      target_kl: 0.02
    env_kwargs:
      reward_weights:
        free_shape: 0.1
        peak: 8.0
      randomisation:
        friction:
        - 0.2
        - 1.0
      critic_observation: true
    vec_env: pinned
    eval_freq: 50000
    eval_episodes: 20
    eval_seed: 900000
    checkpoint_freq: 50000
    pretrain: null
    init_from: null
    torch_threads: 1
    vec_env_kwargs:
      n_workers: 2
      pin_cpus: false
    curriculum: null
    residual: null
    critic_warmup: 50000
    schedule_min_timesteps: null
  seconds: 796.5
  finished: true
  env_steps: 1953288

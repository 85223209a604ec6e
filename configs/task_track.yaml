# PPS-Track-v0 settings; load with pps_gym.envs.load_env_config and pass as gym.make kwargs.
# Units: metres, radians, newtons. Every key is validated; unknown keys are an error.
env_id: PPS-Track-v0
env_kwargs:
  control_mode: actuator     # actuator | pose
  fixed_shape: null          # rad, or null to let the agent drive the shape
  success_error: 0.007       # m: largest RMS tool pose error of a success
  randomisation:
    feed_depth: [0.008, 0.016]
    tilt: 0.026180           # 1.5 deg
    load_force: 6.0
    load_period: 0.4
    load_point: 0.5
    ft_noise_force: 0.2
    ft_noise_torque: 0.01
  reward_weights:
    tracking: 1.0
    error_scale: 0.001
    lost_error: 0.02
    failure: 10.0
    action: 0.01

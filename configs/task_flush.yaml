# PPS-Flush-v0 settings; load with pps_gym.envs.load_env_config and pass as gym.make kwargs.
# Units: metres, radians, newtons. Every key is validated; unknown keys are an error.
env_id: PPS-Flush-v0
env_kwargs:
  control_mode: actuator     # actuator | pose
  fixed_shape: null          # rad, or null to let the agent drive the shape
  damage_force: 100.0        # N
  randomisation:
    plate_tilt: 0.052360     # 3 deg
    start_gap: [0.004, 0.008]
    friction: [0.2, 0.4]
    tilt_noise: 0.026180     # 1.5 deg: the estimate's error is uniform within +- this, about y
    tilt_noise_x: 0.00034907 # 0.02 deg, about x
    gap_noise: 0.0005
    ft_noise_force: 0.2
    ft_noise_torque: 0.01
  reward_weights:
    target_force: 10.0
    force_band: 3.0
    alignment_tolerance: 0.005236   # 0.3 deg
    hold_steps: 10
    approach: 1.0
    force: 2.0
    alignment: 0.5
    seated: 0.5
    success: 10.0
    failure: 5.0
    action: 0.01

# PPS-Insert-v0 settings; load with pps_gym.envs.load_env_config and pass as gym.make kwargs.
# Units: metres, radians, newtons. Every key is validated; unknown keys are an error.
env_id: PPS-Insert-v0
env_kwargs:
  clearance: 0.0005          # diametral, m (1e-4 .. 2e-3)
  control_mode: actuator     # actuator | pose
  fixed_shape: null          # rad, or null to let the agent drive the shape
  start_shapes: null         # rad, shapes an episode may start at (training only), or null: 60 deg
  damage_force: 50.0         # N
  randomisation:
    hole_offset_x: 0.004
    hole_offset_y: 0.0005
    hole_tilt: 0.043633      # 2.5 deg
    start_height: [0.010, 0.016]
    friction: [0.2, 0.4]
    hole_noise_position: 0.001
    hole_noise_angle: 0.008727   # 0.5 deg
    ft_noise_force: 0.2
    ft_noise_torque: 0.01
    disturbance_force: 3.0
    disturbance_period: 0.4
    clearances: []           # m, diametral, one drawn per episode; empty: the clearance above
  reward_weights:
    positioning: 0.25
    force: 0.2
    force_free: 5.0
    peak: 0.0                # the rise of the peak force above force_free; sums to the episode peak
    insertion: 1.0
    success: 10.0
    failure: 5.0
    action: 0.01

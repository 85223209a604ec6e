env_id: PPS-Insert-v0
policies:
- pretrained
- switch
reference: switch
episodes: 100
seed: 6700000
min_success: 0.9
axes:
  clearance:
    key: clearance
    levels:
    - 0.0004
    - 0.0003
    - 0.0002
  friction:
    key: randomisation.friction
    levels:
    - - 0.4
      - 0.6
    - - 0.6
      - 0.8
    - - 0.8
      - 1.0
  hole_offset:
    key: randomisation.hole_offset_x
    levels:
    - 0.005
    - 0.006
    - 0.008
  disturbance:
    key: randomisation.disturbance_force
    levels:
    - 4.5
    - 6.0
    - 9.0

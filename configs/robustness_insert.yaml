# Robustness of PPS-Insert-v0 policies beyond the training distribution (pps-robust, make robustness):
# one axis shifted at a time from the defaults (pps_gym.envs.config.Randomisation, clearance 0.5 mm),
# three levels per axis, the same held-out seeds in every cell.
env_id: PPS-Insert-v0
policies: [pretrained, stiff, compliant, switch]
reference: switch          # the learned policy may not fall below it by more than the interval
episodes: 100
seed: 3400000              # held-out block, used by no other evaluation
min_success: 0.9
axes:
  clearance:
    key: clearance
    levels: [4.0e-4, 3.0e-4, 2.0e-4]
    note: "m, diametral; default 5e-4"
  friction:
    key: randomisation.friction
    levels: [[0.4, 0.6], [0.6, 0.8], [0.8, 1.0]]
    note: "peg-hole, uniform range; default [0.2, 0.4]"
  hole_offset:
    key: randomisation.hole_offset_x
    levels: [0.005, 0.006, 0.008]
    note: "m, half range in x (the compliant direction); default 0.004"
  disturbance:
    key: randomisation.disturbance_force
    levels: [4.5, 6.0, 9.0]
    note: "N, largest side force in free space; default 3"

# A tiny design study for trying pps-design out (and the tests' shape): 6 designs of 3 episodes, under a minute.
#   pps-design configs/design/tiny.yaml --out out/design_tiny
episodes: 3
seed: 9990000
parts:
  - name: track
    env_id: PPS-Track-v0
    policy: stiff
    shape: fixed
    tool: task
    grid: {gamma_deg: [45, 60, 90], delta_deg: [60], b_over_a: [1.0]}
  - name: flush
    env_id: PPS-Flush-v0
    policy: compliant
    shape: fixed
    tool: rcc
    grid: {gamma_deg: [60, 90], delta_deg: [60], b_over_a: [1.0]}
  - name: insert
    env_id: PPS-Insert-v0
    policy: switch
    shape: switch
    tool: rcc
    grid: {gamma_deg: [60], positioning_deg: [60], contact_deg: [3], b_over_a: [1.0]}
search:
  parts: [track, flush]
  variables: {gamma_deg: [30, 75], delta_deg: [10, 90]}
  fixed: {b_over_a: 1.0}
  objectives: {track.rms_error_mm: minimize, flush.peak_force: minimize}
  trials: 3
  sampler: tpe

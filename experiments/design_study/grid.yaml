# The paper's question asked of the tasks: do the kinematic indices' optima (GCI: the T shape, delta = gamma = 90 deg;
# GPI: the star shape, delta = 60, gamma = 90 deg) match the designs that do the tasks best?
#   pps-design experiments/design_study/grid.yaml --out out/design_study            (make design-study)
#   pps-design experiments/design_study/grid.yaml --out out/design_study --search   (the multi-objective search)
# Every design runs the same 30 seeded episodes, 9100000-9100029 (used by nothing else), with the part's scripted
# controller. Positioning under load (track) keeps the task's 94 mm tool: it does not turn about the remote centre
# of compliance. The contact tasks (flush, insert) put the tool tip at each design's centre of compliance
# (pps_agents.design.evaluate.tool_length: G, sqrt(3)/4 a tan(gamma) at a = b), infeasible where it lies beyond the
# env's 30-300 mm tools (gamma above 79.8 deg at a = 125 mm) or, for flush's 80 mm pad, within the tool's width
# (gamma below 55.9 deg).
episodes: 30
seed: 9100000
a: 0.125
characteristic_length: 0.125   # m, the base side: the indices' length unit
parts:
  - name: track                 # positioning under process loads, the stiff controller at the design's shape
    env_id: PPS-Track-v0
    policy: stiff
    shape: fixed
    tool: task
    grid:
      gamma_deg: [15, 30, 45, 60, 75, 90]
      delta_deg: [5, 10, 20, 30, 45, 60, 75, 90]
      b_over_a: [1.0]
  - name: flush                 # compliant pressing, the press controller at the design's shape
    env_id: PPS-Flush-v0
    policy: compliant
    shape: fixed
    tool: rcc
    grid:
      gamma_deg: [15, 30, 45, 60, 75, 90]
      delta_deg: [5, 10, 20, 30, 45, 60, 75, 90]
      b_over_a: [1.0]
  - name: track_ratio           # the platform/base size ratio, at the default tilt
    env_id: PPS-Track-v0
    policy: stiff
    shape: fixed
    tool: task
    grid: {gamma_deg: [60], delta_deg: [10, 60], b_over_a: [0.8, 0.9, 1.1, 1.2]}
  - name: flush_ratio
    env_id: PPS-Flush-v0
    policy: compliant
    shape: fixed
    tool: rcc
    grid: {gamma_deg: [60], delta_deg: [10, 60], b_over_a: [0.8, 0.9, 1.1, 1.2]}
  - name: insert                # insertion with a shape switch: (positioning shape, contact shape)
    env_id: PPS-Insert-v0
    policy: switch
    shape: switch
    tool: rcc
    grid:
      gamma_deg: [60]
      positioning_deg: [30, 45, 60, 75, 90]
      contact_deg: [2, 3, 5, 10, 20]
      b_over_a: [1.0]
search:                         # the same trade-off searched: a quarter of the grid's 96 evaluations
  parts: [track, flush]
  # where flush's tool can sit at the centre of compliance (G between the pad's 80 mm width and 300 mm):
  # the box 15-90 deg spent 9 of its 12 trials outside it (hypervolume 55.6 % of the grid's)
  variables: {gamma_deg: [56, 79.5], delta_deg: [5, 90]}
  fixed: {b_over_a: 1.0}
  objectives: {track.rms_error_mm: minimize, flush.peak_force: minimize}
  trials: 12
  sampler: tpe
  seed: 0

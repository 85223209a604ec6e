# The clearance fine-tune (configs/ppo_insert_robust_clearance.yaml) with a price on the episode's peak contact
# force: PPO fine-tuning of agents/pretrained with the clearance drawn from 0.2-0.5 mm, friction from
# [0.2, 1.0] and reward_weights.peak 4.0 (minus 4 x (peak - 5 N) / 10 N per episode, paid as the peak rises:
# 2.0 for a 10 N touch, against the success bonus of 10). The shipped policy's peak is mostly its first
# touch, which it makes while still turning to the compliant shape (14 deg on average in development
# episodes); the per-step force penalty five times as heavy (configs/ppo_insert_robust_force.yaml) barely
# lowered it. The one change from the clearance fine-tune is the peak weight. `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_peak.yaml`.
base: ppo_insert_robust_clearance.yaml
PPS-Insert-v0:
  env_kwargs:
    reward_weights:
      peak: 4.0              # minus 4 x the rise of the episode's peak force above 5 N, / 10 N

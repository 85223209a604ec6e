# A residual policy: PPO learns a correction of `early_switch` (the scripted policy that turns compliant
# before the peg touches, pps_agents.scripted.insert) instead of the whole action: the env's action is
# clip(early_switch's + 0.3 x PPO's, -1, 1), and PPO sees early_switch's action beside the observation
# (pps_agents.ppo.residual). It starts as early_switch (SB3's near-zero initial mean action) and is priced on
# the episode's peak contact force (reward_weights.peak 4.0, as configs/ppo_insert_robust_peak.yaml), so it
# is paid for pressing less than its scripted policy. For its first 50 000 steps only the critic learns
# (critic_warmup), as residual RL does: in a first run without it (and with log_std_init -1.0) the training
# rollouts' success fell from 100 % to 90 % in 230 000 steps. Friction drawn from [0.2, 1.0], as the shipped
# policy's fine-tune. `pps-train --config configs/ppo_insert_residual.yaml`. Tried, not shipped: on development seeds it pressed about 1 N
# harder than early_switch on average (experiments/README.md, "A residual policy on `early_switch`").
base: ppo_insert.yaml
PPS-Insert-v0:
  n_timesteps: 400000
  pretrain: null
  critic_warmup: 50000       # env steps in which only the critic learns (the actor stays early_switch)
  residual:
    policy: early_switch
    scale: 0.3
  env_kwargs:
    reward_weights:
      peak: 4.0              # minus 4 x the rise of the episode's peak force above 5 N, / 10 N
    randomisation:
      friction: [0.2, 1.0]

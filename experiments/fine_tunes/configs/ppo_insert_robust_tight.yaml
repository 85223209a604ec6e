# Tight clearances: the clearance fine-tune (configs/ppo_insert_robust_clearance.yaml, runs/ppo_insert_robust_clearance)
# fine-tuned again with four of the six clearances drawn at 0.3 mm or tighter (0.15-0.5 mm), friction in [0.2, 1.0].
# At 0.2 mm every policy's misses are jams: the tip 0.1-1 mm into the hole, 0.15-0.35 mm off its axis, pressing
# 10-18 N at the compliant shape until the time limit (scripted policies too: compliant 77 %, stiff 40 %, switch
# 85 % on development seeds 2200-2259). The hyperparameters are the base config's. `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_tight.yaml`.
base: ppo_insert_robust_clearance.yaml
PPS-Insert-v0:
  init_from: runs/ppo_insert_robust_clearance   # the clearance fine-tune's run
  env_kwargs:
    randomisation:
      clearances: [1.5e-4, 2.0e-4, 2.5e-4, 3.0e-4, 4.0e-4, 5.0e-4]   # m, diametral: one drawn per episode

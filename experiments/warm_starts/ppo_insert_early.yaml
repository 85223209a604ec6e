# The warm start from `early_switch` instead of `switch`: the base config (configs/ppo_insert.yaml) with the
# behaviour-cloning demonstrations of the scripted policy that turns compliant before the peg touches and
# yields sideways 3.3 times as readily (pps_agents.scripted.insert), and the peg-hole friction drawn per episode
# from [0.2, 1.0] from the start (the shipped policy got it from a fine-tuning run). `pps-train --config experiments/warm_starts/ppo_insert_early.yaml`.
base: ../../configs/ppo_insert.yaml
PPS-Insert-v0:
  pretrain:
    policy: early_switch
  env_kwargs:
    randomisation:
      friction: [0.2, 1.0]

# A patient fine-tune, the shipped policy since 2026-12-18 (training seed 2): the friction fine-tune
# (experiments/fine_tunes/configs/ppo_insert_robust.yaml, `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust.yaml`) continued with the discount nearer 1 and the
# episode's peak contact force priced. With gamma 0.99 the success bonus of 10 is worth 6.9 at the policy's
# 37 steps to insertion (1.5 s) and 4.4 at early_switch's 82 (3.3 s): inserting fast earns 2.5 more than
# inserting gently, more than pricing the peak at 4.0 per 10 N takes from a hard touch. With gamma 0.999
# the same delay costs 0.4, and a 10 N peak costs 4.0 at weight 8.0 (a 7 N one 1.6). The critic learns
# the new values for the first 50 000 steps before the actor moves. `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_patient.yaml --seed 2` (seed 2).
# The shipped run started from the policy shipped before it, under the name `pretrained` (its init_from.yaml
# records that and the model's sha256, 693a277a...: agents/pretrained/model.zip at commit 93ed6f6, the run
# of `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust.yaml`).
base: ppo_insert_robust.yaml
PPS-Insert-v0:
  n_timesteps: 450000        # fine-tuning steps: with the source's 1 502 017, within the 2 M budget
  init_from: runs/ppo_insert_robust   # the friction fine-tune's run (see above)
  critic_warmup: 50000
  normalize:
    gamma: 0.999
  hyperparameters:
    gamma: 0.999
  env_kwargs:
    reward_weights:
      peak: 8.0              # minus 8 x the rise of the episode's peak force above 5 N, / 10 N

# The patient fine-tune with tight clearances: configs/ppo_insert_robust_patient.yaml (discount 0.999, the peak
# force priced at 8.0, a 50 000-step critic warm-up, 450 000 PPO steps from the friction fine-tune
# runs/ppo_insert_robust) with the diametral clearance drawn per episode from 0.15-0.5 mm, four of the six at
# 0.3 mm or tighter, and the friction from [0.2, 1.0] as before. pps-robust's 0.2 mm cell is the patient
# policy's one miss: jams at the mouth of the hole, the tip off the axis along y (the stiff direction) by more
# than the 0.1 mm radial clearance. Only the clearances differ from the patient config, so with the same
# training seed (2, `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_patient_tight.yaml --seed 2`) the two runs are a paired comparison; the budget stays
# the patient's (1 952 577 environment steps with the source's).
base: ppo_insert_robust_patient.yaml
PPS-Insert-v0:
  env_kwargs:
    randomisation:
      clearances: [1.5e-4, 2.0e-4, 2.5e-4, 3.0e-4, 4.0e-4, 5.0e-4]   # m, diametral: one drawn per episode

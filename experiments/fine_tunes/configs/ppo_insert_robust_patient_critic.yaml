# The patient fine-tune (configs/ppo_insert_robust_patient.yaml) with an asymmetric critic: the critic also
# reads the simulator's state (env_kwargs.critic_observation: the true tip offset and depth, the hole
# estimate's errors, friction, clearance, the true and peak contact force, the disturbance and the time; see
# CRITIC_ENTRIES in pps_gym/envs/insert_env.py), the actor reads the 33 entries the robot senses, as Factory
# and IndustReal train insertion. The peak term prices the rise of the episode's peak force, which the
# policy's observation does not hold: with it the critic's values are of the state the reward depends on.
# The source is a symmetric policy: pps_agents.ppo.asymmetric grows its critic's first layer (zero weights on the
# new entries) and its observation normalisation; the 50 000 steps of critic warm-up let the critic learn
# to use them before the actor moves. Everything else, the budget included, is the patient fine-tune's.
# `pps-train --config experiments/fine_tunes/configs/ppo_insert_robust_patient_critic.yaml --seed 2` (seed 2).
base: ppo_insert_robust_patient.yaml
PPS-Insert-v0:
  policy: AsymmetricMlpPolicy
  env_kwargs:
    critic_observation: true

# The recipe of the shipped policy (agents/pretrained/): `make train` (pps-train's default config) runs its
# three stages in order, each fine-tuning the policy of the stage before it, all with one training seed. A stage
# names only what it changes; the rest it keeps from the stage before.
#   1. warm_start: configs/ppo_insert.yaml, a behaviour-cloning warm start from the scripted `switch` policy
#      (300 episodes), then PPO with conservative steps, with two prices from the first PPO step: free-space
#      steps priced by how far the shape is from the star shape (reward_weights.free_shape 0.1), and the
#      episode's peak contact force (8 per 10 N of rise above 5 N, reward_weights.peak). Together they form the
#      timed switch: hold the star shape while positioning, turn compliant just before the touch.
#      1 000 000 env steps, demonstrations included.
#   2. friction: the peg-hole friction drawn per episode from [0.2, 1.0] instead of the task's [0.2, 0.4]
#      (at high friction the first stage's policy stops short of the success depth); 500 000 env steps.
#   3. patient_critic: the discount 0.999 instead of 0.99 (the success bonus then barely rewards inserting
#      fast over inserting gently) and an asymmetric critic that also reads the simulator's state
#      (env_kwargs.critic_observation; the actor reads the 33 sensed entries), whose new inputs learn alone for
#      the first 50 000 steps; 450 000 env steps.
# In all 1 950 000 env steps, within the benchmark's 2 M. Each stage's run is runs/<run>/stages/<i>_<name>;
# runs/<run> holds the last stage's policy and recipe.yaml (the stages' configs, env steps and wall times).
# How each piece was chosen: experiments/fine_tunes (stages 2-3), experiments/recipe_free_shape (the prices).
base: ppo_insert.yaml
PPS-Insert-v0:
  stages:
    - name: warm_start
      env_kwargs:
        reward_weights:
          free_shape: 0.1
          peak: 8.0
    - name: friction
      n_timesteps: 500000
      env_kwargs:
        randomisation:
          friction: [0.2, 1.0]
    - name: patient_critic
      n_timesteps: 450000
      policy: AsymmetricMlpPolicy
      critic_warmup: 50000
      normalize:
        gamma: 0.999
      hyperparameters:
        gamma: 0.999
      env_kwargs:
        critic_observation: true

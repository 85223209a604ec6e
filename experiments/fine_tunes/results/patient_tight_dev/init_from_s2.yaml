init_from: runs/ppo_insert_robust
model: runs/ppo_insert_robust/model.zip
model_sha256: 693a277a0f28da26699b8074bd11489125902d2d9a1a8324ef47513a61bee6e3
source_env_steps: 1502017
env_kwargs: {}

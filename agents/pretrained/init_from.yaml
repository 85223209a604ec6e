init_from: runs/ppo_insert
model: /work/main/runs/ppo_insert/model.zip
env_kwargs: {}

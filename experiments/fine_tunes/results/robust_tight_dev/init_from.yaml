init_from: runs/ppo_insert_robust_clearance
model: /work/main/runs/ppo_insert_robust_clearance/model.zip
model_sha256: b74f2329a64194d4e37f65f6c4b869f93a6faab04f8c19edd0d7cd7e4c1f5846
source_env_steps: null
env_kwargs: {}

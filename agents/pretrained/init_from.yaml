# source_env_steps and model_sha256 were added on 2026-12-17 from the source's own files at commit a7a8f5c
# (agents/pretrained/: pretrain.yaml demo_steps 21313, model.zip num_timesteps 978944); the run that wrote
# this record predates those fields.
init_from: runs/ppo_insert
model: /work/main/runs/ppo_insert/model.zip
model_sha256: b3b1f74880e027081d7c32c5bf75337de75386e4297660847c430f04085d2ebe
source_env_steps: 1000257
env_kwargs: {}

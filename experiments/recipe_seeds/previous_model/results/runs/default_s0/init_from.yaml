init_from: stages/2_friction
model: model.zip
model_sha256: 9ac7ed9547e2a82b931af26be1cf108f23531ee39cfacb1ec60915356078c99c
source_env_steps: 1503403
env_kwargs: {}

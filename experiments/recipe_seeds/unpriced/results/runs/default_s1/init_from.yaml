init_from: stages/2_friction
model: model.zip
model_sha256: 1479b7e2cec2e31eb19ed4dadb8a59afaee4b6f81538fbde954fa664bfe6a513
source_env_steps: 1503461
env_kwargs: {}

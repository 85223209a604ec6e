init_from: stages/2_friction
model: model.zip
model_sha256: c07445c082b976f8d0e2d9eff7a02fc4d30b392768fe7c6c5fe9a5adf6019367
source_env_steps: 1503108
env_kwargs: {}

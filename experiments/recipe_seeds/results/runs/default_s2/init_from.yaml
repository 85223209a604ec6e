init_from: stages/2_friction
model: model.zip
model_sha256: a74afcc4c0b4c8d9957fd4df10ede01be63cdec411e75c0a66ac4eb3a95936f4
source_env_steps: 1502728
env_kwargs: {}

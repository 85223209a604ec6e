init_from: stages/2_friction
model: model.zip
model_sha256: 3f38f7d7bc3789d2d5ab31e1472765ab80cc3135d80b25d1401c32baceb0bd8b
source_env_steps: 1503461
env_kwargs: {}

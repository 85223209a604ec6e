init_from: stages/2_friction
model: model.zip
model_sha256: 5a784c5e7e26e99b0183d27e794c5cd8d7fc24265e0bcc864cd0e95291f1be35
source_env_steps: 1503403
env_kwargs: {}

init_from: stages/2_friction
model: model.zip
model_sha256: 14ae60848dd7a6a7bf29ca7090f4f54a3b87b5e0c03264805631f7dfb70c3373
source_env_steps: 1503698
env_kwargs: {}

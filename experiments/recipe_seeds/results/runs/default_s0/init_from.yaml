init_from: stages/2_friction
model: model.zip
model_sha256: aeee62c84ab98bef6df77424ce1e857adec58b99a9fa46d9bda51c3884be9a4a
source_env_steps: 1503692
env_kwargs: {}

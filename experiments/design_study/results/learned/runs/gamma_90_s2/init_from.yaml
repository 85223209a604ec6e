init_from: stages/2_friction
model: model.zip
model_sha256: fd1355e19314417e3427d2b0fd46ab37594526cc7b0d3ae9563d58df95993c6b
source_env_steps: 1502462
env_kwargs:
  design:
    gamma: 1.5707963267948966

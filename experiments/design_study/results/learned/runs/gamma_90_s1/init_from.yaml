init_from: stages/2_friction
model: model.zip
model_sha256: 248f1c0f885f96b1fbaaf6f7041fba83f5220706d3f599f97648f1cef3c9dbd0
source_env_steps: 1502059
env_kwargs:
  design:
    gamma: 1.5707963267948966

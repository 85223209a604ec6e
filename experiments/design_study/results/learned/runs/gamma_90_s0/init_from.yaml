init_from: stages/2_friction
model: model.zip
model_sha256: 18cc1fa8c7d7a7f27bae8cdfc29263b375ad0f67c41f7064d0b869c068903a28
source_env_steps: 1502641
env_kwargs:
  design:
    gamma: 1.5707963267948966

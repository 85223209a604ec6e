init_from: /work/main/out/design_learned/runs/gamma_90_s2/stages/1_warm_start
model: model.zip
model_sha256: cdb604e2d9dad07844af8b796349d772d7dad4c69c0eb58790d3d0f631b78a29
source_env_steps: 1001406
env_kwargs:
  design:
    gamma: 1.5707963267948966

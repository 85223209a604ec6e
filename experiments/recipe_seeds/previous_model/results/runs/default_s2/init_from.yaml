init_from: stages/2_friction
model: model.zip
model_sha256: 139a42c28e255d25f7464d0b995c747629ed59309f7891e0585afee42d00ee20
source_env_steps: 1503634
env_kwargs: {}

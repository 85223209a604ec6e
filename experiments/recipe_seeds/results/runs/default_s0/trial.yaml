configuration: default
seed: 0

configuration: default
seed: 8

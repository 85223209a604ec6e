configuration: default
seed: 1

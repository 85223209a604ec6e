configuration: default
seed: 6

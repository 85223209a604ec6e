configuration: default
seed: 4

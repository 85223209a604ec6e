configuration: default
seed: 2

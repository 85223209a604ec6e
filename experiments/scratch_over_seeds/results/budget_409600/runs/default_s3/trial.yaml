configuration: default
seed: 3

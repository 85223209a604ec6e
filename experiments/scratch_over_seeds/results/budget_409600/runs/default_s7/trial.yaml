configuration: default
seed: 7

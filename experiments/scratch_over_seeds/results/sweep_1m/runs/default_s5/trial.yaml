configuration: default
seed: 5

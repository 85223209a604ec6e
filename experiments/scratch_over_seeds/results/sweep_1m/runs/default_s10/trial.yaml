configuration: default
seed: 10

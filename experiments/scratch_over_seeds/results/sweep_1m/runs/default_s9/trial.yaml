configuration: default
seed: 9

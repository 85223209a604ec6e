configuration: gamma_90
seed: 2

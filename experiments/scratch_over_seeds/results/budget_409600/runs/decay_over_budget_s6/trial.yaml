configuration: decay_over_budget
seed: 6

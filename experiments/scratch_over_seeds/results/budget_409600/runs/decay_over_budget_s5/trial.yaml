configuration: decay_over_budget
seed: 5

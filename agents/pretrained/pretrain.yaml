policy: switch
episodes: 300
demo_steps: 21313
demo_success_rate: 0.9633333333333334
actor_mse: 0.0017041335451941347
critic_mse: 0.18303213723915218
seconds: 41.0

policy: early_switch
episodes: 300
demo_steps: 30859
demo_success_rate: 0.8266666666666667
actor_mse: 0.0016728326463930627
critic_mse: 0.1976029110491216
seconds: 152.7

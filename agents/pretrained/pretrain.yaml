policy: switch
episodes: 300
demo_steps: 22676
demo_success_rate: 0.9466666666666667
actor_mse: 0.0016948348579461385
critic_mse: 0.1503007025982804
seconds: 158.9

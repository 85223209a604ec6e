"""PPO training (stable-baselines3): the training config, the vector env, callbacks, the warm start,
fine-tuning, residual policies, the asymmetric critic, and trained policies loaded for acting."""

"""One seeded episode of a policy, measured at the first touch and at the end: the loop y_aim.py and
jam_state.py share (each script runs from the repository root; this file sits next to them)."""

from pps_agents.ppo.trained import start_episode

TOUCH = 0.5  # N: the first step above it is the first touch


def touch_and_end(env, policy, seed, measure):
    """Run episode ``seed``; (``measure(env.unwrapped)`` at the first touch, or at the end without one,
    ``measure`` at the end, the reset info, the last step's info)."""
    obs, reset_info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    touch = None
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        if touch is None and info["contact_force"] > TOUCH:
            touch = measure(env.unwrapped)
        if terminated or truncated:
            end = measure(env.unwrapped)
            return (end if touch is None else touch), end, reset_info, info

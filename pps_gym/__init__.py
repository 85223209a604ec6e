"""pps_gym: analytic model and Gymnasium environments of a reconfigurable 3-PPS parallel manipulator.

``import pps_gym`` registers the environments (string entry points: nothing heavy is imported here).
"""

__version__ = "0.1.0"

#: id -> (entry point, max_episode_steps, kwargs)
ENVIRONMENTS: dict[str, tuple[str, int, dict[str, object]]] = {
    "PPS-Insert-v0": ("pps_gym.envs.insert_env:PPSInsertEnv", 200, {}),
    "PPS-Track-v0": ("pps_gym.envs.track_env:PPSTrackEnv", 160, {}),
    "PPS-Flush-v0": ("pps_gym.envs.flush_env:PPSFlushEnv", 150, {}),
}


def _register() -> None:
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:  # the core works without gymnasium
        return
    for env_id, (entry, steps, kwargs) in ENVIRONMENTS.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry, max_episode_steps=steps, kwargs=kwargs)


_register()

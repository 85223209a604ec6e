"""pps_gym: analytic model and Gymnasium environments of a reconfigurable 3-PPS parallel manipulator.

``import pps_gym`` registers the environments (string entry points: nothing heavy is imported here).
A task of one's own is a :class:`~pps_gym.envs.core.Task` and its env in a module, registered with
:func:`register_task`.
"""

__all__ = ["ENVIRONMENTS", "register_task", "task_ids"]

__version__ = "0.1.0"

#: id -> (entry point, max_episode_steps): the tasks this package ships
ENVIRONMENTS: dict[str, tuple[str, int]] = {
    "PPS-Insert-v0": ("pps_gym.envs.tasks.insert:PPSInsertEnv", 200),
    "PPS-Track-v0": ("pps_gym.envs.tasks.track:PPSTrackEnv", 160),
    "PPS-Flush-v0": ("pps_gym.envs.tasks.flush:PPSFlushEnv", 150),
}
_TASK_IDS: list[str] = []


def register_task(env_id: str, entry_point: str, max_episode_steps: int) -> None:
    """Register a 3-PPS task env with Gymnasium: ``entry_point`` is ``"module:EnvClass"`` (a
    :class:`~pps_gym.envs.pps_env.PPSTaskEnv`), ``max_episode_steps`` its time limit. Registering an id
    again with the same entry point does nothing; with another it raises ``ValueError``."""
    from gymnasium.envs.registration import register, registry

    if not isinstance(max_episode_steps, int) or max_episode_steps < 1:
        raise ValueError(f"max_episode_steps must be a positive integer, got {max_episode_steps!r}")
    if env_id in registry:
        if registry[env_id].entry_point != entry_point:
            raise ValueError(f"{env_id} is registered already, with {registry[env_id].entry_point!r}")
    else:
        register(id=env_id, entry_point=entry_point, max_episode_steps=max_episode_steps)
    if env_id not in _TASK_IDS:
        _TASK_IDS.append(env_id)


def task_ids() -> tuple[str, ...]:
    """The ids of the registered 3-PPS task envs, the shipped ones first."""
    return tuple(_TASK_IDS)


def _register() -> None:
    try:
        import gymnasium  # noqa: F401
    except ImportError:  # the core works without gymnasium
        return
    for env_id, (entry, steps) in ENVIRONMENTS.items():
        register_task(env_id, entry, steps)


_register()

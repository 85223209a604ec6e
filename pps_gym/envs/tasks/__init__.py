"""The tasks: one module each, holding the task's settings, rules, :class:`~pps_gym.envs.core.Task` and env.

A new task is a module like these and one registration (:func:`pps_gym.register_task`).
"""

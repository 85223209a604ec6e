"""Residual policies: a scripted shape policy plus a learned correction (residual RL:
Johannink et al., ICRA 2019; Silver et al., 2018).

The env's action is ``clip(base + scale * correction, -1, 1)``: ``base`` is the scripted policy's action
(``pps_agents.scripted``), ``correction`` the PPO policy's, in [-1, 1] per entry. PPO sees the env's
observation followed by the base action (4 entries in [-1, 1]), so it knows what it corrects. A PPO
policy starts with a near-zero mean action (SB3 initialises the action layer with gain 0.01), so a
residual run starts as its scripted policy and PPO changes the behaviour only where the reward says so.

The scripted policy keeps the commanded inputs and shape it believes it has sent; before each of its
actions it is told the robot's (:meth:`pps_agents.scripted.ScriptedBase.follow`), which differ from its own by the
corrections. One :class:`ResidualControl` does the composition for training (:class:`ResidualWrapper`,
a Gymnasium wrapper) and for evaluation (:class:`ResidualPolicy`, a saved run used by pps-eval), so the
two cannot drift apart. A run trains a residual policy when its config has a ``residual`` section
(``{policy, scale}``, :class:`~pps_agents.ppo.config.ResidualSpec`).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from ..runs import SavedRun
from ..tasks import task_of
from .config import ResidualSpec
from .trained import TrainedPolicy

__all__ = ["ResidualControl", "ResidualPolicy", "ResidualWrapper", "residual_observation_space"]


def residual_observation_space(space: spaces.Box, action_space: spaces.Box) -> spaces.Box:
    """``space`` followed by the base action's entries (bounded by ``action_space``)."""
    low = np.concatenate([space.low, action_space.low]).astype(np.float32)
    high = np.concatenate([space.high, action_space.high]).astype(np.float32)
    return spaces.Box(low, high, dtype=np.float32)


class ResidualControl:
    """The scripted base of one env and the composition of its actions with a correction.

    Per step: :meth:`observe` (the env's observation, gives the policy's, computes the base action), then
    :meth:`act` (a correction, gives the env's action). :meth:`reset` with an episode's first observation.
    """

    def __init__(self, spec: ResidualSpec, env: Any) -> None:
        self.spec = spec
        self.robot = env.unwrapped.robot
        self.base = task_of(env).scripted_policy(spec.policy, env)
        self.base_action = np.zeros(env.action_space.shape, dtype=np.float32)

    def reset(self, obs: NDArray[np.float32]) -> None:
        """Start an episode whose first observation is ``obs``."""
        self.base.reset(obs)

    def observe(self, obs: NDArray[np.float32]) -> NDArray[np.float32]:
        """The policy's observation of the env's ``obs``: ``obs`` followed by the base action."""
        self.base.follow(self.robot.l_cmd, self.robot.delta_cmd)
        self.base_action = self.base(obs)
        return np.concatenate([obs, self.base_action]).astype(np.float32)

    def act(self, correction: NDArray[np.floating]) -> NDArray[np.float32]:
        """The env's action: the base action plus ``scale`` times ``correction`` (clipped to [-1, 1])."""
        correction = np.asarray(correction, dtype=np.float32)
        if correction.size != self.base_action.size:
            raise ValueError(f"action must have {self.base_action.size} entries, got shape {correction.shape}")
        correction = np.clip(correction.reshape(self.base_action.shape), -1.0, 1.0)
        return np.clip(self.base_action + self.spec.scale * correction, -1.0, 1.0).astype(np.float32)


class ResidualWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """A task env whose actions are corrections of one of its scripted policies' (see the module docstring).

    Observation: the env's, followed by the base action (``Box``, 4 more entries in [-1, 1]). Action:
    the correction, ``Box(-1, 1, (4,))``. Rewards, termination and info are the env's.
    """

    def __init__(self, env: gym.Env, policy: str, scale: float) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, policy=policy, scale=scale)  # env.spec can rebuild it
        gym.Wrapper.__init__(self, env)
        self.control = ResidualControl(ResidualSpec(policy, scale), env)
        assert isinstance(env.observation_space, spaces.Box) and isinstance(env.action_space, spaces.Box)
        self.observation_space = residual_observation_space(env.observation_space, env.action_space)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Reset the env and the scripted base with the episode's first observation."""
        obs, info = self.env.reset(seed=seed, options=options)
        self.control.reset(obs)
        return self.control.observe(obs), info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Step the env with the base's action plus ``scale`` times the correction ``action``, clipped."""
        obs, reward, terminated, truncated, info = self.env.step(self.control.act(action))
        return self.control.observe(obs), float(reward), terminated, truncated, info


class ResidualPolicy(TrainedPolicy):
    """A saved residual run used as ``policy(obs) -> action`` on the env's own observations: the run's
    :class:`~pps_agents.ppo.trained.TrainedPolicy` gives the correction, :class:`ResidualControl` the base
    action and their sum."""

    def __init__(self, run: SavedRun, env: Any, spec: ResidualSpec, stochastic: bool = False) -> None:
        self.wrapped = ResidualWrapper(env, spec.policy, spec.scale)  # only for its spaces and its control
        super().__init__(run, self.wrapped, stochastic)
        self.control = self.wrapped.control

    def reset(self, obs: np.ndarray, seed: int | None = None) -> None:
        super().reset(obs, seed)
        self.control.reset(obs)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.control.act(super().__call__(self.control.observe(obs)))

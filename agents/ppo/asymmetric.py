"""An asymmetric actor-critic for stable-baselines3's PPO: the critic sees privileged simulator state, the actor
does not (Pinto et al., 2018; Factory and IndustReal train their insertion policies so).

The env appends the state to the observation (``PPSInsertEnv(critic_observation=True)``: ``CRITIC_OBS_LAYOUT``,
the policy's 33 entries first). :class:`AsymmetricActorCriticPolicy` feeds the critic the whole observation and
the actor its first ``actor_inputs`` entries only, so the deployed policy acts on what the robot senses and the
privileged entries change no action. Its parameters are those of an ``MlpPolicy`` on the actor's entries, but
for the critic's first layer, which is wider: :func:`grow_critic_inputs` starts it from a symmetric policy (its
new input weights zero, so it values every state as before until it learns) and
:func:`grow_observation_statistics` widens the source's observation normalisation.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import MlpExtractor

from pps_gym.envs import env_class

__all__ = [
    "ASYMMETRIC_POLICY_PATH",
    "AsymmetricActorCriticPolicy",
    "SplitInputMlpExtractor",
    "actor_inputs",
    "grow_critic_inputs",
    "grow_observation_statistics",
]

#: the class path of the policy a pps-train config names ``policy: AsymmetricMlpPolicy``
#: (``pps_agents.ppo.config.ASYMMETRIC_POLICY``),
#: by which rl-zoo3 names a custom policy (``get_class_by_name``)
ASYMMETRIC_POLICY_PATH = f"{__name__}.AsymmetricActorCriticPolicy"
#: the critic's first layer: the one parameter whose shape differs from a symmetric policy's
CRITIC_INPUT_WEIGHT = "mlp_extractor.value_net.0.weight"


def actor_inputs(env_id: str) -> int:
    """The number of leading observation entries the actor reads in task ``env_id``: its sensed layout
    (``Task.layout()``), which the critic's entries follow."""
    return env_class(env_id).task_class.layout().size


class SplitInputMlpExtractor(MlpExtractor):
    """SB3's ``MlpExtractor`` whose policy network reads the features' first ``actor_inputs`` values and whose
    value network reads all of them (``feature_dim``)."""

    def __init__(
        self, feature_dim: int, net_arch: Any, activation_fn: type[th.nn.Module], device: Any, actor_inputs: int
    ) -> None:
        super().__init__(feature_dim, net_arch, activation_fn, device)
        # the same layers on the actor's inputs only; assigned in place, so the parameters keep MlpExtractor's order
        self.policy_net = MlpExtractor(actor_inputs, net_arch, activation_fn, device).policy_net
        self.actor_inputs = actor_inputs

    def forward(self, features: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        return self.forward_actor(features), self.forward_critic(features)

    def forward_actor(self, features: th.Tensor) -> th.Tensor:
        return self.policy_net(features[..., : self.actor_inputs])


class AsymmetricActorCriticPolicy(ActorCriticPolicy):
    """``MlpPolicy`` with an asymmetric critic: the actor reads the observation's first ``actor_inputs`` entries
    (after normalisation), the critic all of them. Every other argument is ``ActorCriticPolicy``'s."""

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        lr_schedule: Any,
        *args: Any,
        actor_inputs: int,
        **kwargs: Any,
    ) -> None:
        if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 1:
            raise ValueError(f"the asymmetric policy needs a flat Box observation, got {observation_space}")
        size = observation_space.shape[0]
        if isinstance(actor_inputs, bool) or not isinstance(actor_inputs, int) or not 1 <= actor_inputs < size:
            raise ValueError(
                f"actor_inputs must be an integer in [1, {size - 1}] (the observation's leading entries the actor "
                f"reads; the rest are the critic's), got {actor_inputs!r}"
            )
        self.actor_inputs = actor_inputs  # before the parent's __init__, which builds the networks
        super().__init__(observation_space, action_space, lr_schedule, *args, **kwargs)

    def _build_mlp_extractor(self) -> None:
        self.mlp_extractor = SplitInputMlpExtractor(
            self.features_dim, self.net_arch, self.activation_fn, self.device, self.actor_inputs
        )

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "actor_inputs": self.actor_inputs}

    def actor_distribution(self, actor_obs: th.Tensor) -> Any:
        """The action distribution from the actor's entries alone, ``(batch, actor_inputs)`` and normalised as
        in training: how the policy acts where the env has no critic entries (a robot, a plain env)."""
        return self._get_action_dist_from_latent(self.mlp_extractor.policy_net(actor_obs))


def grow_critic_inputs(
    policy: AsymmetricActorCriticPolicy, source: dict[str, th.Tensor], optimizer: dict[str, Any] | None
) -> None:
    """Load a symmetric policy's parameters ``source`` (its ``state_dict``, on the actor's entries) and, if
    given, its Adam state ``optimizer`` into ``policy``. The critic's first layer gets zero weights on the
    critic's entries (and zero Adam moments there): it values each state as the source did until it learns
    to use them. ``ValueError`` when the source is another network than the policy's on the actor's inputs."""
    target = policy.state_dict()
    grown: dict[str, th.Tensor] = {}
    for name, value in target.items():
        theirs = source.get(name)
        expected = (value.shape[0], policy.actor_inputs) if name == CRITIC_INPUT_WEIGHT else value.shape
        if theirs is None or tuple(theirs.shape) != tuple(expected):
            got = None if theirs is None else tuple(theirs.shape)
            raise ValueError(
                f"the source policy's {name} has shape {got}, the asymmetric policy needs {tuple(expected)}"
            )
        grown[name] = _pad_columns(theirs, value.shape[1]) if name == CRITIC_INPUT_WEIGHT else theirs
    extra = sorted(set(source) - set(target))
    if extra:
        raise ValueError(f"the source policy has parameters the asymmetric policy lacks: {extra}")
    policy.load_state_dict(grown, strict=True)
    if optimizer is not None:
        policy.optimizer.load_state_dict(_grown_optimizer_state(policy, optimizer))


def _pad_columns(weight: th.Tensor, columns: int) -> th.Tensor:
    """``weight`` (rows, c) with zero columns appended up to ``columns``."""
    padded = th.zeros((weight.shape[0], columns), dtype=weight.dtype)
    padded[:, : weight.shape[1]] = weight
    return padded


def _grown_optimizer_state(policy: AsymmetricActorCriticPolicy, optimizer: dict[str, Any]) -> dict[str, Any]:
    """The source's optimizer state with the critic's first-layer moments widened (zero on the new inputs);
    the parameters are in the same order in both policies (:class:`SplitInputMlpExtractor`)."""
    names = [name for name, _ in policy.named_parameters()]
    index = names.index(CRITIC_INPUT_WEIGHT)
    columns = dict(policy.named_parameters())[CRITIC_INPUT_WEIGHT].shape[1]
    state = {**optimizer, "state": dict(optimizer["state"])}
    if index in state["state"]:
        moments = dict(state["state"][index])
        for key, value in moments.items():
            if th.is_tensor(value) and value.dim() == 2:
                moments[key] = _pad_columns(value, columns)
        state["state"][index] = moments
    return state


def grow_observation_statistics(
    mean: np.ndarray, var: np.ndarray, low: np.ndarray, high: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """A symmetric policy's observation normalisation (``mean``, ``var`` over the actor's entries) widened to an
    observation whose further entries lie in [``low``, ``high``] (their layout bounds): those start at the
    middle of their range with a standard deviation of a quarter of its width, until the running statistics
    (already weighted by the source's many samples) move them."""
    low, high = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
    if low.shape != high.shape or np.any(high <= low):
        raise ValueError("the critic entries' bounds must be arrays of one shape with high > low")
    return np.concatenate([mean, (low + high) / 2]), np.concatenate([var, ((high - low) / 4) ** 2])

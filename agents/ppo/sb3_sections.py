"""The config sections handed to stable-baselines3 as keyword arguments, checked against its signatures
(:func:`pps_agents.schema.check_kwargs`): ``hyperparameters`` against PPO's (every argument but the ones
pps-train sets), ``policy_kwargs`` against the policy class's, ``normalize`` against ``VecNormalize``'s,
``vec_env_kwargs`` against the vector env class's. SB3 is imported when a config is checked, so that the
modules that only read configs run without the ``train`` extra."""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Mapping
from typing import Any

from pps_gym.extras import require

from ..schema import check_kwargs

__all__ = [
    "ASYMMETRIC_POLICY",
    "POLICY_NAMES",
    "VEC_ENVS",
    "check_sb3_sections",
    "linear_schedule_start",
    "passed_to",
    "policy_class",
    "schedulable",
    "set_by_trainer",
    "vec_env_class",
]

#: the asymmetric policy's name in a config (``pps_agents.ppo.asymmetric.AsymmetricActorCriticPolicy``)
ASYMMETRIC_POLICY = "AsymmetricMlpPolicy"
#: ``policy``: SB3's ``MlpPolicy``, or the asymmetric policy (a critic that also reads the simulator state)
POLICY_NAMES = ("MlpPolicy", ASYMMETRIC_POLICY)
#: Training vector envs: ``pinned`` (``pps_agents.ppo.vec_env.PinnedSubprocVecEnv``: pinned, polling workers that
#: each step a group of envs), ``subproc`` (SB3's SubprocVecEnv) and ``dummy`` (all envs in the main process).
VEC_ENVS = ("pinned", "subproc", "dummy")
#: what needs SB3 here, for the error that names the extra
_NEEDED_BY = "training configs"


def set_by_trainer() -> dict[str, str]:
    """PPO's arguments that pps-train sets, with where each comes from (a config's hyperparameters may not)."""
    return {
        "policy": "the config's policy",
        "env": "the config's envs",
        "policy_kwargs": "the config's policy_kwargs",
        "seed": "pps-train --seed",
        "device": "cpu",
        "verbose": "0",
        "tensorboard_log": "the run folder's tb/",
        "_init_setup_model": "always",
    }


#: the policy's arguments that PPO or pps-train sets
_POLICY_SET = {
    "observation_space": "the env's",
    "action_space": "the env's",
    "lr_schedule": "hyperparameters.learning_rate",
    "use_sde": "hyperparameters.use_sde",
    "actor_inputs": "the task's policy observation",
}
#: ranges beyond the types SB3's annotations give
_HYPERPARAMETER_RANGES = {"learning_rate": 1, "gamma": 1, "gae_lambda": 1, "clip_range": 1}
_POSITIVE_HYPERPARAMETERS = ("n_steps", "batch_size", "n_epochs")


def _ppo() -> Any:
    return require("stable_baselines3", _NEEDED_BY).PPO


@functools.cache
def schedulable() -> tuple[str, ...]:
    """PPO's arguments that take a schedule, and so rl-zoo3's ``lin_<x>`` in a config."""
    params = inspect.signature(_ppo()).parameters
    return tuple(name for name, p in params.items() if "Callable" in str(p.annotation))


def policy_class(policy: str) -> type:
    """The class of a config's ``policy``."""
    if policy == ASYMMETRIC_POLICY:
        return require("pps_agents.ppo.asymmetric", _NEEDED_BY).AsymmetricActorCriticPolicy
    return require("stable_baselines3.common.policies", _NEEDED_BY).ActorCriticPolicy


def vec_env_class(kind: str) -> type:
    """The class of a config's ``vec_env`` kind (:data:`~pps_agents.ppo.sb3_sections.VEC_ENVS`)."""
    if kind == "pinned":
        return require("pps_agents.ppo.vec_env", _NEEDED_BY).PinnedSubprocVecEnv
    vec_envs = require("stable_baselines3.common.vec_env", _NEEDED_BY)
    return vec_envs.SubprocVecEnv if kind == "subproc" else vec_envs.DummyVecEnv


def linear_schedule_start(value: Any) -> Any:
    """The start value of ``lin_<x>`` (x as a float), or ``value`` unchanged when it is not such a string
    (an unparsable one comes back as the string, which the range check then rejects)."""
    if isinstance(value, str) and value.startswith("lin_"):
        try:
            return float(value[4:])
        except ValueError:
            return value
    return value


def _check_hyperparameter_ranges(hp: Mapping[str, Any]) -> None:
    for name in (n for n in _HYPERPARAMETER_RANGES if n in hp):
        value = linear_schedule_start(hp[name]) if name in schedulable() else hp[name]
        if not (isinstance(value, int | float) and not isinstance(value, bool) and 0 < value <= 1):
            schedule = " or 'lin_<number>' (rl-zoo3's linear decay to 0)" if name in schedulable() else ""
            raise ValueError(f"hyperparameters.{name} must be a number in (0, 1]{schedule}, got {hp[name]!r}")
    for name in (n for n in _POSITIVE_HYPERPARAMETERS if n in hp):
        if hp[name] < 1:
            raise ValueError(f"hyperparameters.{name} must be a positive integer, got {hp[name]!r}")


def passed_to(policy: str, vec_env: str) -> dict[str, tuple[Callable[..., Any], dict[str, str]]]:
    """What each mapping section of a config with ``policy`` and ``vec_env`` is passed to, with the arguments
    of it that PPO or pps-train sets (and where each comes from), which the section may not."""
    vec_normalize = require("stable_baselines3.common.vec_env", _NEEDED_BY).VecNormalize
    return {
        "hyperparameters": (_ppo(), set_by_trainer()),
        "policy_kwargs": (policy_class(policy), _POLICY_SET),
        "normalize": (vec_normalize, {"venv": "the training envs"}),
        "vec_env_kwargs": (vec_env_class(vec_env), {"env_fns": "the envs"}),
    }


def check_sb3_sections(sections: Mapping[str, Mapping[str, Any] | None], policy: str, vec_env: str) -> None:
    """Check a config's ``sections`` that go to SB3 (by name; None: empty) against the signatures of what they
    are passed to (:func:`passed_to`)."""
    for name, (target, set_elsewhere) in passed_to(policy, vec_env).items():
        check_kwargs(name, sections[name] or {}, target, set_elsewhere)
    _check_hyperparameter_ranges(sections["hyperparameters"] or {})

"""Every policy pps-eval runs, behind one loader: a task's scripted shape policies and saved PPO runs
(pps-train or rl-zoo3, plain or residual), named by a :class:`~pps_agents.runs.PolicySpec`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from pps_gym.extras import require

from ..ppo.config import ResidualSpec
from ..runs import PolicySpec, SavedRun, find_run, trained_env_kwargs, trained_with
from ..tasks import task_of

__all__ = [
    "Policy",
    "ResolvedPolicy",
    "check_policy",
    "load_policy",
    "merge_env_kwargs",
    "policy_env_kwargs",
    "resolve_policy",
    "start_episode",
]


class Policy(Protocol):
    """What pps-eval runs: ``reset`` with an episode's first observation, then ``policy(obs) -> action``."""

    def reset(self, obs: NDArray[np.float32]) -> None: ...

    def __call__(self, obs: NDArray[np.float32]) -> NDArray[np.float32]: ...


def check_policy(spec: str | PolicySpec, scripted: tuple[str, ...]) -> tuple[PolicySpec, SavedRun | None]:
    """``spec`` parsed, and the saved run it names (None for one of the ``scripted`` policy names); a spec
    that names neither raises ``ValueError`` saying what a spec may name."""
    spec = spec if isinstance(spec, PolicySpec) else PolicySpec.parse(spec)
    if spec.name in scripted and spec.steps is None:
        if spec.stochastic:
            raise ValueError(f"policy {spec.text!r}: only a trained policy acts stochastically")
        return spec, None
    return spec, find_run(spec)


@dataclass(frozen=True)
class ResolvedPolicy:
    """A policy named once and looked up once (:func:`resolve_policy`): its parsed ``spec``, the saved ``run``
    it names (None: one of the task's scripted policies) and what that run was trained with, read from its
    folder once: the ``env_kwargs`` of its policy interface and robot, and its ``residual`` section."""

    spec: PolicySpec
    run: SavedRun | None = None
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    residual: dict[str, Any] | None = None

    @property
    def label(self) -> str:
        """The policy as it was named (the episodes' ``policy`` column)."""
        return self.spec.text


def resolve_policy(spec: str | PolicySpec | ResolvedPolicy, scripted: tuple[str, ...]) -> ResolvedPolicy:
    """The policy ``spec`` names among the task's ``scripted`` policies and the saved runs, parsed and looked
    up once; a spec that names neither raises ``ValueError`` saying what a spec may name."""
    if isinstance(spec, ResolvedPolicy):
        return spec
    parsed, run = check_policy(spec, scripted)
    if run is None:
        return ResolvedPolicy(parsed)
    env_kwargs, residual = trained_with(run)
    return ResolvedPolicy(parsed, run, env_kwargs, residual)


def load_policy(spec: str | PolicySpec | ResolvedPolicy, env: Any) -> Policy:
    """The policy ``spec`` names, acting in ``env``: one of the env's task's scripted policies, or a saved
    run (:func:`~pps_agents.runs.find_run`), which acts as its scripted base plus its correction when it
    was trained as a residual policy."""
    scripted = task_of(env)
    policy = resolve_policy(spec, scripted.policies)
    if policy.run is None:
        return scripted.scripted_policy(policy.spec.name, env)
    needed_by = f"the trained policy {policy.label!r}"  # a scripted policy needs no train extra
    stochastic = policy.spec.stochastic
    if policy.residual is None:
        return require("pps_agents.ppo.trained", needed_by).TrainedPolicy(policy.run, env, stochastic=stochastic)
    residual_policy = require("pps_agents.ppo.residual", needed_by).ResidualPolicy
    return residual_policy(policy.run, env, ResidualSpec.from_config(policy.residual), stochastic=stochastic)


def merge_env_kwargs(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` env kwargs with ``changes`` on top; a section given in both (``randomisation``, ...)
    keeps the fields ``changes`` does not set."""
    merged = dict(base)
    for key, value in changes.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = {**merged[key], **value}
        else:
            merged[key] = value
    return merged


def policy_env_kwargs(policy: str | ResolvedPolicy, env_kwargs: dict[str, Any] | None) -> dict[str, Any]:
    """The env kwargs a policy is run with: its own policy interface (a trained policy acts in the env it
    was trained in: its control mode, ...), under the conditions ``env_kwargs``."""
    trained = policy.env_kwargs if isinstance(policy, ResolvedPolicy) else trained_env_kwargs(policy)
    return merge_env_kwargs(trained, env_kwargs or {})


def start_episode(policy: Policy, obs: NDArray[np.float32], seed: int) -> None:
    """Reset ``policy`` for the episode of ``seed`` whose first observation is ``obs``; a trained policy
    (``seeds_its_episodes``) also seeds its sampling from it, so that an episode's actions do not depend on
    the episodes before it."""
    if getattr(policy, "seeds_its_episodes", False):
        policy.reset(obs, seed)  # type: ignore[call-arg]
    else:
        policy.reset(obs)

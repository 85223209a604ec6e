"""Training configuration: rl-zoo3 style YAML keyed by env id, parsed once into a frozen, typed
:class:`TrainConfig` whose errors name the key, the file and the allowed values.

The schema is the dataclasses' fields (:mod:`pps_agents.schema`): each key's type, range and doc are written
once, on its field, and the checks, the ``--set`` parser (:func:`apply_overrides`) and the docs' config-key
page are made from them. The sections that go to a library as keyword arguments stay mappings, as in rl-zoo3,
and are checked against that library's signature: ``hyperparameters`` against PPO's (every PPO argument but
the ones pps-train sets), ``policy_kwargs`` against the policy class's, ``normalize`` against
``VecNormalize``'s, ``vec_env_kwargs`` against the vector env's. The project's own sections are typed:
``pretrain``, ``curriculum`` and ``residual`` (:mod:`pps_agents.ppo.sections`).
A staged recipe of several configs is :mod:`pps_agents.ppo.recipe`.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import MISSING, dataclass, fields
from pathlib import Path
from typing import Any

from pps_gym.envs import env_class
from pps_gym.envs.config_io import parse_value

from ..resources import package_path
from ..schema import check_fields, key, section_type
from ..tasks import task
from .config_files import BASE_KEY, STAGES_KEY, config_env_id, config_section, merge_config
from .sb3_sections import (
    ASYMMETRIC_POLICY,
    POLICY_NAMES,
    VEC_ENVS,
    check_sb3_sections,
    linear_schedule_start,
    passed_to,
    policy_class,
    schedulable,
    set_by_trainer,
    vec_env_class,
)
from .sections import Curriculum, PretrainSpec, ResidualSpec, Section

__all__ = [
    "ASYMMETRIC_POLICY",
    "BASE_KEY",
    "DEFAULT_CONFIG",
    "GROWABLE_INTERFACE",
    "POLICY_NAMES",
    "SHIPPED_RECIPE",
    "STAGES_KEY",
    "VEC_ENVS",
    "Curriculum",
    "PretrainSpec",
    "ResidualSpec",
    "TrainConfig",
    "apply_overrides",
    "check_same_interface",
    "config_env_id",
    "config_section",
    "interface_env_kwargs",
    "linear_schedule_start",
    "load_train_config",
    "merge_config",
    "policy_class",
    "schedulable",
    "set_by_trainer",
    "vec_env_class",
]

#: the PPS-Insert-v0 training config a user starts from (one stage: the warm start and PPO)
DEFAULT_CONFIG = package_path("configs", "ppo_insert.yaml")
#: the staged recipe of the shipped policy (``make train``, pps-train's default)
SHIPPED_RECIPE = package_path("configs", "ppo_insert_recipe.yaml")

#: interface env kwargs a fine-tune may change from its source's: a symmetric policy's critic may grow the
#: critic's inputs (``pps_agents.ppo.asymmetric``); its actor reads the same observation entries
GROWABLE_INTERFACE = {"critic_observation": (False, True)}


@dataclass(frozen=True)
class TrainConfig:
    """A validated training config of task ``env_id`` (see the module docstring and ``configs/``); build it
    with :meth:`parse`, :func:`load_train_config` or :func:`apply_overrides`, save it with :meth:`as_dict`."""

    env_id: str
    n_envs: int = key("training envs stepped together (PPO's rollout is ``n_envs * n_steps`` steps)", low=1, high=64)
    n_timesteps: int = key(
        "the run's budget of env steps, a warm start's demonstrations included; in a staged recipe, each stage's own",
        low=1,
        high=10**9,
    )
    policy: str = key(
        "``MlpPolicy`` (SB3's), or ``AsymmetricMlpPolicy``: a critic that also reads the simulator state "
        "``env_kwargs.critic_observation`` appends, an actor that does not",
        choices=POLICY_NAMES,
    )
    policy_kwargs: Mapping[str, Any] = key(
        "the policy class's keyword arguments (``net_arch``, ``activation_fn`` by name: ``ReLU`` or ``torch.nn.ReLU``, "
        "...)"
    )
    normalize: Mapping[str, Any] = key("``VecNormalize``'s keyword arguments; empty: no normalisation")
    hyperparameters: Mapping[str, Any] = key(
        "PPO's keyword arguments, every one but those pps-train sets; ``learning_rate``, ``clip_range`` and "
        "``clip_range_vf`` also take rl-zoo3's ``lin_<x>``, a linear decay from x to 0 over the run"
    )
    env_kwargs: Mapping[str, Any] = key(
        "keyword arguments of the task's env (see its page); exploration-only ones such as ``start_shapes`` are left "
        "out of the evaluations"
    )
    vec_env: str = key(
        "``pinned`` (pinned polling workers, each stepping a group of envs), ``subproc`` (SB3's SubprocVecEnv) or "
        "``dummy`` (all envs in the main process)",
        choices=VEC_ENVS,
    )
    eval_freq: int = key(
        "env steps between the training evaluations (deterministic, on held-out seeds from ``eval_seed``)",
        low=1,
        high=10**9,
    )
    eval_episodes: int = key("episodes per training evaluation", low=1, high=10**5)
    eval_seed: int = key("the first seed of the training evaluations' episodes", low=0, high=2**31 - 1)
    checkpoint_freq: int = key(
        "env steps between checkpoints (``checkpoints/ppo_<N>_steps.zip`` and the normalisation)", low=1, high=10**9
    )
    pretrain: PretrainSpec | None = key(
        "a behaviour-cloning warm start: a scripted policy's episodes, collected, or a Minari dataset's",
        default=None,
    )
    init_from: str | None = key(
        "a saved policy to start from (``pretrained``, a run folder, ``RUN@STEPS``): its parameters and "
        "normalisation; this config's hyperparameters, envs and budget",
        default=None,
    )
    torch_threads: int | None = key(
        "torch's threads in the learner",
        default=None,
        low=1,
        high=64,
        null="the CPUs the workers leave free, at least 1",
    )
    vec_env_kwargs: Mapping[str, Any] | None = key("the vector env's keyword arguments", default=None)
    curriculum: Curriculum | None = key(
        "a success-driven curriculum: the task's difficulty rises by ``step`` whenever the success rate of the last "
        "``window`` training episodes reaches the threshold",
        default=None,
    )
    residual: ResidualSpec | None = key(
        "a residual policy: the action is ``clip(base + scale * correction)`` of a scripted ``policy``",
        default=None,
        null="the policy acts alone",
    )
    critic_warmup: int | None = key(
        "env steps at the start in which only the critic learns (the actor stays as it started)",
        default=None,
        low=0,
        high=10**9,
    )
    schedule_min_timesteps: int | None = key(
        "the fewest env steps over which a ``lin_<x>`` hyperparameter falls to 0: a run with a smaller budget trains "
        "the first part of that schedule (cutting the budget then does not speed up the decay), a longer one falls "
        "over its own budget",
        default=None,
        low=1,
        high=10**9,
        null="over the run's budget, rl-zoo3's lin_<x>",
    )

    @classmethod
    def parse(cls, data: Mapping[str, Any], env_id: str, source: str | Path | None = None) -> TrainConfig:
        """The config of the mapping ``data`` (a YAML section) for ``env_id``, validated; an error names
        ``source`` (the file) too."""
        try:
            return cls._parse(copy.deepcopy(dict(data)), env_id)
        except ValueError as exc:
            raise ValueError(f"{source}: {exc}" if source is not None else str(exc)) from None

    @classmethod
    def _parse(cls, data: dict[str, Any], env_id: str) -> TrainConfig:
        names = [f.name for f in fields(cls) if f.name != "env_id"]
        unknown = sorted(set(data) - set(names))
        if unknown:
            raise ValueError(f"unknown config keys {unknown}; allowed: {sorted(names)}")
        missing = sorted(f.name for f in fields(cls) if f.default is MISSING and f.name not in {"env_id", *data})
        if missing:
            raise ValueError(f"missing config keys {missing}")
        for name in names:
            section = section_type(cls, name)
            if section is not None and data.get(name) is not None:
                data[name] = section.from_config(data[name])  # type: ignore[attr-defined]
        return cls(env_id=env_id, **data)

    def __post_init__(self) -> None:
        check_fields(self)
        sb3 = passed_to(self.policy, self.vec_env)
        check_sb3_sections({name: getattr(self, name) for name in sb3}, self.policy, self.vec_env)
        _check_env_kwargs(self)
        _check_rules(self)

    @property
    def scheduled(self) -> list[str]:
        """The hyperparameters given as a ``lin_<x>`` schedule."""
        return [name for name in schedulable() if isinstance(self.hyperparameters.get(name), str)]

    @property
    def schedule_floored(self) -> bool:
        """Whether ``schedule_min_timesteps`` stretches a ``lin_<x>`` schedule past this config's budget."""
        floor = self.schedule_min_timesteps
        return bool(self.scheduled) and floor is not None and floor > self.n_timesteps

    def as_dict(self) -> dict[str, Any]:
        """The config as the mapping of its YAML section (without the env id, which keys it)."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "env_id"}
        for name, value in out.items():
            if isinstance(value, Section):
                out[name] = value.as_dict()
        return copy.deepcopy({k: dict(v) if isinstance(v, Mapping) else v for k, v in out.items()})


def _check_env_kwargs(cfg: TrainConfig) -> None:
    unknown = sorted(set(cfg.env_kwargs) - set(env_class(cfg.env_id).kwarg_names()))
    if unknown:
        takes = sorted(env_class(cfg.env_id).kwarg_names())
        raise ValueError(f"unknown env_kwargs keys {unknown}: {cfg.env_id} takes {takes}")


# -- the rules between keys ----------------------------------------------------------------------------------


def _check_rules(cfg: TrainConfig) -> None:
    critic = cfg.env_kwargs.get("critic_observation", False)
    if (cfg.policy == ASYMMETRIC_POLICY) != (critic is True):
        raise ValueError(
            f"policy AsymmetricMlpPolicy needs env_kwargs.critic_observation true, and critic_observation true "
            f"needs policy AsymmetricMlpPolicy (an MlpPolicy's actor would read the simulator's state); got "
            f"policy {cfg.policy!r} with critic_observation {critic!r}"
        )
    if critic is True and cfg.pretrain is not None:
        raise ValueError("pretrain must be null with critic_observation: the warm start fits an MlpPolicy")
    policies = task(cfg.env_id).policies
    for section in (cfg.pretrain, cfg.residual):
        name = getattr(section, "policy", None)
        if name is not None and name not in policies:
            raise ValueError(f"{section.KEY}.policy must be one of {list(policies)}, got {name!r}")  # type: ignore[union-attr]
    if cfg.init_from is not None and cfg.pretrain is not None:
        raise ValueError("init_from and pretrain are both warm starts: set one of them to null")
    if cfg.residual is not None and cfg.pretrain is not None:
        raise ValueError(
            "residual and pretrain do not combine (a residual policy starts as its scripted policy): "
            "set pretrain to null"
        )


def interface_env_kwargs(env_kwargs: Mapping[str, Any], env_id: str) -> dict[str, Any]:
    """The policy interface env kwargs of task ``env_id`` (``POLICY_INTERFACE``), its defaults filled in."""
    cls = env_class(env_id)
    defaults = cls.kwarg_defaults()
    return {key: env_kwargs.get(key, defaults[key]) for key in cls.POLICY_INTERFACE}


def check_same_interface(
    cfg: TrainConfig, residual: Mapping[str, Any] | None, env_kwargs: Mapping[str, Any], target: str, source: str
) -> None:
    """A policy trained with ``cfg`` (called ``target`` in the error) must act as the policy it starts from
    (``source``, trained with ``residual`` and ``env_kwargs``) does: the same residual and policy interface
    env kwargs (``POLICY_INTERFACE``; :data:`GROWABLE_INTERFACE` may grow)."""
    why = "a policy's actions mean what they meant in training"
    mine_residual = None if cfg.residual is None else cfg.residual.as_dict()
    theirs_residual = None if residual is None else dict(residual)
    if theirs_residual != mine_residual:
        raise ValueError(f"{target} has residual={mine_residual!r}, {source} {theirs_residual!r}: {why}")
    theirs, mine = interface_env_kwargs(env_kwargs, cfg.env_id), interface_env_kwargs(cfg.env_kwargs, cfg.env_id)
    for name in theirs:
        if theirs[name] != mine[name] and GROWABLE_INTERFACE.get(name) != (theirs[name], mine[name]):
            raise ValueError(f"{target} has env_kwargs.{name}={mine[name]!r}, {source} {theirs[name]!r}: {why}")


# -- config files ----------------------------------------------------------------------------------------------


def load_train_config(path: str | Path, env_id: str | None = None) -> TrainConfig:
    """The training config of a YAML file: its section ``env_id`` (default: the file's one env id). A
    top-level ``base: <file>`` (relative to the config's folder) names a config this one changes: its
    section is merged over the base's (:func:`merge_config`), bases of bases too; a run's saved
    ``config.yaml`` is the merged result. A staged recipe is refused
    (:func:`pps_agents.ppo.recipe.load_recipe`)."""
    env_id = env_id or config_env_id(path)
    section = config_section(Path(path), env_id)
    if STAGES_KEY in section:
        names = [s.get("name") if isinstance(s, dict) else s for s in section[STAGES_KEY] or []]
        raise ValueError(
            f"{path} is a staged recipe ({', '.join(map(str, names))}): load it with "
            "pps_agents.ppo.recipe.load_recipe, whose stage(name).config is a stage's config"
        )
    return TrainConfig.parse(section, env_id, path)


def _override_target(out: dict[str, Any], keys: list[str], item: str) -> dict[str, Any]:
    """The mapping of ``out`` an override of the dotted ``keys`` sets its last key in: the first key a field of
    :class:`TrainConfig`, the next a field of its section, or any key of a mapping section."""
    names = [f.name for f in fields(TrainConfig) if f.name != "env_id"]
    if keys[0] not in names:
        raise ValueError(f"override {item!r}: unknown config key {keys[0]!r}; the keys are {names}")
    section = section_type(TrainConfig, keys[0])
    if section is not None and len(keys) > 1 and keys[1] not in {f.name for f in fields(section)}:
        raise ValueError(
            f"override {item!r}: {keys[0]} has no key {keys[1]!r}; its keys are {[f.name for f in fields(section)]}"
        )
    node = out
    for depth, name in enumerate(keys[:-1]):
        if depth > 0 and node.get(name) is None:
            node[name] = {}  # a section the config leaves at its defaults (validated below, as any value)
        if not isinstance(node.get(name), dict):
            raise ValueError(f"override {item!r}: {name!r} is not a section of the config")
        node = node[name]
    return node


def apply_overrides(cfg: TrainConfig, overrides: list[str]) -> TrainConfig:
    """``cfg`` with ``key.sub=value`` overrides (values parsed as YAML, ``3e-4`` as a number), validated; a key
    is a field of the config or of one of its sections, or any key of a mapping section."""
    out = cfg.as_dict()
    for item in overrides:
        if "=" not in item:
            raise ValueError(f"override {item!r} must look like key=value or key.sub=value")
        path, raw = item.split("=", 1)
        keys = path.split(".")
        _override_target(out, keys, item)[keys[-1]] = parse_value(raw)
    return TrainConfig.parse(out, cfg.env_id)

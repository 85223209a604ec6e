"""Training configuration: rl-zoo3 style YAML keyed by env id, parsed once into a frozen, typed
:class:`TrainConfig` whose errors name the key, the file and the allowed values.

The flat sections that go to stable-baselines3 as they are (``hyperparameters``, ``policy_kwargs``,
``normalize``, ``env_kwargs``, ``vec_env_kwargs``) stay mappings, as in rl-zoo3; the project's own
sections are typed: ``pretrain`` (:class:`PretrainSpec`), ``curriculum`` (:class:`Curriculum`),
``residual`` (:class:`ResidualSpec`).
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from dataclasses import MISSING, asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

import yaml

from pps_gym import task_ids
from pps_gym.envs import env_class
from pps_gym.envs.config_io import parse_value

from ..datasets import check_dataset_name
from ..resources import package_path
from ..tasks import task

__all__ = [
    "ASYMMETRIC_POLICY",
    "RESIDUAL_KEYS",
    "SCALE_RANGE",
    "Curriculum",
    "GROWABLE_INTERFACE",
    "PretrainSpec",
    "Recipe",
    "Stage",
    "ResidualSpec",
    "TrainConfig",
    "POLICY_NAMES",
    "DEFAULT_CONFIG",
    "SHIPPED_RECIPE",
    "KEY_DOCS",
    "STAGES_DOC",
    "VEC_ENVS",
    "config_env_id",
    "linear_schedule_start",
    "interface_env_kwargs",
    "load_recipe",
    "load_train_config",
    "merge_config",
    "apply_overrides",
    "validate_train_config",
]

#: the PPS-Insert-v0 training config a user starts from (one stage: the warm start and PPO)
DEFAULT_CONFIG = package_path("configs", "ppo_insert.yaml")
#: the staged recipe of the shipped policy (``make train``, pps-train's default)
SHIPPED_RECIPE = package_path("configs", "ppo_insert_recipe.yaml")

#: Training vector envs: ``pinned`` (``pps_agents.ppo.vec_env.PinnedSubprocVecEnv``: pinned, polling workers that
#: each step a group of envs), ``subproc`` (SB3's SubprocVecEnv) and ``dummy`` (all envs in the main process).
VEC_ENVS = ("pinned", "subproc", "dummy")

#: ``policy``: SB3's ``MlpPolicy``, or ``AsymmetricMlpPolicy`` (``pps_agents.ppo.asymmetric``: a critic that also
#: reads the simulator state ``env_kwargs.critic_observation`` appends, an actor that does not)
#: the asymmetric policy's name in a config (``pps_agents.ppo.asymmetric.AsymmetricActorCriticPolicy``)
ASYMMETRIC_POLICY = "AsymmetricMlpPolicy"
POLICY_NAMES = ("MlpPolicy", ASYMMETRIC_POLICY)

#: the type and range of each key a config must have (the fields of :class:`TrainConfig` without a default)
_SCHEMA: dict[str, Any] = {
    "n_envs": (int, 1, 64),
    "n_timesteps": (int, 1, 10**9),
    "policy": (str, POLICY_NAMES),
    "policy_kwargs": (dict,),
    "normalize": (dict,),
    "hyperparameters": (dict,),
    "env_kwargs": (dict,),
    "vec_env": (str, VEC_ENVS),
    "eval_freq": (int, 1, 10**9),
    "eval_episodes": (int, 1, 10**5),
    "eval_seed": (int, 0, 2**31 - 1),
    "checkpoint_freq": (int, 1, 10**9),
}
_HYPER = {
    "learning_rate",
    "n_steps",
    "batch_size",
    "n_epochs",
    "gamma",
    "gae_lambda",
    "clip_range",
    "ent_coef",
    "vf_coef",
    "max_grad_norm",
    "target_kl",
    "normalize_advantage",
}
#: keyword arguments each vector env accepts in ``vec_env_kwargs``
VEC_ENV_KWARGS = {
    "pinned": {"n_workers", "spin_wait", "pin_cpus", "start_method"},
    "subproc": {"start_method"},
    "dummy": set(),
}
_PRETRAIN = {"episodes": (1, 10**5), "epochs": (1, 10**4)}

#: the keys of a training config's ``residual`` section
RESIDUAL_KEYS = ("policy", "scale")
#: the correction's weight: 0 (excluded, that is the scripted policy) to 1 (the correction alone can
#: command any action)
SCALE_RANGE = (0.0, 1.0)


@dataclass(frozen=True)
class ResidualSpec:
    """What a residual policy corrects and by how much (``pps_agents.ppo.residual``).

    policy : the scripted base, one of the task's scripted policies (checked against the task's names
        where the env id is known: :func:`validate_train_config`, the residual env wrapper).
    scale : the correction's weight in (0, 1]: the env's action is ``clip(base + scale * correction, -1, 1)``.
    """

    policy: str
    scale: float

    def __post_init__(self) -> None:
        if not isinstance(self.policy, str) or not self.policy:
            raise ValueError(f"residual.policy must be the name of a scripted policy, got {self.policy!r}")
        low, high = SCALE_RANGE
        if isinstance(self.scale, bool) or not isinstance(self.scale, int | float) or not low < self.scale <= high:
            raise ValueError(f"residual.scale must be a number in ({low:g}, {high:g}], got {self.scale!r}")
        object.__setattr__(self, "scale", float(self.scale))

    @classmethod
    def from_config(cls, section: Any) -> ResidualSpec:
        """The spec of a training config's ``residual`` section (a mapping with exactly :data:`RESIDUAL_KEYS`)."""
        if not isinstance(section, dict) or set(section) != set(RESIDUAL_KEYS):
            raise ValueError(
                f"residual must be null or a mapping with exactly the keys {list(RESIDUAL_KEYS)}, got {section!r}"
            )
        return cls(section["policy"], section["scale"])


_NORMALIZE = {"norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma"}
_POLICY_KWARGS = {"net_arch", "log_std_init", "ortho_init", "activation_fn"}


@dataclass(frozen=True)
class PretrainSpec:
    """The behaviour-cloning warm start (``pps_agents.ppo.pretrain``), fitted for ``epochs`` at
    ``learning_rate``: on ``episodes`` of the task's scripted policy ``policy``, collected, or on the
    episodes of the Minari dataset ``dataset`` (``pps-collect``)."""

    epochs: int
    learning_rate: float
    policy: str | None = None
    episodes: int | None = None
    dataset: str | None = None

    def as_dict(self) -> dict[str, Any]:
        """The section as the config file has it (the keys of its form only)."""
        return {k: v for k, v in asdict(self).items() if v is not None}


@dataclass(frozen=True)
class Curriculum:
    """A success-driven curriculum over the task's uncertainties (as in Factory and IndustReal): training
    starts at difficulty ``start`` and moves up by ``step`` whenever the success rate of the last
    ``window`` training episodes reaches ``success_threshold``; evaluations always run the full task."""

    start: float
    step: float
    success_threshold: float
    window: int


#: what each key of a training config means (the docs' config-key reference is generated from this and the
#: schema; a test checks that every field of :class:`TrainConfig` has an entry)
KEY_DOCS: dict[str, str] = {
    "n_envs": "training envs stepped together (PPO's rollout is ``n_envs * hyperparameters.n_steps`` steps)",
    "n_timesteps": "the run's budget of env steps, a warm start's demonstrations included; in a staged recipe, "
    "each stage's own",
    "policy": "``MlpPolicy`` (SB3's), or ``AsymmetricMlpPolicy``: a critic that also reads the simulator state "
    "``env_kwargs.critic_observation`` appends, an actor that does not",
    "policy_kwargs": "SB3's policy keyword arguments: ``net_arch``, ``log_std_init``, ``ortho_init``, "
    "``activation_fn``",
    "normalize": "``VecNormalize``'s keyword arguments (``norm_obs``, ``norm_reward``, ``clip_obs``, ``clip_reward``, "
    "``gamma``); empty: no normalisation",
    "hyperparameters": "PPO's keyword arguments; ``learning_rate`` and ``clip_range`` also take rl-zoo3's ``lin_<x>``, "
    "a linear decay from x to 0 over the run",
    "env_kwargs": "keyword arguments of the task's env (see its page); exploration-only ones such as "
    "``start_shapes`` are left out of the evaluations",
    "vec_env": "``pinned`` (pinned polling workers, each stepping a group of envs), ``subproc`` (SB3's "
    "SubprocVecEnv) or ``dummy`` (all envs in the main process)",
    "eval_freq": "env steps between the training evaluations (deterministic, on held-out seeds from ``eval_seed``)",
    "eval_episodes": "episodes per training evaluation",
    "eval_seed": "the first seed of the training evaluations' episodes",
    "checkpoint_freq": "env steps between checkpoints (``checkpoints/ppo_<N>_steps.zip`` and the normalisation)",
    "pretrain": "a behaviour-cloning warm start: ``{policy, episodes, epochs, learning_rate}`` (a scripted policy's "
    "episodes, collected) or ``{dataset, epochs, learning_rate}`` (a Minari dataset's); null: none",
    "init_from": "a saved policy to start from (``pretrained``, a run folder, ``RUN@STEPS``): its parameters and "
    "normalisation; this config's hyperparameters, envs and budget",
    "torch_threads": "torch's threads in the learner; null: the CPUs the env workers leave free, at least 1",
    "vec_env_kwargs": "the vector env's keyword arguments (``pinned``: ``n_workers``, ``spin_wait``, ``pin_cpus``, "
    "``start_method``; ``subproc``: ``start_method``)",
    "curriculum": "a success-driven curriculum ``{start, step, success_threshold, window}``: the task's difficulty "
    "rises by ``step`` whenever the success rate of the last ``window`` training episodes reaches the threshold",
    "residual": "a residual policy ``{policy, scale}``: the action is ``clip(base + scale * correction)`` of a "
    "scripted ``policy``; null: the policy acts alone",
    "critic_warmup": "env steps at the start in which only the critic learns (the actor stays as it started)",
    "schedule_min_timesteps": "the fewest env steps over which a ``lin_<x>`` hyperparameter falls to 0: a run with "
    "a smaller budget trains the first part of that schedule (cutting the budget then does not speed up the "
    "decay), a longer one falls over its own budget; null: over the run's budget (rl-zoo3's ``lin_<x>``)",
}
#: the key of a config section that makes it a staged recipe (documented beside the keys)
STAGES_DOC = (
    "a staged recipe: a list of stages, each ``{name, <keys it changes>}``, run in order by one pps-train call; each "
    "stage's keys are merged over the config of the stage before it, and each later stage starts from the policy "
    "of the one before (so ``pretrain`` and ``init_from`` belong to the first)"
)


@dataclass(frozen=True)
class TrainConfig:
    """A validated training config of task ``env_id`` (see the module docstring and ``configs/``); build it
    with :meth:`parse`, :func:`load_train_config` or :func:`apply_overrides`, save it with :meth:`as_dict`."""

    env_id: str
    n_envs: int
    n_timesteps: int
    policy: str
    policy_kwargs: Mapping[str, Any]
    normalize: Mapping[str, Any]
    hyperparameters: Mapping[str, Any]
    env_kwargs: Mapping[str, Any]
    vec_env: str
    eval_freq: int
    eval_episodes: int
    eval_seed: int
    checkpoint_freq: int
    pretrain: PretrainSpec | None = None
    init_from: str | None = None
    torch_threads: int | None = None
    vec_env_kwargs: Mapping[str, Any] | None = None
    curriculum: Curriculum | None = None
    residual: ResidualSpec | None = None
    critic_warmup: int | None = None
    schedule_min_timesteps: int | None = None

    @classmethod
    def parse(cls, data: Mapping[str, Any], env_id: str, source: str | Path | None = None) -> TrainConfig:
        """The config of the mapping ``data`` for ``env_id``, validated (:func:`validate_train_config`); an
        error names ``source`` (the file) too."""
        try:
            checked = validate_train_config(copy.deepcopy(dict(data)), env_id)
        except ValueError as exc:
            raise ValueError(f"{source}: {exc}" if source is not None else str(exc)) from None
        sections: dict[str, Any] = {
            "pretrain": PretrainSpec(**checked["pretrain"]) if checked.get("pretrain") else None,
            "curriculum": Curriculum(**checked["curriculum"]) if checked.get("curriculum") else None,
            "residual": ResidualSpec.from_config(checked["residual"]) if checked.get("residual") else None,
        }
        own = {f.name for f in fields(cls)} - {"env_id", *sections}
        return cls(env_id=env_id, **{k: checked[k] for k in own if k in checked}, **sections)

    def __post_init__(self) -> None:
        validate_train_config(self.as_dict(), self.env_id)  # a config built by hand is checked too

    @property
    def scheduled(self) -> list[str]:
        """The hyperparameters given as a ``lin_<x>`` schedule."""
        return [name for name in SCHEDULABLE if isinstance(self.hyperparameters.get(name), str)]

    @property
    def schedule_floored(self) -> bool:
        """Whether ``schedule_min_timesteps`` stretches a ``lin_<x>`` schedule past this config's budget."""
        floor = self.schedule_min_timesteps
        return bool(self.scheduled) and floor is not None and floor > self.n_timesteps

    def as_dict(self) -> dict[str, Any]:
        """The config as the mapping of its YAML section (without the env id, which keys it)."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "env_id"}
        for name in ("curriculum", "residual"):
            if out[name] is not None:
                out[name] = asdict(out[name])
        if self.pretrain is not None:
            out["pretrain"] = self.pretrain.as_dict()
        return copy.deepcopy({k: dict(v) if isinstance(v, Mapping) else v for k, v in out.items()})


def _check_null_or_int(
    cfg: dict[str, Any], key: str, low: int, high: int, null_means: str = "", int_means: str = ""
) -> None:
    """``cfg[key]`` (absent: null) is null or an integer in [low, high]; the error says what each means."""
    value = cfg.get(key)
    if value is None or (isinstance(value, int) and not isinstance(value, bool) and low <= value <= high):
        return
    raise ValueError(f"{key} must be null{null_means} or an integer in [{low}, {high}]{int_means}, got {value!r}")


def validate_train_config(cfg: dict[str, Any], env_id: str) -> dict[str, Any]:
    """Check every key and value of a training config of ``env_id``; raise ``ValueError`` naming the key and
    the allowed values."""
    optional = {f.name for f in fields(TrainConfig) if f.default is not MISSING}  # may be absent or null
    unknown = sorted(set(cfg) - set(_SCHEMA) - optional)
    if unknown:
        raise ValueError(f"unknown config keys {unknown}; allowed: {sorted(set(_SCHEMA) | optional)}")
    missing = sorted(set(_SCHEMA) - set(cfg))
    if missing:
        raise ValueError(f"missing config keys {missing}")
    for key, spec in _SCHEMA.items():
        value = cfg[key]
        kind = spec[0]
        if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
            raise ValueError(f"{key} must be an integer, got {value!r}")
        if not isinstance(value, kind):
            raise ValueError(f"{key} must be a {kind.__name__}, got {value!r}")
        if kind is int and not spec[1] <= value <= spec[2]:
            raise ValueError(f"{key} must be in [{spec[1]}, {spec[2]}], got {value!r}")
        if kind is str and len(spec) > 1 and value not in spec[1]:
            raise ValueError(f"{key} must be one of {list(spec[1])}, got {value!r}")
    for key, allowed in (("hyperparameters", _HYPER), ("normalize", _NORMALIZE), ("policy_kwargs", _POLICY_KWARGS)):
        bad = sorted(set(cfg[key]) - allowed)
        if bad:
            raise ValueError(f"unknown {key} keys {bad}; allowed: {sorted(allowed)}")
    _validate_critic(cfg["policy"], cfg["env_kwargs"], cfg.get("pretrain"))
    policies = task(env_id).policies
    _validate_pretrain(cfg.get("pretrain"), policies)
    _validate_init_from(cfg.get("init_from"), cfg.get("pretrain"))
    _validate_curriculum(cfg.get("curriculum"))
    _validate_residual(cfg.get("residual"), cfg.get("pretrain"), policies)
    kwargs = cfg.get("vec_env_kwargs") or {}
    allowed_kwargs = VEC_ENV_KWARGS[cfg["vec_env"]]
    if not isinstance(kwargs, dict) or set(kwargs) - allowed_kwargs:
        raise ValueError(
            f"vec_env_kwargs must be a mapping with keys from {sorted(allowed_kwargs)} for vec_env "
            f"{cfg['vec_env']!r}, got {kwargs!r}"
        )
    _check_null_or_int(cfg, "critic_warmup", 0, 10**9, int_means=" (env steps in which only the critic learns)")
    _check_null_or_int(
        cfg,
        "schedule_min_timesteps",
        1,
        10**9,
        null_means=" (lin_<x> falls to 0 over the run's budget)",
        int_means=" (the fewest env steps it falls over)",
    )
    _check_null_or_int(cfg, "torch_threads", 1, 64, null_means=" (the CPUs the workers leave free, at least 1)")
    hp = cfg["hyperparameters"]
    for name in ("learning_rate", "gamma", "gae_lambda", "clip_range"):
        if name not in hp:
            continue
        value = linear_schedule_start(hp[name]) if name in SCHEDULABLE else hp[name]
        if not (isinstance(value, int | float) and not isinstance(value, bool) and 0 < value <= 1):
            schedule = " or 'lin_<number>' (rl-zoo3's linear decay to 0)" if name in SCHEDULABLE else ""
            raise ValueError(f"hyperparameters.{name} must be a number in (0, 1]{schedule}, got {hp[name]!r}")
    for name in ("n_steps", "batch_size", "n_epochs"):
        if name in hp and (not isinstance(hp[name], int) or hp[name] < 1):
            raise ValueError(f"hyperparameters.{name} must be a positive integer, got {hp[name]!r}")
    return cfg


#: hyperparameters that may be given as rl-zoo3's ``lin_<x>``: a linear decay from x to 0 over the run
SCHEDULABLE = ("learning_rate", "clip_range")


def linear_schedule_start(value: Any) -> Any:
    """The start value of ``lin_<x>`` (x as a float), or ``value`` unchanged when it is not such a string
    (an unparsable one comes back as the string, which the range check then rejects)."""
    if isinstance(value, str) and value.startswith("lin_"):
        try:
            return float(value[4:])
        except ValueError:
            return value
    return value


def _validate_critic(policy: str, env_kwargs: dict[str, Any], pre: Any) -> None:
    """``AsymmetricMlpPolicy`` and ``env_kwargs.critic_observation: true`` go together: without the entries
    there is nothing privileged to read, and an ``MlpPolicy``'s actor would read the simulator's state."""
    critic = env_kwargs.get("critic_observation", False)
    if (policy == ASYMMETRIC_POLICY) != (critic is True):
        raise ValueError(
            f"policy AsymmetricMlpPolicy needs env_kwargs.critic_observation true, and critic_observation true "
            f"needs policy AsymmetricMlpPolicy (an MlpPolicy's actor would read the simulator's state); got "
            f"policy {policy!r} with critic_observation {critic!r}"
        )
    if critic is True and pre:
        raise ValueError("pretrain must be null with critic_observation: the warm start fits an MlpPolicy")


def _validate_curriculum(cur: Any) -> None:
    """``curriculum``: null, or {start, step, success_threshold, window} (see ``pps_agents.callbacks.Curriculum``)."""
    if cur is None:
        return
    allowed = {"start", "step", "success_threshold", "window"}
    if not isinstance(cur, dict) or set(cur) != allowed:
        raise ValueError(f"curriculum must be null or a mapping with exactly the keys {sorted(allowed)}, got {cur!r}")
    for name, low, low_open in (("start", 0.0, False), ("step", 0.0, True), ("success_threshold", 0.0, True)):
        v = cur[name]
        if isinstance(v, bool) or not isinstance(v, int | float) or not (low < v <= 1 if low_open else low <= v <= 1):
            raise ValueError(f"curriculum.{name} must be a number in {'(' if low_open else '['}0, 1], got {v!r}")
    w = cur["window"]
    if isinstance(w, bool) or not isinstance(w, int) or not 1 <= w <= 10**5:
        raise ValueError(f"curriculum.window must be an integer in [1, 100000], got {w!r}")


def _validate_init_from(source: Any, pre: Any) -> None:
    """``init_from``: null, or the saved policy a run starts from (a spec as pps-eval takes it:
    ``pretrained``, a pps-train run directory or an rl-zoo3 folder); not with a ``pretrain`` warm start."""
    if source is None:
        return
    if not isinstance(source, str) or not source:
        raise ValueError(f"init_from must be null or a saved policy (pretrained, or a run directory), got {source!r}")
    if pre is not None:
        raise ValueError("init_from and pretrain are both warm starts: set one of them to null")


def _validate_residual(section: Any, pre: Any, policies: tuple[str, ...]) -> None:
    """``residual``: null, or {policy, scale} of a residual policy (:class:`ResidualSpec`, ``policy`` one of
    the task's scripted ``policies``); not with a ``pretrain`` warm start, whose demonstrations are the
    scripted policy's actions, not corrections."""
    if section is None:
        return
    spec = ResidualSpec.from_config(section)
    if spec.policy not in policies:
        raise ValueError(f"residual.policy must be one of {list(policies)}, got {spec.policy!r}")
    if pre is not None:
        raise ValueError(
            "residual and pretrain do not combine (a residual policy starts as its scripted policy): "
            "set pretrain to null"
        )


#: the key sets of a ``pretrain`` section: demonstrations collected from a scripted policy, or read from a dataset
_PRETRAIN_FORMS = ({"policy", "episodes", "epochs", "learning_rate"}, {"dataset", "epochs", "learning_rate"})


def _validate_pretrain(pre: Any, policies: tuple[str, ...]) -> None:
    """``pretrain``: null, or the behaviour-cloning warm start: {policy, episodes, epochs, learning_rate} (the
    task's scripted ``policy``, collected) or {dataset, epochs, learning_rate} (a Minari dataset's episodes)."""
    if pre is None:
        return
    if not isinstance(pre, dict):
        raise ValueError(f"pretrain must be null or a mapping, got {pre!r}")
    if set(pre) not in _PRETRAIN_FORMS:
        forms = " or ".join(str(sorted(form)) for form in _PRETRAIN_FORMS)
        raise ValueError(f"pretrain must have exactly the keys {forms}, got {sorted(pre)}")
    if "dataset" in pre:
        check_dataset_name(pre["dataset"])
    elif pre["policy"] not in policies:
        raise ValueError(f"pretrain.policy must be one of {list(policies)}, got {pre['policy']!r}")
    for name in [n for n in ("episodes", "epochs") if n in pre]:
        lo, hi = _PRETRAIN[name]
        v = pre[name]
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
            raise ValueError(f"pretrain.{name} must be an integer in [{lo}, {hi}], got {v!r}")
    lr = pre["learning_rate"]
    if isinstance(lr, bool) or not isinstance(lr, int | float) or not 0 < lr <= 1:
        raise ValueError(f"pretrain.learning_rate must be a number in (0, 1], got {lr!r}")


#: a training config's optional top-level key: the config file it changes (a path relative to its own folder)
BASE_KEY = "base"


def config_env_id(path: str | Path) -> str:
    """The env id a YAML training config is keyed by (its one top-level key besides ``base``, a registered id)."""
    data = yaml.safe_load(Path(path).read_text())
    keys = sorted(set(data) - {BASE_KEY}) if isinstance(data, dict) else []
    if len(keys) != 1 or keys[0] not in task_ids():
        raise ValueError(f"{path}: expected one top-level key, a registered env id ({sorted(task_ids())}), got {keys}")
    return keys[0]


def merge_config(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` applied: a mapping in both is merged key by key, anything else (a list, a
    value, a null) replaces what ``base`` has."""
    out = copy.deepcopy(base)
    for key, value in changes.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_config(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _config_section(path: Path, env_id: str, seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    """The unvalidated section ``env_id`` of the config file ``path``, merged over its ``base``'s."""
    if path.resolve() in seen:
        chain = " -> ".join(str(p) for p in (*seen, path.resolve()))
        raise ValueError(f"{path}: its base configs form a cycle: {chain}")
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or env_id not in data:
        raise ValueError(f"{path}: expected a mapping with the env id {env_id!r} as its top-level key")
    unknown = sorted(set(data) - {env_id, BASE_KEY})
    if unknown:
        raise ValueError(f"{path}: unknown top-level keys {unknown}; only {env_id!r} and {BASE_KEY!r} are allowed")
    section = data[env_id]
    if not isinstance(section, dict):
        raise ValueError(f"{path}: {env_id} must be a mapping of config keys, got {section!r}")
    if BASE_KEY not in data:
        return copy.deepcopy(section)
    base = data[BASE_KEY]
    if not isinstance(base, str) or not base:
        raise ValueError(
            f"{path}: {BASE_KEY} must be the path of a config file (relative to {path.parent}), got {base!r}"
        )
    base_path = path.parent / base
    if not base_path.is_file():
        raise ValueError(f"{path}: {BASE_KEY} {base!r} is not a file ({base_path})")
    return merge_config(_config_section(base_path, env_id, (*seen, path.resolve())), section)


def load_train_config(path: str | Path, env_id: str | None = None, stage: str | None = None) -> TrainConfig:
    """The training config of a YAML file: its section ``env_id`` (default: the file's one env id). A
    top-level ``base: <file>`` (relative to the config's folder) names a config this one changes: its
    section is merged over the base's (:func:`merge_config`), bases of bases too; a run's saved
    ``config.yaml`` is the merged result. A staged recipe (a section with ``stages``) gives the config of
    its stage ``stage``; :func:`load_recipe` gives all of them."""
    env_id = env_id or config_env_id(path)
    section = _config_section(Path(path), env_id)
    if STAGES_KEY not in section and stage is None:
        return TrainConfig.parse(section, env_id, path)
    recipe = _recipe(section, env_id, path)
    if stage is None:
        raise ValueError(
            f"{path} is a staged recipe ({', '.join(recipe.names)}): name one of its stages, or load it with "
            "load_recipe"
        )
    return recipe.stage(stage).config


def apply_overrides(cfg: TrainConfig, overrides: list[str]) -> TrainConfig:
    """``cfg`` with ``key.sub=value`` overrides (values parsed as YAML, ``3e-4`` as a number), validated."""
    out = cfg.as_dict()
    for item in overrides:
        if "=" not in item:
            raise ValueError(f"override {item!r} must look like key=value or key.sub=value")
        path, raw = item.split("=", 1)
        keys = path.split(".")
        node = out
        for depth, k in enumerate(keys[:-1]):
            if depth > 0 and node.get(k) is None:
                node[k] = {}  # a section the config leaves at its defaults (validated below, as any value)
            if not isinstance(node.get(k), dict):
                raise ValueError(f"override {item!r}: {k!r} is not a section of the config")
            node = node[k]
        node[keys[-1]] = parse_value(raw)
    return TrainConfig.parse(out, cfg.env_id)


#: a training config section's key that makes it a staged recipe: a list of stages run in order
STAGES_KEY = "stages"
#: what names a stage (its run folder is ``stages/<index>_<name>``)
STAGE_NAME = re.compile(r"[a-z][a-z0-9_]{0,39}")
#: config keys of the first stage only: every later stage starts from the policy of the stage before it
FIRST_STAGE_ONLY = ("pretrain", "init_from")

#: interface env kwargs a fine-tune may change from its source's: a symmetric policy's critic may grow the
#: critic's inputs (``pps_agents.ppo.asymmetric``); its actor reads the same observation entries
GROWABLE_INTERFACE = {"critic_observation": (False, True)}


def interface_env_kwargs(env_kwargs: Mapping[str, Any], env_id: str) -> dict[str, Any]:
    """The policy interface env kwargs of task ``env_id`` (``POLICY_INTERFACE``), its defaults filled in."""
    cls = env_class(env_id)
    defaults = cls.kwarg_defaults()
    return {key: env_kwargs.get(key, defaults[key]) for key in cls.POLICY_INTERFACE}


@dataclass(frozen=True)
class Stage:
    """One stage of a :class:`Recipe`: its name and its training config. A later stage's config has no
    ``init_from``: the recipe's runner (``pps_agents.ppo.recipe``) starts it from the stage before."""

    name: str
    config: TrainConfig


@dataclass(frozen=True)
class Recipe:
    """What one ``pps-train`` call trains: a single config (``staged`` False: one stage, run in the run
    folder itself), or the ``stages`` of a staged recipe, run in order, each fine-tuning the policy of the
    one before, each in its own folder ``stages/<index>_<name>`` of the run."""

    env_id: str
    stages: tuple[Stage, ...]
    staged: bool

    def __post_init__(self) -> None:
        if not self.stages:
            raise ValueError("a recipe needs at least one stage")
        for before, after in zip(self.stages, self.stages[1:], strict=False):
            _check_stage_follows(before, after, self.env_id)

    @property
    def names(self) -> list[str]:
        """The stages' names, in order."""
        return [s.name for s in self.stages]

    @property
    def n_timesteps(self) -> int:
        """The env steps of every stage together (the first's demonstrations included)."""
        return sum(s.config.n_timesteps for s in self.stages)

    def stage(self, name: str) -> Stage:
        """The stage called ``name``."""
        for s in self.stages:
            if s.name == name:
                return s
        raise ValueError(f"stage must be one of {self.names}, got {name!r}")

    @classmethod
    def single(cls, cfg: TrainConfig) -> Recipe:
        """The recipe of one config, run in the run folder itself."""
        return cls(cfg.env_id, (Stage("train", cfg),), staged=False)

    def with_overrides(self, overrides: list[str]) -> Recipe:
        """The recipe with ``key.sub=value`` overrides (:func:`apply_overrides`) applied to every stage, those of
        :data:`FIRST_STAGE_ONLY` to the first only; a staged recipe's ``n_timesteps`` is each stage's own
        and cannot be overridden."""
        if not self.staged:
            return Recipe.single(apply_overrides(self.stages[0].config, overrides))
        keys = [item.split("=", 1)[0].split(".")[0] for item in overrides]
        if "n_timesteps" in keys:
            raise ValueError(
                f"n_timesteps cannot be overridden in a staged recipe: each of its stages ({', '.join(self.names)}) "
                "has its own budget in the file"
            )
        first = [item for item, key in zip(overrides, keys, strict=True) if key in FIRST_STAGE_ONLY]
        every = [item for item, key in zip(overrides, keys, strict=True) if key not in FIRST_STAGE_ONLY]
        stages = [
            Stage(s.name, apply_overrides(s.config, every + (first if i == 0 else [])))
            for i, s in enumerate(self.stages)
        ]
        return Recipe(self.env_id, tuple(stages), staged=True)

    def capped(self, max_timesteps: int) -> Recipe:
        """The recipe with every stage's budget at most ``max_timesteps`` env steps (a short trial of it)."""
        if isinstance(max_timesteps, bool) or not isinstance(max_timesteps, int) or max_timesteps < 1:
            raise ValueError(f"max_timesteps must be an integer >= 1, got {max_timesteps!r}")
        stages = tuple(
            Stage(s.name, replace(s.config, n_timesteps=min(s.config.n_timesteps, max_timesteps))) for s in self.stages
        )
        return Recipe(self.env_id, stages, staged=self.staged)

    def as_dict(self) -> dict[str, Any]:
        """The recipe as resolved configs, stage by stage (what a staged run records)."""
        return {"stages": [{"name": s.name, "config": s.config.as_dict()} for s in self.stages]}

    def difference(self, other: Recipe) -> str | None:
        """The first difference between this recipe and ``other`` in words (a stage's name or a resolved
        config key, dotted, with both values), or None when they train the same."""
        if self.names != other.names:
            return f"the stages are {self.names} here, {other.names} there"
        for mine, theirs in zip(self.stages, other.stages, strict=True):
            here, there = _flatten(_as_trained(mine.config)), _flatten(_as_trained(theirs.config))
            for key in sorted(set(here) | set(there)):
                value, other_value = here.get(key, "unset"), there.get(key, "unset")
                if value != other_value:
                    return f"stage {mine.name!r} has {key}={value!r} here, {other_value!r} there"
        return None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], env_id: str) -> Recipe:
        """The staged recipe :meth:`as_dict` wrote."""
        stages = tuple(Stage(s["name"], TrainConfig.parse(s["config"], env_id)) for s in data["stages"])
        return cls(env_id, stages, staged=True)


def _as_trained(cfg: TrainConfig) -> dict[str, Any]:
    """``cfg.as_dict()`` with settings that train the same written the same: a ``schedule_min_timesteps`` that
    the budget reaches, or that has no ``lin_<x>`` hyperparameter to act on, is null."""
    out = cfg.as_dict()
    if not cfg.schedule_floored:
        out["schedule_min_timesteps"] = None
    return out


def _flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested mapping as dotted keys and their values."""
    flat: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, Mapping) and value:
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _check_stage_follows(before: Stage, after: Stage, env_id: str) -> None:
    """A stage's policy must act as the one it starts from does: the same residual and policy interface."""
    first, then = before.config, after.config
    if first.residual != then.residual:
        raise ValueError(
            f"stage {after.name!r} has residual {then.residual!r}, the stage before it {first.residual!r}: a "
            "policy's actions mean what they meant in training"
        )
    theirs, mine = interface_env_kwargs(first.env_kwargs, env_id), interface_env_kwargs(then.env_kwargs, env_id)
    for key in theirs:
        if theirs[key] != mine[key] and GROWABLE_INTERFACE.get(key) != (theirs[key], mine[key]):
            raise ValueError(
                f"stage {after.name!r} has env_kwargs.{key}={mine[key]!r}, the stage before it {theirs[key]!r}: a "
                "policy's actions mean what they meant in training"
            )


def _stage_name(entry: Any, index: int, source: str | Path, seen: list[str]) -> str:
    name = entry.get("name") if isinstance(entry, dict) else None
    if not isinstance(name, str) or not STAGE_NAME.fullmatch(name):
        raise ValueError(
            f"{source}: stages[{index}] must be a mapping with a name of lower-case letters, digits and _ (at most "
            f"40, a letter first) and the config keys it changes, got {entry!r}"
        )
    if name in seen:
        raise ValueError(f"{source}: stage names must be distinct, {name!r} is there twice")
    return name


def _recipe(section: dict[str, Any], env_id: str, source: str | Path) -> Recipe:
    """The staged recipe of a config section with ``stages``: each stage's keys merged over the config of the
    stage before it (the first's over the section's other keys)."""
    entries = section.get(STAGES_KEY)
    if not isinstance(entries, list) or not entries:
        raise ValueError(f"{source}: {STAGES_KEY} must be a non-empty list of stages, got {entries!r}")
    current = {k: v for k, v in section.items() if k != STAGES_KEY}
    stages: list[Stage] = []
    for index, entry in enumerate(entries):
        name = _stage_name(entry, index, source, [s.name for s in stages])
        changes = {k: v for k, v in entry.items() if k != "name"}
        if STAGES_KEY in changes:
            raise ValueError(f"{source}: stage {name!r} cannot have stages of its own")
        if index and set(changes) & set(FIRST_STAGE_ONLY):
            raise ValueError(
                f"{source}: stage {name!r} sets {sorted(set(changes) & set(FIRST_STAGE_ONLY))}: a later stage starts "
                f"from the policy of the stage before it, so {' and '.join(FIRST_STAGE_ONLY)} belong to the first stage"
            )
        current = merge_config(current, changes)
        if index:
            current = {**current, "pretrain": None, "init_from": None}
        stages.append(Stage(name, TrainConfig.parse(current, env_id, f"{source}, stage {name!r}")))
    return Recipe(env_id, tuple(stages), staged=True)


def load_recipe(path: str | Path, env_id: str | None = None) -> Recipe:
    """What ``pps-train --config path`` trains: the file's staged recipe, or its one config as a recipe of
    one stage (:meth:`Recipe.single`). Errors name the file, the stage and the key."""
    env_id = env_id or config_env_id(path)
    section = _config_section(Path(path), env_id)
    if STAGES_KEY not in section:
        return Recipe.single(TrainConfig.parse(section, env_id, path))
    return _recipe(section, env_id, path)

"""rl-zoo3 interoperability: the zoo's hyperparameter file from a pps-train config, and a saved run in
the zoo's folder layout so that ``rl_zoo3.enjoy`` plays it with its normalisation.

``python -m pps_agents.zoo config`` prints ``configs/rl_zoo3/ppo.yml`` (derived from
``configs/ppo_insert.yaml``; a test keeps the two equal). ``python -m pps_agents.zoo export pretrained
--folder logs`` writes ``logs/ppo/PPS-Insert-v0_<N>/`` (``PPS-Insert-v0.zip``, and in
``PPS-Insert-v0/`` the ``vecnormalize.pkl`` and a flat ``config.yml`` with ``normalize``), then::

    python -m rl_zoo3.enjoy --algo ppo --env PPS-Insert-v0 --gym-packages pps_gym -f logs --exp-id <N>

A residual run (``residual``) becomes the zoo's ``env_wrapper``. What the zoo's format cannot express:
the behaviour-cloning warm start (``pretrain``), the critic's warm-up (``critic_warmup``), the floor of the
``lin_<x>`` schedules (``schedule_min_timesteps``), the pinned vector env (``vec_env``, ``vec_env_kwargs``,
``torch_threads``) and the held-out evaluation seeds (``eval_*``); see the docs' training page.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
from dataclasses import asdict
from pathlib import Path
from typing import Any

import yaml
from torch import nn

from .ppo.asymmetric import ASYMMETRIC_POLICY_PATH, actor_inputs
from .ppo.config import ASYMMETRIC_POLICY, DEFAULT_CONFIG, TrainConfig, load_train_config, policy_class
from .resources import package_path
from .runs import CONFIG, RESIDUAL_WRAPPER, VECNORMALIZE, find_run, read_run_config
from .schema import resolve_kwargs

__all__ = ["ZOO_CONFIG", "export_run", "zoo_hyperparameters", "main"]

#: rl-zoo3's hyperparameter file of the tasks (``configs/rl_zoo3/ppo.yml``), exported from the training configs
ZOO_CONFIG = package_path("configs", "rl_zoo3", "ppo.yml")
ALGO = "ppo"


def zoo_hyperparameters(cfg: TrainConfig) -> dict[str, Any]:
    """The flat rl-zoo3 hyperparameters (the entry of ``cfg``'s env id) of a pps-train config. The asymmetric
    policy goes by its class path, which rl-zoo3 imports, with its ``actor_inputs``."""
    policy, policy_kwargs = cfg.policy, dict(cfg.policy_kwargs)
    if policy == ASYMMETRIC_POLICY:
        policy, policy_kwargs = ASYMMETRIC_POLICY_PATH, {**policy_kwargs, "actor_inputs": actor_inputs(cfg.env_id)}
    flat: dict[str, Any] = {
        "n_envs": cfg.n_envs,
        "n_timesteps": cfg.n_timesteps,
        "policy": policy,
        # as a string: the zoo then plays with raw rewards (it sets norm_reward from --norm-reward)
        "normalize": _call("dict", dict(cfg.normalize)) if cfg.normalize else False,
        "policy_kwargs": _zoo_policy_kwargs(policy_kwargs, cfg.policy),
    }
    if cfg.env_kwargs:
        flat["env_kwargs"] = dict(cfg.env_kwargs)
    if cfg.residual is not None:  # the zoo wraps each env with it, in training and in enjoy
        flat["env_wrapper"] = [{RESIDUAL_WRAPPER: asdict(cfg.residual)}]
    flat.update(cfg.hyperparameters)
    return flat


def _zoo_policy_kwargs(policy_kwargs: dict[str, Any], policy: str) -> dict[str, Any] | str:
    """``policy_kwargs`` as the zoo takes them: a mapping, or, when a class is named by a string
    (``activation_fn: ReLU``), the ``dict(...)`` text the zoo evaluates, with the class as ``nn.<name>``."""
    classes = resolve_kwargs(policy_kwargs, policy_class(policy))
    named = {k for k, v in classes.items() if isinstance(v, type)}
    if not named:
        return policy_kwargs
    for k in named:
        if getattr(nn, classes[k].__name__, None) is not classes[k]:
            raise ValueError(f"policy_kwargs.{k}: rl-zoo3 names classes of torch.nn only, got {classes[k]!r}")
    items = [f"{k}=nn.{classes[k].__name__}" if k in named else f"{k}={v!r}" for k, v in policy_kwargs.items()]
    return f"dict({', '.join(items)})"


def _call(name: str, kwargs: dict[str, Any]) -> str:
    """``name(k=v, ...)`` with Python literals: the string form the zoo evaluates."""
    return f"{name}({', '.join(f'{k}={v!r}' for k, v in kwargs.items())})"


def _next_experiment(folder: Path, env_id: str) -> Path:
    """``folder/ppo/<env_id>_<N>`` with N one above the highest there (the zoo's numbering)."""
    ids = [0]
    for path in (folder / ALGO).glob(f"{env_id}_*"):
        m = re.fullmatch(rf"{re.escape(env_id)}_(\d+)", path.name)
        if m and path.is_dir():
            ids.append(int(m.group(1)))
    return folder / ALGO / f"{env_id}_{max(ids) + 1}"


def export_run(spec: str, folder: Path) -> Path:
    """Copy a pps-train run (``pretrained`` or a run directory) into rl-zoo3's layout under ``folder``;
    returns the experiment folder."""
    run = find_run(spec)
    saved = run.folder / CONFIG
    if not saved.exists():
        raise ValueError(f"{spec!r} has no {CONFIG}: only pps-train runs can be exported")
    env_id, data, _ = read_run_config(saved)
    hyperparameters = zoo_hyperparameters(TrainConfig.parse(data, env_id, saved))  # before anything is written
    exp = _next_experiment(folder, env_id)
    stats = exp / env_id
    stats.mkdir(parents=True)
    shutil.copyfile(run.model, exp / f"{env_id}.zip")
    if run.vecnormalize is not None:
        shutil.copyfile(run.vecnormalize, stats / VECNORMALIZE)
    (stats / "config.yml").write_text(yaml.safe_dump(hyperparameters, sort_keys=True))
    return exp


def config_text() -> str:
    """The text of ``configs/rl_zoo3/ppo.yml``: the default pps-train config in the zoo's format."""
    header = (
        "# rl-zoo3 hyperparameters for PPS-Insert-v0, derived from configs/ppo_insert.yaml by\n"
        "# `python -m pps_agents.zoo config` (a test keeps them equal). PPO from scratch: the zoo has no\n"
        "# warm start. Train: python -m rl_zoo3.train --algo ppo --env PPS-Insert-v0 --gym-packages pps_gym \\\n"
        "#   -conf configs/rl_zoo3/ppo.yml\n"
    )
    cfg = load_train_config(DEFAULT_CONFIG)
    return header + yaml.safe_dump({cfg.env_id: zoo_hyperparameters(cfg)}, sort_keys=False)


def main(argv: list[str] | None = None) -> int:
    """``python -m pps_agents.zoo {config,export}``."""
    parser = argparse.ArgumentParser(prog="python -m pps_agents.zoo", description="rl-zoo3 interoperability")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("config", help="print the rl-zoo3 hyperparameter file of the default config")
    export = sub.add_parser("export", help="copy a pps-train run into rl-zoo3's folder layout")
    export.add_argument("run", help="'pretrained' or a pps-train run directory")
    export.add_argument("--folder", type=Path, default=Path("logs"), help="rl-zoo3 log folder (default logs)")
    args = parser.parse_args(argv)
    if args.command == "config":
        sys.stdout.write(config_text())
        return 0
    try:
        exp = export_run(args.run, args.folder)
    except ValueError as exc:
        parser.error(str(exc))
    env_id, exp_id = exp.name.rsplit("_", 1)
    print(
        f"wrote {exp}; play it with: python -m rl_zoo3.enjoy --algo {ALGO} --env {env_id} --gym-packages pps_gym "
        f"-f {args.folder} --exp-id {exp_id}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""PPO training on PPS-Insert-v0 (stable-baselines3): ``pps-train`` or ``python -m agents.train``.

Each run directory holds ``config.yaml`` (the resolved configuration), ``checkpoints/``, ``model.zip``,
``vecnormalize.pkl``, ``eval_log.csv`` (success rate and contact forces on held-out seeds), ``tb/``
(TensorBoard) and, with a ``pretrain`` section, ``pretrain.yaml`` (the behaviour-cloning warm start:
demonstration steps, their success rate, the fit's losses). ``n_timesteps`` is the run's whole budget of
environment steps, demonstrations included. ``--resume RUN_DIR`` continues from the newest checkpoint;
Ctrl-C saves before exiting.
"""

from __future__ import annotations

import argparse
import csv
import re
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .config import DEFAULT_CONFIG, apply_overrides, load_train_config, validate_train_config
from .pretrain import DEMO_SEED, RECORD, collect_demonstrations, demo_steps, warm_start

__all__ = ["train", "main", "latest_checkpoint"]

ENV_ID = "PPS-Insert-v0"
MAKE_ID = f"pps_gym:{ENV_ID}"  # the module prefix makes subprocess workers import pps_gym (registration)
MONITOR_KEYS = ("is_success", "peak_contact_force")


def _callbacks(cfg: dict[str, Any], run: Path, eval_env: Any) -> list[Any]:
    from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback

    class InsertEvalCallback(EvalCallback):
        """EvalCallback that also records the peak contact force of each evaluation episode."""

        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self._forces: list[float] = []

        def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
            super()._log_success_callback(locals_, globals_)
            if locals_["done"]:
                self._forces.append(float(locals_["info"].get("peak_contact_force", np.nan)))

        def _on_step(self) -> bool:
            evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
            if evaluating:
                self._forces = []
            keep_going = super()._on_step()
            if evaluating:
                success = float(np.mean(self._is_success_buffer)) if self._is_success_buffer else float("nan")
                force = float(np.mean(self._forces)) if self._forces else float("nan")
                self.logger.record("eval/mean_peak_contact_force", force)
                new = not (run / "eval_log.csv").exists()
                with open(run / "eval_log.csv", "a", newline="") as fh:
                    writer = csv.writer(fh)
                    if new:
                        writer.writerow(["timesteps", "mean_reward", "success_rate", "mean_peak_contact_force"])
                    writer.writerow([self.num_timesteps, self.last_mean_reward, success, force])
            return keep_going

    n_envs = cfg["n_envs"]
    return [
        InsertEvalCallback(
            eval_env,
            n_eval_episodes=cfg["eval_episodes"],
            eval_freq=max(cfg["eval_freq"] // n_envs, 1),
            best_model_save_path=str(run / "best"),
            log_path=str(run / "eval"),
            deterministic=True,
            verbose=0,
        ),
        CheckpointCallback(
            save_freq=max(cfg["checkpoint_freq"] // n_envs, 1),
            save_path=str(run / "checkpoints"),
            name_prefix="ppo",
            save_vecnormalize=True,
        ),
    ]


def _vec_envs(cfg: dict[str, Any], seed: int) -> tuple[Any, Any]:
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    cls = SubprocVecEnv if cfg["vec_env"] == "subproc" else DummyVecEnv
    venv = make_vec_env(
        MAKE_ID,
        n_envs=cfg["n_envs"],
        seed=seed,
        vec_env_cls=cls,
        env_kwargs=cfg["env_kwargs"],
        monitor_kwargs={"info_keywords": MONITOR_KEYS},
    )
    eval_env = make_vec_env(
        MAKE_ID,
        n_envs=1,
        seed=cfg["eval_seed"],
        vec_env_cls=DummyVecEnv,
        env_kwargs=cfg["env_kwargs"],
        monitor_kwargs={"info_keywords": MONITOR_KEYS},
    )
    norm = cfg["normalize"]
    venv = VecNormalize(venv, **norm) if norm else venv
    eval_env = (
        VecNormalize(
            eval_env,
            training=False,
            norm_obs=norm.get("norm_obs", True),
            norm_reward=False,
            clip_obs=norm.get("clip_obs", 10.0),
        )
        if norm
        else eval_env
    )
    return venv, eval_env


def latest_checkpoint(run: Path) -> tuple[Path, Path | None]:
    """Newest ``checkpoints/ppo_<N>_steps.zip`` of a run and its normalisation stats."""
    found = []
    for p in (run / "checkpoints").glob("ppo_*_steps.zip"):
        m = re.fullmatch(r"ppo_(\d+)_steps\.zip", p.name)
        if m:
            found.append((int(m.group(1)), p))
    if not found:
        raise FileNotFoundError(f"no checkpoint in {run / 'checkpoints'} to resume from")
    steps, path = max(found)
    stats = run / "checkpoints" / f"ppo_vecnormalize_{steps}_steps.pkl"
    return path, stats if stats.exists() else None


def _pretrain(model: Any, venv: Any, cfg: dict[str, Any], run: Path, seed: int) -> None:
    pre = cfg["pretrain"]
    t0 = time.perf_counter()
    demos = collect_demonstrations(pre["policy"], pre["episodes"], DEMO_SEED + 100_000 * seed, cfg["env_kwargs"])
    losses = warm_start(model, venv, demos, pre["epochs"], pre["learning_rate"], seed=seed)
    record = {
        "policy": pre["policy"],
        "episodes": pre["episodes"],
        "demo_steps": demos.steps,
        "demo_success_rate": float(demos.successes.mean()),
        **losses,
        "seconds": round(time.perf_counter() - t0, 1),
    }
    (run / RECORD).write_text(yaml.safe_dump(record, sort_keys=False))


def train(cfg: dict[str, Any], run: Path, seed: int, resume: bool = False, progress_bar: bool = True) -> Path:
    """Train (or resume) into ``run``; returns the path of the saved model."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    cfg = validate_train_config(cfg)
    run.mkdir(parents=True, exist_ok=True)
    venv, eval_env = _vec_envs(cfg, seed)
    if resume:
        ckpt, stats = latest_checkpoint(run)
        if stats is not None and isinstance(venv, VecNormalize):
            venv = VecNormalize.load(str(stats), venv.venv)
        model = PPO.load(str(ckpt), env=venv, tensorboard_log=str(run / "tb"), seed=seed)
    else:
        (run / "config.yaml").write_text(yaml.safe_dump({ENV_ID: cfg, "seed": seed}, sort_keys=False))
        model = PPO(
            cfg["policy"],
            venv,
            seed=seed,
            policy_kwargs=cfg["policy_kwargs"] or None,
            tensorboard_log=str(run / "tb"),
            verbose=0,
            device="cpu",
            **cfg["hyperparameters"],
        )
        if cfg.get("pretrain"):
            _pretrain(model, venv, cfg, run, seed)
    remaining = max(cfg["n_timesteps"] - demo_steps(run) - model.num_timesteps, 0)
    callbacks = _callbacks(cfg, run, eval_env)
    interrupted = False
    try:
        model.learn(
            total_timesteps=remaining,
            callback=callbacks,
            reset_num_timesteps=not resume,
            progress_bar=progress_bar,
            tb_log_name="ppo",
        )
    except KeyboardInterrupt:
        interrupted = True
    finally:
        model.save(str(run / "model.zip"))
        if isinstance(venv, VecNormalize):
            venv.save(str(run / "vecnormalize.pkl"))
        venv.close()
        eval_env.close()
    if interrupted:
        print(f"interrupted: saved {run / 'model.zip'} at {model.num_timesteps} steps; resume with --resume {run}")
    return run / "model.zip"


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-train``."""
    parser = argparse.ArgumentParser(prog="pps-train", description="PPO on PPS-Insert-v0")
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="rl-zoo3 style YAML")
    parser.add_argument("--run-dir", type=Path, help="output folder (default runs/ppo_insert_<time>_s<seed>)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-timesteps", type=int)
    parser.add_argument("--n-envs", type=int)
    parser.add_argument("--vec-env", choices=["subproc", "dummy"])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config key")
    parser.add_argument("--resume", type=Path, metavar="RUN_DIR", help="continue a run from its last checkpoint")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        if args.resume:
            saved = yaml.safe_load((args.resume / "config.yaml").read_text())
            cfg, seed, run = saved[ENV_ID], int(saved.get("seed", args.seed)), args.resume
        else:
            cfg, seed = load_train_config(args.config), args.seed
            run = args.run_dir or Path("runs") / f"ppo_insert_{time.strftime('%Y%m%d-%H%M%S')}_s{seed}"
        overrides = list(args.set)
        for key, value in (("n_timesteps", args.n_timesteps), ("n_envs", args.n_envs), ("vec_env", args.vec_env)):
            if value is not None:
                overrides.append(f"{key}={value}")
        cfg = apply_overrides(cfg, overrides)
    except (ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    if args.resume:
        (run / "config.yaml").write_text(yaml.safe_dump({ENV_ID: cfg, "seed": seed}, sort_keys=False))
    t0 = time.perf_counter()
    path = train(cfg, run, seed, resume=bool(args.resume), progress_bar=not args.no_progress)
    print(f"saved {path} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

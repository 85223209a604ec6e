"""rl-zoo3: its hyperparameter file trains, and rl_zoo3.enjoy plays runs with their normalisation."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml
from pps_agents.ppo.asymmetric import AsymmetricActorCriticPolicy
from pps_agents.ppo.config import DEFAULT_CONFIG, SHIPPED_RECIPE, load_train_config
from pps_agents.ppo.recipe import load_recipe
from pps_agents.ppo.trained import TrainedPolicy
from pps_agents.runs import find_run
from pps_agents.zoo import ZOO_CONFIG, config_text, export_run, main, zoo_hyperparameters

ENV = ["--algo", "ppo", "--env", "PPS-Insert-v0", "--gym-packages", "pps_gym"]


def _zoo(module: str, args: list[str], cwd: Path) -> str:
    done = subprocess.run(
        [sys.executable, "-m", f"rl_zoo3.{module}", *ENV, *args], cwd=cwd, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


def test_zoo_file_is_the_default_config_in_the_zoos_format():
    assert ZOO_CONFIG.read_text() == config_text()
    entry = yaml.safe_load(ZOO_CONFIG.read_text())["PPS-Insert-v0"]
    cfg = load_train_config(DEFAULT_CONFIG)
    assert entry == zoo_hyperparameters(cfg)
    assert {k: entry[k] for k in cfg.hyperparameters} == cfg.hyperparameters
    assert entry["normalize"] == "dict(norm_obs=True, norm_reward=True, clip_obs=10.0, gamma=0.99)"
    assert eval(entry["normalize"]) == cfg.normalize  # the zoo evaluates the string
    assert "pretrain" not in entry and "vec_env" not in entry


def test_the_asymmetric_policy_goes_to_the_zoo_by_its_class_path():
    from rl_zoo3.utils import get_class_by_name

    cfg = load_recipe(SHIPPED_RECIPE).stage("patient_critic").config
    entry = zoo_hyperparameters(cfg)
    assert get_class_by_name(entry["policy"]) is AsymmetricActorCriticPolicy  # as the zoo imports it
    assert entry["policy_kwargs"] == {"net_arch": [128, 128], "log_std_init": -1.5, "actor_inputs": 33}
    assert entry["env_kwargs"]["critic_observation"] is True


def test_rl_zoo3_trains_from_the_file_and_enjoy_plays_with_normalisation(tmp_path):
    tiny = ["-n", "256", "--seed", "1", "--eval-freq", "-1", "-params", "n_envs:2", "n_steps:64", "batch_size:64"]
    _zoo("train", ["-conf", str(ZOO_CONFIG), "--log-folder", "logs", *tiny], tmp_path)
    exp = tmp_path / "logs" / "ppo" / "PPS-Insert-v0_1"
    assert (exp / "PPS-Insert-v0.zip").exists() and (exp / "PPS-Insert-v0" / "vecnormalize.pkl").exists()
    out = _zoo("enjoy", ["-f", "logs", "--exp-id", "1", "--no-render", "-n", "60"], tmp_path)
    assert "Loading running average" in out
    # pps-eval reads the zoo's folder too, normalisation included
    import gymnasium as gym

    env = gym.make("PPS-Insert-v0")
    policy = TrainedPolicy(find_run(str(exp)), env)
    assert policy.normalisation is not None
    obs, _ = env.reset(seed=0)
    assert np.all(np.abs(policy(obs)) <= 1.0)
    env.close()


def test_exported_shipped_policy_plays_in_enjoy_with_its_normalisation(tmp_path, capsys):
    assert main(["export", "pretrained", "--folder", str(tmp_path / "logs")]) == 0
    assert "--exp-id 1" in capsys.readouterr().out
    assert export_run("pretrained", tmp_path / "logs").name == "PPS-Insert-v0_2"  # the zoo's numbering
    out = _zoo("enjoy", ["-f", "logs", "--exp-id", "1", "--no-render", "-n", "400", "--deterministic"], tmp_path)
    assert "Loading running average" in out
    rate = float(re.search(r"Success rate: ([\d.]+)%", out).group(1))
    assert rate >= 80.0, out[-1000:]  # without its normalisation the shipped policy scores 0 %


def test_an_activation_named_in_the_config_reaches_the_zoo_as_the_class_it_evaluates():
    from pps_agents.ppo.config import apply_overrides
    from torch import nn

    cfg = apply_overrides(load_train_config(DEFAULT_CONFIG), ["policy_kwargs.activation_fn=torch.nn.ReLU"])
    text = zoo_hyperparameters(cfg)["policy_kwargs"]
    assert isinstance(text, str) and "activation_fn=nn.ReLU" in text
    assert eval(text, {"nn": nn})["activation_fn"] is nn.ReLU  # as rl-zoo3's ExperimentManager evaluates it
    plain = load_train_config(DEFAULT_CONFIG)
    assert zoo_hyperparameters(plain)["policy_kwargs"] == dict(plain.policy_kwargs)  # no class: a mapping

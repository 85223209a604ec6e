"""The shipped policy: present, small, reproducible from the default config, and runnable."""

import numpy as np
import yaml

from agents.config import load_train_config
from agents.evaluate import PRETRAINED, TrainedPolicy, evaluate, run_dir, targets, training_steps


def test_shipped_run_is_complete_and_small():
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "pretrain.yaml", "eval_log.csv"):
        assert (PRETRAINED / name).exists(), name
    assert sum(p.stat().st_size for p in PRETRAINED.iterdir()) < 1_000_000
    assert run_dir("pretrained") == PRETRAINED


def test_shipped_policy_comes_from_the_default_config():
    saved = yaml.safe_load((PRETRAINED / "config.yaml").read_text())
    assert saved["PPS-Insert-v0"] == load_train_config()
    demo, ppo = training_steps(PRETRAINED)
    assert 0 < demo and demo + ppo <= saved["PPS-Insert-v0"]["n_timesteps"] + 2048  # PPO rounds up to a rollout


def test_shipped_policy_acts_and_the_target_report_reads_its_rows():
    policy = TrainedPolicy(PRETRAINED)
    action = policy(np.zeros(33, np.float32))
    assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)
    rows = evaluate(["pretrained", "stiff", "switch"], episodes=1, seed=424242, workers=1)
    report = targets(rows, "pretrained")
    assert report.count("- [") == 7 and "on 1 episodes" in report

"""The shipped policy: present, small, reproducible from its config, and runnable."""

import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from pps_agents.evaluation.report import targets
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.ppo.config import TrainConfig, load_train_config
from pps_agents.ppo.trained import TrainedPolicy
from pps_agents.runs import PRETRAINED, find_run, trained_env_kwargs, training_steps

from pps_gym.envs.tasks.insert import OBS_LAYOUT

REPO = Path(__file__).resolve().parents[2]


def test_shipped_run_is_complete_and_small():
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "init_from.yaml", "eval_log.csv"):
        assert (PRETRAINED / name).exists(), name
    assert sum(p.stat().st_size for p in PRETRAINED.iterdir()) < 1_000_000
    run = find_run("pretrained")
    assert run.folder == PRETRAINED and run.model == PRETRAINED / "model.zip"
    assert run.vecnormalize == PRETRAINED / "vecnormalize.pkl"


#: sha256 of agents/pretrained/model.zip at commit 93ed6f6: the friction fine-tune
#: (experiments/fine_tunes/configs/ppo_insert_robust.yaml) shipped until 2026-12-18, which the patient
#: fine-tunes start from (``runs/ppo_insert_robust``)
PREVIOUS_SHIPPED_SHA256 = "693a277a0f28da26699b8074bd11489125902d2d9a1a8324ef47513a61bee6e3"
PREVIOUS_SHIPPED_STEPS = 21_313 + 978_944 + 501_760  # its base's demonstrations and PPO, and its own PPO


def test_shipped_policy_is_the_asymmetric_critic_patient_fine_tune_of_the_friction_fine_tune():
    saved = yaml.safe_load((PRETRAINED / "config.yaml").read_text())
    config = load_train_config(REPO / "experiments/fine_tunes/configs/ppo_insert_robust_patient_critic.yaml")
    assert TrainConfig.parse(saved["PPS-Insert-v0"], "PPS-Insert-v0") == config and saved["seed"] == 2
    record = yaml.safe_load((PRETRAINED / "init_from.yaml").read_text())
    assert record["model_sha256"] == PREVIOUS_SHIPPED_SHA256 and record["env_kwargs"] == {}
    demo, ppo = training_steps("pretrained")
    assert demo == 0 and 0 < ppo <= saved["PPS-Insert-v0"]["n_timesteps"] + 2048  # PPO rounds up to a rollout


def test_shipped_policy_records_its_whole_budget():
    """The steps of the policy it was fine-tuned from (and of that one's own source) are in init_from.yaml,
    so the budget target is checked."""
    from pps_agents.evaluation.report import TARGET_BUDGET, _budget_check
    from pps_agents.runs import source_steps

    demo, ppo = training_steps("pretrained")
    assert source_steps("pretrained") == PREVIOUS_SHIPPED_STEPS
    text, met = _budget_check("pretrained", demo, ppo)
    assert met and demo + ppo + PREVIOUS_SHIPPED_STEPS <= TARGET_BUDGET
    assert "of the policy it was fine-tuned from" in text


def test_shipped_policy_normalises_through_sb3s_vecnormalize():
    import gymnasium as gym
    from stable_baselines3.common.vec_env import VecNormalize

    env = gym.make("PPS-Insert-v0", **trained_env_kwargs("pretrained"))  # with the critic's entries
    policy = TrainedPolicy(find_run("pretrained"), env)
    obs, _ = env.reset(seed=3)
    assert isinstance(policy.normalisation, VecNormalize) and not policy.normalisation.training
    stats = policy.normalisation.obs_rms
    expected = np.clip((obs - stats.mean) / np.sqrt(stats.var + policy.normalisation.epsilon), -10, 10)
    np.testing.assert_allclose(policy.normalisation.normalize_obs(obs), expected, rtol=1e-6)
    before = stats.mean.copy()
    action = policy(obs)
    assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)
    np.testing.assert_array_equal(policy.normalisation.obs_rms.mean, before)  # frozen statistics
    hidden = obs.copy()
    hidden[OBS_LAYOUT.size :] += 1.0  # the simulator state only the critic reads
    np.testing.assert_array_equal(policy(hidden), action)
    env.close()


def test_shipped_policy_acts_and_the_target_report_reads_its_rows():
    rows = evaluate("PPS-Insert-v0", ["pretrained", "stiff", "switch"], episodes=1, seed=424242, workers=1)
    report = targets(rows, "pretrained", "PPS-Insert-v0")
    assert report.count("- [") == 7 and "on 1 episodes" in report


@pytest.mark.parametrize("stochastic", [False, True])
def test_the_shipped_policy_acts_alike_with_and_without_the_critics_entries(stochastic):
    """Its actor reads the sensed entries only, so a plain env (no critic entries) gets the same actions."""
    import gymnasium as gym
    from pps_agents.ppo.trained import start_episode

    actions = []
    for kwargs in ({}, trained_env_kwargs("pretrained")):
        env = gym.make("PPS-Insert-v0", **kwargs)
        policy = TrainedPolicy(find_run("pretrained"), env, stochastic=stochastic)
        obs, _ = env.reset(seed=424_010)
        start_episode(policy, obs, 424_010)
        episode = []
        for _ in range(60):
            episode.append(policy(obs))
            obs, _, terminated, truncated, _ = env.step(episode[-1])
            if terminated or truncated:
                break
        actions.append(np.array(episode))
        env.close()
    assert policy.actor_only is False and actions[0].shape[0] > 10
    np.testing.assert_array_equal(actions[0], actions[1])


def test_no_shipped_file_names_a_machines_path():
    for path in PRETRAINED.iterdir():
        if path.suffix in (".yaml", ".csv", ".md"):
            text = path.read_text()
            assert not re.search(r"(^|[\s'\"])/(work|home|root|tmp|Users)/", text, re.MULTILINE), path.name

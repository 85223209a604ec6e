"""The shipped policy: present, small, reproducible from its config, and runnable."""

import re
import zipfile
from dataclasses import replace

import numpy as np
import pytest
import yaml
from pps_agents.evaluation.protocol import INSERT_PROTOCOL
from pps_agents.evaluation.report import targets
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.ppo.config import SHIPPED_RECIPE, TrainConfig
from pps_agents.ppo.recipe import Recipe, load_recipe
from pps_agents.ppo.trained import TrainedPolicy
from pps_agents.runs import PRETRAINED, find_run, trained_env_kwargs, training_steps

from pps_gym.envs.tasks.insert import OBS_LAYOUT


def test_shipped_run_is_complete_and_small():
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "recipe.yaml", "eval_log.csv"):
        assert (PRETRAINED / name).exists(), name
    assert sum(p.stat().st_size for p in PRETRAINED.iterdir()) < 1_000_000
    run = find_run("pretrained")
    assert run.folder == PRETRAINED and run.model == PRETRAINED / "model.zip"
    assert run.vecnormalize == PRETRAINED / "vecnormalize.pkl"


def test_shipped_policy_is_the_recipes_first_training_seed_trained_to_its_end():
    """`make train` trains what was shipped: the recipe file's stages, as resolved today, with seed 0."""
    record = yaml.safe_load((PRETRAINED / "recipe.yaml").read_text())
    recipe = load_recipe(SHIPPED_RECIPE)
    assert record["seed"] == 0 and record["env_id"] == recipe.env_id
    trained = Recipe.from_dict(record, record["env_id"])
    assert [_learning(s.config) for s in trained.stages] == [s.config for s in recipe.stages]
    assert all(stage["finished"] for stage in record["stages"])
    saved = yaml.safe_load((PRETRAINED / "config.yaml").read_text())
    last = TrainConfig.parse(saved["PPS-Insert-v0"], "PPS-Insert-v0")
    assert saved["seed"] == 0 and last.init_from == record["stages"][-2]["folder"]  # relative: no machine's path
    assert _learning(replace(last, init_from=None)) == recipe.stages[-1].config


def _learning(cfg: TrainConfig) -> TrainConfig:
    """``cfg`` without the CPU keys the seeds sweep sets per trial (threads, workers), which say where it runs."""
    return replace(cfg, torch_threads=None, vec_env_kwargs=None)


def test_shipped_policy_records_its_whole_budget():
    """The steps of the stages before the last are in recipe.yaml, so the budget target is checked."""
    from pps_agents.evaluation.report import _budget_check
    from pps_agents.runs import source_steps

    stages = yaml.safe_load((PRETRAINED / "recipe.yaml").read_text())["stages"]
    demo, ppo = training_steps("pretrained")
    assert source_steps("pretrained") == stages[-2]["env_steps"]
    assert demo + ppo + stages[-2]["env_steps"] == stages[-1]["env_steps"] <= INSERT_PROTOCOL.max_env_steps
    text, met = _budget_check("pretrained", demo, ppo, INSERT_PROTOCOL.max_env_steps)
    assert met and "of the policy it was fine-tuned from" in text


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
    report = targets(rows, "pretrained", INSERT_PROTOCOL)
    assert report.count("- [") == 7 and "on 1 episodes" in report


@pytest.mark.parametrize("stochastic", [False, True])
def test_the_shipped_policy_acts_alike_with_and_without_the_critics_entries(stochastic):
    """Its actor reads the sensed entries only, so a plain env (no critic entries) gets the same actions."""
    import gymnasium as gym
    from pps_agents.evaluation.policies import start_episode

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
    with zipfile.ZipFile(PRETRAINED / "model.zip") as model:
        texts = {"model.zip's data": model.read("data").decode()}  # the saved attributes, as JSON
    for path in PRETRAINED.iterdir():
        if path.suffix in (".yaml", ".csv", ".md"):
            texts[path.name] = path.read_text()
    for name, text in texts.items():
        assert not re.search(r"(^|[\s'\"])/(work|home|root|tmp|Users)/", text, re.MULTILINE), name


def test_pps_eval_of_the_shipped_policy_succeeds_on_seeded_episodes(tmp_path):
    """Through pps-eval's own path (the run found, its normalisation loaded, the actions of its mean): the
    shipped policy succeeds on every one of a few seeded episodes, as on all of its 200 held-out ones."""
    from pps_agents.evaluation.cli import main

    out = tmp_path / "eval"
    assert (
        main(
            ["pretrained", "--episodes", "4", "--seed", "500000", "--workers", "1", "--out", str(out), "--no-progress"]
        )
        == 0
    )
    assert "| pretrained | 4 | 100.0% (51.0%-100.0%) |" in (out / "summary.md").read_text()

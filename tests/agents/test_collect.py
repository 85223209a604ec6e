"""pps-collect: Minari datasets of scripted and trained policies, replayed bit for bit from their seeds, and
the warm start read from a dataset, equal to the one that collects its own episodes."""

import minari
import numpy as np
import pytest
import torch
from pps_agents.collect import dataset_env_kwargs, main
from pps_agents.datasets import info_keys, read_demonstrations
from pps_agents.ppo.config import DEFAULT_CONFIG, apply_overrides, load_train_config
from pps_agents.ppo.pretrain import collect_demonstrations, warm_start
from pps_agents.ppo.train import prepare

INSERT = "PPS-Insert-v0"


@pytest.fixture(autouse=True)
def datasets_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "datasets"))
    return tmp_path / "datasets"


def _collect(policy, env_id, episodes, seed, name, *extra):
    argv = [policy, "--env-id", env_id, "--episodes", str(episodes), "--seed", str(seed), "--dataset", name]
    return main([*argv, "--no-progress", *extra])


def test_a_dataset_is_written_loaded_and_replayed_bit_for_bit_from_its_seeds():
    assert _collect("pretrained", INSERT, 3, 8_100_000, "pps/test-pretrained-v0", "--workers", "2") == 0
    dataset = minari.load_dataset("pps/test-pretrained-v0")
    assert dataset.total_episodes == 3
    meta = dataset.storage.metadata
    assert meta["policy"] == "pretrained" and meta["first_seed"] == 8_100_000 and "pps_gym" in meta["code_version"]
    env = dataset.recover_environment()  # the env the episodes ran in, from the dataset's spec
    assert env.spec.id == INSERT and env.observation_space.shape == (33,)  # what the robot senses
    seeds = [m["seed"] for m in dataset.storage.get_episode_metadata(range(3))]
    assert seeds == [8_100_000, 8_100_001, 8_100_002]
    for episode, seed in zip(dataset.iterate_episodes(), seeds, strict=True):
        assert set(episode.infos) == set(info_keys(INSERT)) >= {"is_success", "delta", "contact_force"}
        obs, _ = env.reset(seed=seed)
        np.testing.assert_array_equal(obs, episode.observations[0])
        for t, action in enumerate(episode.actions):
            obs, reward, terminated, truncated, info = env.step(action)
            np.testing.assert_array_equal(obs, episode.observations[t + 1])
            assert reward == episode.rewards[t] and terminated == episode.terminations[t]
            assert info["contact_force"] == episode.infos["contact_force"][t + 1]
        assert terminated or truncated
    env.close()


def test_the_dataset_env_is_the_policys_without_the_critics_entries():
    assert dataset_env_kwargs("pretrained", INSERT) == {}  # trained with critic_observation=True
    assert _collect("stiff", "PPS-Track-v0", 2, 8_200_000, "pps/test-track-v0", "--workers", "1") == 0
    dataset = minari.load_dataset("pps/test-track-v0")
    env = dataset.recover_environment()
    assert env.spec.id == "PPS-Track-v0" and set(next(dataset.iterate_episodes()).infos) == set(
        info_keys("PPS-Track-v0")
    )
    env.close()


@pytest.mark.parametrize(
    ("policy", "env_id", "name", "message"),
    [
        ("nope", INSERT, "pps/test-v0", "neither a scripted policy of the task"),
        ("stiff", "PPS-Nothing-v0", "pps/test-v0", "env id must be one of"),
        ("stiff", INSERT, "no version", "dataset must be a Minari dataset id"),
        ("switch:stochastic", INSERT, "pps/test-v0", "only a trained policy acts stochastically"),
    ],
)
def test_a_bad_policy_env_id_or_name_fails_before_anything_is_written(
    policy, env_id, name, message, datasets_folder, capsys
):
    assert _collect(policy, env_id, 1, 8_300_000, name) == 2
    assert message in capsys.readouterr().err
    assert not any(datasets_folder.rglob("*.hdf5"))


def test_an_existing_dataset_is_refused_unless_forced(capsys):
    assert _collect("stiff", "PPS-Flush-v0", 1, 8_400_000, "pps/test-flush-v0", "--workers", "1") == 0
    assert _collect("stiff", "PPS-Flush-v0", 2, 8_400_000, "pps/test-flush-v0", "--workers", "1") == 2
    assert "exists already" in capsys.readouterr().err
    assert minari.load_dataset("pps/test-flush-v0").total_episodes == 1
    assert _collect("stiff", "PPS-Flush-v0", 2, 8_400_000, "pps/test-flush-v0", "--workers", "1", "--force") == 0
    assert minari.load_dataset("pps/test-flush-v0").total_episodes == 2


def test_the_warm_start_from_a_dataset_equals_the_one_that_collects_the_same_episodes(tmp_path):
    seed, episodes = 8_500_000, 3
    assert _collect("switch", INSERT, episodes, seed, "pps/test-switch-v0", "--workers", "2") == 0
    read = read_demonstrations("pps/test-switch-v0")
    collected = collect_demonstrations(INSERT, "switch", episodes, seed, {}, workers=1)
    for field in ("obs", "actions", "rewards", "starts", "successes"):
        np.testing.assert_array_equal(getattr(read, field), getattr(collected, field))
    small = ["n_envs=2", "vec_env=dummy", "n_timesteps=1024", "hyperparameters.n_steps=64", "eval_freq=100000"]
    small += ["hyperparameters.batch_size=64"]
    base = apply_overrides(load_train_config(DEFAULT_CONFIG), small)
    fits = []
    for name, demos in (("read", read), ("collected", collected)):
        prepared = prepare(apply_overrides(base, ["pretrain=null"]), tmp_path / name, 0)
        warm_start(prepared.model, prepared.venv, demos, epochs=2, learning_rate=1e-3, seed=0)
        fits.append(prepared.model.policy.state_dict())
        prepared.venv.close()
        prepared.eval_env.close()
    assert all(torch.equal(fits[0][k], fits[1][k]) for k in fits[0])
    # the same through a config: pretrain {dataset, epochs, learning_rate}
    from_dataset = apply_overrides(base, ["pretrain={dataset: pps/test-switch-v0, epochs: 1, learning_rate: 0.001}"])
    prepared = prepare(from_dataset, tmp_path / "config", 0)
    prepared.venv.close()
    prepared.eval_env.close()
    record = (tmp_path / "config" / "pretrain.yaml").read_text()
    assert "dataset: pps/test-switch-v0" in record and f"demo_steps: {read.steps}" in record


def test_the_docs_quote_the_collection_record_as_make_datasets_wrote_it():
    from pathlib import Path

    docs = Path(__file__).resolve().parents[2] / "docs"
    record = (docs / "datasets" / "collection.txt").read_text()
    page = (docs / "datasets.md").read_text()
    quoted = page.split("<!-- collection.txt -->\n```text\n")[1].split("```\n<!-- /collection.txt -->")[0]
    assert quoted == record and len(record.splitlines()) == 4


def test_chunks_over_workers_keep_the_seeds_in_order_and_the_log_gets_one_line(tmp_path, monkeypatch):
    import pps_agents.collect as collect

    monkeypatch.setattr(collect, "CHUNK", 2)  # 5 episodes: chunks of 2, 2 and 1 over 2 workers
    log = tmp_path / "collection.txt"
    assert (
        _collect("stiff", "PPS-Track-v0", 5, 8_300_000, "pps/test-chunks-v0", "--workers", "2", "--log", str(log)) == 0
    )
    dataset = minari.load_dataset("pps/test-chunks-v0")
    seeds = [m["seed"] for m in dataset.storage.get_episode_metadata(range(dataset.total_episodes))]
    assert seeds == list(range(8_300_000, 8_300_005))
    one = minari.load_dataset("pps/test-chunks-v0")  # the same episodes as one process gives them
    assert _collect("stiff", "PPS-Track-v0", 5, 8_300_000, "pps/test-one-v0", "--workers", "1") == 0
    for a, b in zip(one.iterate_episodes(), minari.load_dataset("pps/test-one-v0").iterate_episodes(), strict=True):
        np.testing.assert_array_equal(a.observations, b.observations)
    (line,) = log.read_text().splitlines()
    assert line.startswith("pps/test-chunks-v0: stiff on PPS-Track-v0, seeds 8300000-8300004: 5 episodes, ")
    assert "with 2 workers" in line
    assert _collect("stiff", "PPS-Track-v0", 1, 8_300_000, "pps/test-again-v0", "--log", str(log)) == 0
    assert len(log.read_text().splitlines()) == 2  # appended

"""Every task id through the agents: its scripted policies in pps-eval, and a short PPO run through
pps-train (its config file) that pps-eval then plays."""

import math
from typing import ClassVar

import gymnasium as gym
import numpy as np
import pytest
import yaml
from pps_agents.evaluation.cli import main as eval_main
from pps_agents.ppo.cli import main as train_main
from pps_agents.ppo.config import config_env_id
from pps_agents.resources import package_path
from pps_agents.scripted import TrackScriptedPolicy
from pps_agents.tasks import TASKS, ContactReport, TaskSpec, has_touched, register, shape_by_phase, task

import pps_gym
from pps_gym.envs.tasks.track import PPSTrackEnv, TrackTask
from pps_gym.envs.thresholds import CONTACT_FORCE

ENV_IDS = sorted(pps_gym.ENVIRONMENTS)


def test_every_registered_id_has_a_task_spec_and_a_training_config():
    assert set(ENV_IDS) <= set(TASKS)  # the shipped ones (a test may have registered an example task too)
    for env_id in ENV_IDS:
        assert config_env_id(package_path("configs", task(env_id).default_config)) == env_id
    with pytest.raises(ValueError, match="env id must be one of"):
        task("PPS-Nothing-v0")


def test_a_task_spec_names_the_kinds_of_its_scripted_policy_class_and_builds_them():
    from pps_agents.scripted.flush import FLUSH_POLICIES
    from pps_agents.scripted.insert import POLICIES
    from pps_agents.scripted.track import TRACK_POLICIES

    expected = {"PPS-Insert-v0": POLICIES, "PPS-Flush-v0": FLUSH_POLICIES, "PPS-Track-v0": tuple(TRACK_POLICIES)}
    assert {env_id: task(env_id).policies for env_id in ENV_IDS} == expected
    env = gym.make("PPS-Track-v0")
    try:
        assert task("PPS-Track-v0").scripted_policy("compliant", env).kind == "compliant"
        with pytest.raises(ValueError, match="kind must be one of"):
            task("PPS-Track-v0").scripted_policy("switch", env)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ["PPS-Track-v0", "PPS-Flush-v0"])
def test_ppo_smoke_run_then_pps_eval_per_task(env_id, tmp_path, capsys):
    run = tmp_path / "run"
    config = package_path("configs", task(env_id).default_config)
    rc = train_main(
        [
            "--config", str(config), "--run-dir", str(run), "--n-timesteps", "512", "--n-envs", "2",
            "--vec-env", "dummy", "--set", "eval_freq=256", "--set", "eval_episodes=1",
            "--set", "hyperparameters.batch_size=64", "--no-progress",
        ]
    )  # fmt: skip
    assert rc == 0 and (run / "model.zip").exists() and (run / "vecnormalize.pkl").exists()
    saved = yaml.safe_load((run / "config.yaml").read_text())
    assert env_id in saved and saved[env_id]["n_timesteps"] == 512
    assert len((run / "eval_log.csv").read_text().splitlines()) == 3  # header and two evaluations
    out = tmp_path / "eval"
    policies = [*task(env_id).policies, str(run)]
    argv = [*policies, "--env-id", env_id, "--episodes", "2", "--workers", "1", "--out", str(out), "--no-progress"]
    assert eval_main(argv) == 0
    text = (out / "summary.md").read_text()
    assert f"# {env_id} evaluation" in text
    for name in [*task(env_id).policies, "run"]:
        assert f"| {name} | 2 |" in text
    for metric in task(env_id).metrics:
        assert metric.label in text
    assert len((out / "episodes.csv").read_text().splitlines()) == 1 + 2 * len(policies)


def test_pretrain_takes_the_tasks_own_scripted_policies(tmp_path, capsys):
    config = package_path("configs", "ppo_track.yaml")
    with pytest.raises(SystemExit):
        train_main(["--config", str(config), "--run-dir", str(tmp_path / "r"), "--set",
                    "pretrain={policy: switch, episodes: 2, epochs: 1, learning_rate: 0.001}", "--no-progress",
                    "--n-timesteps", "64", "--vec-env", "dummy", "--n-envs", "1"])  # fmt: skip
    assert "pretrain.policy must be one of ['stiff', 'compliant'], got 'switch'" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_pps_eval_names_a_kwarg_the_task_does_not_take_and_lists_those_it_takes(capsys):
    with pytest.raises(SystemExit):
        eval_main(["stiff", "--env-id", "PPS-Track-v0", "--env-set", "clearance=3e-4", "--episodes", "1"])
    err = capsys.readouterr().err
    assert "PPS-Track-v0 takes no setting 'clearance'; its settings: randomisation, reward_weights," in err
    assert "success_error" in err and "design" in err


def test_pps_eval_says_how_to_name_a_task_of_ones_own(capsys):
    with pytest.raises(SystemExit):
        eval_main(["stiff", "--env-id", "PPS-Knead-v0", "--episodes", "1"])  # no module registered it here
    err = capsys.readouterr().err
    assert "got 'PPS-Knead-v0'" in err and "MODULE:ID" in err and "pps_agents.tasks.register" in err


class _TrackWithContactKeys(TrackTask):
    info_keys: ClassVar[dict[str, str]] = {**TrackTask.info_keys, "contact_force": "N", "peak_contact_force": "N"}


class NoDamageEnv(PPSTrackEnv):
    """An env with what a ContactReport reads but the damage_force argument."""

    task_class = _TrackWithContactKeys


def test_a_contact_report_refuses_at_registration_a_task_that_lacks_what_it_reads():
    pps_gym.register_task("PPS-NoDamage-v0", f"{__name__}:NoDamageEnv", max_episode_steps=10)
    with pytest.raises(ValueError, match=r"NoDamageEnv must take the argument 'damage_force' \(N"):
        register(TaskSpec("PPS-NoDamage-v0", TrackScriptedPolicy, contact_report=ContactReport()))
    with pytest.raises(ValueError, match=r"TrackTask.info_keys lacks \['contact_force', 'peak_contact_force'\]"):
        register(TaskSpec("PPS-Track-v0", TrackScriptedPolicy, contact_report=ContactReport()))
    assert "PPS-NoDamage-v0" not in TASKS and TASKS["PPS-Track-v0"].contact_report is None
    for spec in TASKS.values():
        spec.check()  # the shipped tasks provide all of it


def test_a_trained_policy_is_evaluated_in_the_env_it_was_trained_in(tmp_path):
    from pps_agents.evaluation.policies import merge_env_kwargs, resolve_policy
    from pps_agents.evaluation.rollouts import _close_cached, _env_and_policy

    run = tmp_path / "pose_run"
    config = package_path("configs", "ppo_insert_scratch.yaml")
    argv = ["--config", str(config), "--run-dir", str(run), "--n-timesteps", "256", "--n-envs", "1"]
    argv += [
        "--vec-env",
        "dummy",
        "--set",
        "env_kwargs.control_mode=pose",
        "--set",
        "env_kwargs.shape_action=target",
        "--set",
        "eval_freq=100000",
        "--set",
        "hyperparameters.batch_size=64",
        "--no-progress",
    ]
    assert train_main(argv) == 0
    scripted = task("PPS-Insert-v0").policies
    env, _ = _env_and_policy(resolve_policy(str(run), scripted), {"clearance": 3e-4}, "PPS-Insert-v0")
    assert env.unwrapped.robot.control_mode == "pose" and env.unwrapped.clearance == 3e-4
    assert env.unwrapped.robot.shape_action == "target"
    _close_cached()
    env, _ = _env_and_policy(resolve_policy("stiff", scripted), {}, "PPS-Insert-v0")
    assert env.unwrapped.robot.control_mode == "actuator" and env.unwrapped.robot.shape_action == "rate"
    _close_cached()
    merged = merge_env_kwargs({"randomisation": {"friction": [0.1, 0.2]}}, {"randomisation": {"hole_tilt": 0.0}})
    assert merged == {"randomisation": {"friction": [0.1, 0.2], "hole_tilt": 0.0}}


def test_the_contact_phase_starts_at_the_contact_force_threshold_and_splits_the_shape_means():
    assert has_touched({"peak_contact_force": CONTACT_FORCE})
    assert not has_touched({"peak_contact_force": 0.99 * CONTACT_FORCE})
    assert not has_touched({})  # a task that reports no contact force never touches
    deltas = np.radians([60.0, 40.0, 10.0, 2.0])
    free, contact = shape_by_phase(deltas, np.array([False, False, True, True]))
    assert math.isclose(free, 50.0) and math.isclose(contact, 6.0)
    never = shape_by_phase(deltas, np.zeros(4, dtype=bool))
    assert math.isclose(never[0], 28.0) and math.isnan(never[1])

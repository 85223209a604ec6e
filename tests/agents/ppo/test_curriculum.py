"""The curriculum: the scaled randomisation, the env's difficulty, the callback's stages and resume, and
the config's validation."""

import gymnasium as gym
import numpy as np
import pytest
from pps_agents.ppo.callbacks import Curriculum, CurriculumCallback
from pps_agents.ppo.config import TrainConfig, load_train_config
from pps_agents.resources import package_path

import pps_gym  # noqa: F401
from pps_gym.envs import InsertRandomisation


def test_scaled_randomisation_scales_the_uncertainties_only():
    full = InsertRandomisation()
    half = full.scaled(0.5)
    for name in ("hole_offset_x", "hole_offset_y", "hole_tilt", "hole_noise_position", "hole_noise_angle"):
        assert getattr(half, name) == pytest.approx(0.5 * getattr(full, name))
    assert half.disturbance_force == pytest.approx(0.5 * full.disturbance_force)
    for name in ("start_height", "friction", "ft_noise_force", "ft_noise_torque", "disturbance_period"):
        assert getattr(half, name) == getattr(full, name)
    assert full.scaled(1.0) == full
    with pytest.raises(ValueError, match=r"difficulty must be in \[0, 1\]"):
        full.scaled(1.5)


def test_difficulty_zero_puts_the_hole_straight_below_and_one_is_the_task():
    env = gym.make("PPS-Insert-v0")
    reference = gym.make("PPS-Insert-v0")
    env.unwrapped.set_difficulty(0.0)
    _, info = env.reset(seed=3)
    sc = info["scenario"]
    assert np.all(sc.hole_offset == 0) and np.all(sc.hole_tilt == 0) and np.all(sc.position_error == 0)
    assert env.unwrapped.task.rules.success_depth == 0.002
    env.unwrapped.set_difficulty(0.5)
    assert env.unwrapped.task.rules.success_depth == pytest.approx(0.0085)
    env.unwrapped.set_difficulty(1.0)
    obs, info = env.reset(seed=3)
    obs_ref, info_ref = reference.reset(seed=3)
    np.testing.assert_array_equal(obs, obs_ref)
    np.testing.assert_array_equal(info["scenario"].hole_offset, info_ref["scenario"].hole_offset)
    assert env.unwrapped.difficulty == 1.0 and env.unwrapped.task.rules.success_depth == 0.015
    env.close()
    reference.close()


class _FakeVecEnv:
    def __init__(self):
        self.calls = []

    def env_method(self, name, *args):
        self.calls.append((name, *args))


class _FakeModel:
    def __init__(self, venv):
        from stable_baselines3.common.logger import configure

        self.venv, self.logger = venv, configure(None, [""])

    def get_env(self):
        return self.venv


def _drive(callback, venv, outcomes, steps=0):
    callback.num_timesteps = steps
    for ok in outcomes:
        callback.locals = {"dones": [True], "infos": [{"is_success": ok}]}
        callback._on_step()


def test_callback_raises_the_stage_on_success_and_resumes_from_its_log(tmp_path):
    log = tmp_path / "curriculum.csv"
    cb = CurriculumCallback(Curriculum(start=0.2, step=0.3, success_threshold=0.5, window=4), log)
    venv = _FakeVecEnv()
    cb.model = _FakeModel(venv)
    cb._on_training_start()
    assert venv.calls == [("set_difficulty", 0.2)]
    _drive(cb, venv, [False, False, False, True])  # 25 % < 50 %: stays
    assert cb.difficulty == 0.2
    _drive(cb, venv, [True, True, False, True], steps=100)  # the last 4: 75 %
    assert cb.difficulty == pytest.approx(0.5) and venv.calls[-1] == ("set_difficulty", pytest.approx(0.5))
    _drive(cb, venv, [True] * 4 + [True] * 4, steps=200)  # two more stages, capped at 1
    assert cb.difficulty == 1.0
    tenths = CurriculumCallback(Curriculum(start=0.0, step=0.1, success_threshold=0.5, window=1), tmp_path / "t.csv")
    tenths.model = _FakeModel(_FakeVecEnv())
    tenths._on_training_start()
    _drive(tenths, tenths.model.venv, [True] * 12)
    assert tenths.difficulty == 1.0 and len((tmp_path / "t.csv").read_text().splitlines()) == 12  # header, 0..1
    assert log.read_text().splitlines()[0] == "timesteps,difficulty" and log.read_text().splitlines()[-1].endswith(
        "1.0000"
    )
    resumed = CurriculumCallback(Curriculum(start=0.0, step=0.1, success_threshold=0.5, window=4), log)
    resumed.model = cb.model
    resumed._on_training_start()
    assert resumed.difficulty == 1.0


def test_config_validates_the_curriculum():
    cfg = load_train_config(package_path("configs", "ppo_insert_scratch.yaml"))
    assert cfg.curriculum.start == 0.0 and cfg.pretrain is None
    for bad, match in (
        ({"start": 0.0, "step": 0.1}, "curriculum must be null or a mapping with the keys"),
        ({"start": 2.0, "step": 0.1, "success_threshold": 0.5, "window": 10}, r"curriculum.start must be"),
        ({"start": 0.0, "step": 0.0, "success_threshold": 0.5, "window": 10}, r"curriculum.step must be"),
        ({"start": 0.0, "step": 0.1, "success_threshold": 0.5, "window": 0}, r"curriculum.window must be"),
    ):
        with pytest.raises(ValueError, match=match):
            TrainConfig.parse({**cfg.as_dict(), "curriculum": bad}, "PPS-Insert-v0")

import pathlib
import pickle

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401
from pps_gym.envs import OBS_LAYOUT, PPSInsertEnv, load_env_config
from pps_gym.envs.tasks.insert import INFO_KEYS, REWARD_TERMS

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def env():
    e = gym.make("PPS-Insert-v0")
    yield e
    e.close()


def test_registered_with_time_limit_and_namespaced_id():
    e = gym.make("pps_gym:PPS-Insert-v0")
    assert e.spec.max_episode_steps == 200
    assert isinstance(e.unwrapped, PPSInsertEnv)
    e.close()


def test_observation_layout_covers_the_space(env):
    covered = np.zeros(env.observation_space.shape[0], dtype=int)
    for e in OBS_LAYOUT.values():
        covered[e.slice] += 1
        assert np.all(env.observation_space.low[e.slice] == e.low) and np.all(
            env.observation_space.high[e.slice] == e.high
        )
    assert np.all(covered == 1)
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(np.isfinite(env.observation_space.high))


def _rollout(e, seed, n=25):
    obs, _ = e.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    for _ in range(n):
        obs, reward, term, trunc, info = e.step(rng.uniform(-1, 1, 4).astype(np.float32))
        out.append(np.concatenate([obs, [reward, info["contact_force"]]]))
        if term or trunc:
            break
    return out


def test_two_envs_are_exactly_deterministic_and_reset_replays():
    a, b = gym.make("PPS-Insert-v0"), gym.make("PPS-Insert-v0")
    ra, rb = _rollout(a, 7), _rollout(b, 7)
    assert len(ra) == len(rb) and all(np.array_equal(x, y) for x, y in zip(ra, rb, strict=True))
    _rollout(a, 8)  # another episode in between must not leak into the next
    ra2 = _rollout(a, 7)
    assert all(np.array_equal(x, y) for x, y in zip(ra, ra2, strict=True))
    assert not np.array_equal(_rollout(b, 9)[0], ra[0])
    a.close()
    b.close()


def test_info_carries_the_documented_keys_at_reset_and_step(env):
    _, reset_info = env.reset(seed=1)
    _, reward, _, _, info = env.step(np.zeros(4, np.float32))
    assert set(info) == set(INFO_KEYS)
    assert set(reset_info) == set(INFO_KEYS) | {"scenario"}
    assert set(info["reward_terms"]) == set(REWARD_TERMS)
    assert reward == pytest.approx(sum(info["reward_terms"].values()))
    for term, value in info["reward_terms"].items():
        assert info[f"reward_{term}"] == value
        assert reset_info[f"reward_{term}"] == 0.0
    doc = PPSInsertEnv.__doc__
    for key in INFO_KEYS:
        assert f"``{key}``" in doc, key
    scalar = (bool, float, str)
    assert all(isinstance(info[k], scalar) for k in INFO_KEYS if k != "reward_terms")


def test_render_fps_is_one_frame_per_env_step(env):
    assert env.metadata["render_fps"] * env.unwrapped.dt == pytest.approx(1.0)


def test_monitor_logs_the_flat_reward_terms(tmp_path):
    from stable_baselines3.common.monitor import Monitor

    keys = ("is_success", "reward_insertion", "reward_force")
    e = Monitor(gym.make("PPS-Insert-v0"), str(tmp_path / "m"), info_keywords=keys)
    e.reset(seed=5)
    done = False
    while not done:
        _, _, terminated, truncated, _ = e.step(np.array([0.0, 0.0, 0.0, 0.0], np.float32))
        done = terminated or truncated
    e.close()
    header = (tmp_path / "m.monitor.csv").read_text().splitlines()[1]
    assert header.split(",")[3:] == list(keys)


@pytest.mark.parametrize("bad", [np.zeros(3), np.array([0.0, np.nan, 0.0, 0.0]), np.array([np.inf, 0, 0, 0])])
def test_bad_actions_raise(env, bad):
    env.reset(seed=2)
    with pytest.raises(ValueError, match="action must"):
        env.step(bad)


def test_out_of_range_actions_are_clipped(env):
    env.reset(seed=3)
    obs_big, *_ = env.step(np.array([5.0, 5.0, 5.0, -5.0], np.float32))
    env.reset(seed=3)
    obs_one, *_ = env.step(np.array([1.0, 1.0, 1.0, -1.0], np.float32))
    np.testing.assert_array_equal(obs_big, obs_one)
    np.testing.assert_array_equal(obs_one[OBS_LAYOUT["previous_action"].slice], [1, 1, 1, -1])


def test_explicit_scenario_and_fixed_shape():
    e = gym.make("PPS-Insert-v0", fixed_shape=0.2)
    scenario = {"hole_offset": [0.002, 0.0], "start_height": 0.012, "hole_tilt": [0.0, 0.01], "friction": 0.3}
    obs, info = e.reset(seed=0, options={"scenario": scenario})
    np.testing.assert_allclose(info["scenario"].hole_offset, [0.002, 0.0])
    for _ in range(5):
        obs, *_ = e.step(np.array([0, 0, 0, 1.0], np.float32))
    assert obs[OBS_LAYOUT["delta"].slice][0] == pytest.approx(0.2, abs=1e-3)  # the shape action is ignored
    with pytest.raises(ValueError, match="scenario has unknown keys"):
        e.reset(options={"scenario": {"hole": 1}})
    e.close()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"clearance": 0.01}, r"clearance must be in \[0.0001, 0.002\]"),
        ({"control_mode": "torque"}, "control_mode must be"),
        ({"shape_action": "gain"}, r"shape_action must be one of \('rate', 'target'\), got 'gain'"),
        ({"fixed_shape": 0.0}, "fixed_shape must be in"),
        ({"randomisation": {"clearances": [5e-5]}}, r"clearances must be in \[0.0001, 0.002\], got 5e-05"),
        ({"randomisation": {"clearances": [3e-4] * 9}}, "clearances must hold 0 to 8 values, got 9"),
        ({"start_shapes": (0.0, 1.0)}, r"start_shapes must be in \[0.0349066, 1.5708\], got 0.0"),
        ({"start_shapes": ()}, "start_shapes must hold 1 to 32 values, got 0"),
        ({"start_shapes": 0.5}, r"start_shapes must be a sequence of numbers \(rad\), got 0.5"),
        ({"start_shapes": "12"}, r"start_shapes must be a sequence of numbers \(rad\), got '12'"),
        ({"randomisation": {"clearances": 3e-4}}, r"clearances must be a sequence of numbers \(m\), got 0.0003"),
        ({"start_shapes": (0.1, 0.5), "fixed_shape": 0.2}, "start_shapes needs a switchable shape"),
        ({"damage_force": -1.0}, "damage_force must be in"),
        ({"randomisation": {"hole_offset": 1}}, "randomisation has unknown keys"),
        ({"randomisation": {"friction": (0.5, 0.1)}}, "friction must have min <= max"),
        ({"reward_weights": {"success": -1.0}}, "success must be in"),
        ({"render_mode": "ansi"}, "render_mode must be"),
        ({"render_width": 8}, "render_width must be an integer"),
        ({"render_pitch": -120.0}, r"render_pitch must be in \[-90, 90\], got -120.0"),
        ({"render_distance": 0.0}, r"render_distance must be in \(0, 10\]"),
        ({"render_target_position": (0.0, 0.1)}, r"render_target_position must be \(x, y, z\) in m"),
        ({"scenery": "yes"}, "scenery must be True or False"),
        ({"sim_config": {"dtt": 1e-3}}, r"sim_config has unknown keys \['dtt'\]"),
        (
            {"sim_config": {"dt": 3e-3, "constraint_link_mass": 2.0, "carriage_mass": 1.0}},
            r"sim_config.dt must divide the control period",
        ),
        ({"sim_config": {"dt": 5e-3}}, r"k_actuator \* dt\^2 / mass = 0.714 must be <= 0.5"),
    ],
)
def test_bad_kwargs_name_the_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PPSInsertEnv(**kwargs)


def test_sim_config_sets_the_physics_and_keeps_the_control_period():
    from pps_gym.sim import LEGACY_SIM_CONFIG

    legacy = gym.make("PPS-Insert-v0", sim_config=LEGACY_SIM_CONFIG)
    default = gym.make("PPS-Insert-v0")
    try:
        for env, dt in ((legacy, 1e-3), (default, 2e-3)):
            robot = env.unwrapped.robot
            assert robot.sim.config.dt == dt and robot.config.substeps == round(0.04 / dt)
            assert env.unwrapped.dt == pytest.approx(0.04)
        assert legacy.unwrapped.robot.config.carriage_mass == 0.5
        obs, _ = legacy.reset(seed=3)
        obs, *_ = legacy.step(legacy.action_space.sample())
        assert legacy.observation_space.contains(obs)
    finally:
        legacy.close()
        default.close()


def test_pickling_and_double_close(env):
    clone = pickle.loads(pickle.dumps(env.unwrapped))
    a, _ = clone.reset(seed=4)
    b, _ = env.unwrapped.reset(seed=4)
    np.testing.assert_array_equal(a, b)
    clone.close()
    clone.close()


def test_rgb_array_rendering_and_video(tmp_path):
    e = gym.make("PPS-Insert-v0", render_mode="rgb_array", render_width=64, render_height=48)
    e.reset(seed=0)
    frame = e.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame.std() > 1.0
    e.close()
    video = gym.wrappers.RecordVideo(
        gym.make("PPS-Insert-v0", render_mode="rgb_array", render_width=64, render_height=48),
        str(tmp_path / "video"),
        episode_trigger=lambda ep: True,
        disable_logger=True,
    )
    video.reset(seed=0)
    for _ in range(10):
        video.step(np.zeros(4, np.float32))
    video.close()
    files = list((tmp_path / "video").glob("*.mp4"))
    assert files and files[0].stat().st_size > 1000


def test_config_file_builds_the_env():
    env_id, kwargs = load_env_config(ROOT / "configs" / "task_insert.yaml")
    e = gym.make(env_id, **kwargs)
    obs, _ = e.reset(seed=0)
    assert e.observation_space.contains(obs)
    e.close()


def test_config_loader_rejects_unknown_keys(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("env_id: PPS-Insert-v0\nenv_kwargs:\n  clearence: 0.001\n")
    with pytest.raises(ValueError, match=r"unknown env_kwargs \['clearence'\]"):
        load_env_config(bad)


def test_clearance_randomisation_draws_a_built_hole_per_episode():
    env = gym.make("PPS-Insert-v0", randomisation={"clearances": [2e-4, 3e-4]})
    task, sim = env.unwrapped.task, env.unwrapped.robot.sim
    assert task.holes == {5e-4: "hole", 2e-4: "hole_1", 3e-4: "hole_2"}  # the env's and the drawn ones
    drawn = set()
    for seed in range(8):
        _, info = env.reset(seed=seed)
        clearance = info["scenario"].clearance
        drawn.add(clearance)
        assert task.hole_clearance == clearance and task.hole == task.holes[clearance]
        for c, name in task.holes.items():  # the episode's hole where the scenario puts it, the others parked
            z = sim.fixture_frame(name)[0][2]
            assert (z > 0.0) if c == clearance else (z == pytest.approx(-1.0))
    assert drawn == {2e-4, 3e-4}
    _, info = env.reset(seed=0, options={"scenario": {"clearance": 5e-4}})
    assert task.hole_clearance == 5e-4 and task.hole == "hole"
    with pytest.raises(ValueError, match=r"scenario clearance must be one this env built \(0.0005, 0.0002, 0.0003 m\)"):
        env.reset(options={"scenario": {"clearance": 4e-4}})
    with pytest.raises(ValueError, match="scenario clearance must be a number of metres, got 'tight'"):
        env.reset(options={"scenario": {"clearance": "tight"}})
    with pytest.raises(ValueError, match=r"scenario clearance must be in \[0.0001, 0.002\], got 0.01"):
        env.reset(options={"scenario": {"clearance": 0.01}})
    env.close()


def test_each_drawn_clearance_has_a_hole_body_of_its_geometry():
    from pps_gym.sim import FixtureSpec, HoleSpec

    env = gym.make("PPS-Insert-v0", randomisation={"clearances": [2e-4, 1e-3]})
    task, sim = env.unwrapped.task, env.unwrapped.robot.sim
    client = sim._pb.client
    for clearance, name in task.holes.items():
        spec = FixtureSpec.of_hole(sim.tool.width, HoleSpec(clearance=clearance))
        built = [shape[3] for shape in client.getCollisionShapeData(sim.fixtures[name], -1)]  # box dimensions, m
        np.testing.assert_allclose(sorted(map(tuple, built)), sorted(tuple(2 * np.array(h)) for h in spec.half_extents))
    env.close()


def test_axis_offset_is_the_tips_perpendicular_offset_behind_the_info(env):
    env.reset(seed=31)
    _, _, _, _, info = env.step(np.zeros(4, np.float32))
    unwrapped = env.unwrapped
    tip, _ = unwrapped.robot.sim.tool_tip()
    offset, depth = unwrapped.task.axis_offset(tip)
    _, hole_rot = unwrapped.robot.sim.fixture_frame(unwrapped.task.hole)
    assert abs(offset @ hole_rot[:, 2]) < 1e-12  # perpendicular to the hole axis
    assert np.linalg.norm(offset) == info["tip_lateral_error"] and depth == info["depth"]


def test_hole_axis_is_the_fixtures_axis_out_of_the_hole_and_read_only(env):
    env.reset(seed=31, options={"scenario": {"hole_tilt": [0.01, -0.02]}})
    task = env.unwrapped.task
    _, hole_rot = env.unwrapped.robot.sim.fixture_frame(task.hole)
    axis = task.hole_axis
    np.testing.assert_allclose(axis, hole_rot[:, 2], atol=1e-12)
    assert axis[2] > 0.99 and abs(axis[0]) > 1e-3  # up, and tilted as the scenario says
    with pytest.raises(ValueError, match="read-only"):
        axis[:] = 0.0
    np.testing.assert_allclose(task.hole_axis, hole_rot[:, 2], atol=1e-12)

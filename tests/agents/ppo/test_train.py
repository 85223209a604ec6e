"""End-to-end smoke test of training, resuming and evaluation, and training determinism."""

import dataclasses

import numpy as np
import pytest
import yaml
from pps_agents.evaluation.cli import main as eval_main
from pps_agents.evaluation.report import summary, wilson_interval
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.ppo.callbacks import EVAL_LOG_COLUMNS
from pps_agents.ppo.config import (
    DEFAULT_CONFIG,
    TrainConfig,
    apply_overrides,
    config_env_id,
    load_train_config,
)
from pps_agents.ppo.train import train
from pps_agents.runs import latest_checkpoint

SMALL = [
    "n_envs=2",
    "vec_env=dummy",
    "n_timesteps=1024",
    "eval_freq=512",
    "eval_episodes=1",
    "checkpoint_freq=512",
    "hyperparameters.n_steps=256",
    "hyperparameters.batch_size=128",
    "hyperparameters.n_epochs=2",
    "policy_kwargs.net_arch=[32, 32]",
    "pretrain.episodes=2",
    "pretrain.epochs=2",
]


def test_train_resume_evaluate_end_to_end(tmp_path):
    cfg = apply_overrides(load_train_config(DEFAULT_CONFIG), SMALL)
    run = tmp_path / "run"
    train(cfg, run, 1, progress_bar=False)
    for name in ("config.yaml", "model.zip", "vecnormalize.pkl", "eval_log.csv", "pretrain.yaml"):
        assert (run / name).exists(), name
    assert yaml.safe_load((run / "config.yaml").read_text())["seed"] == 1
    pre = yaml.safe_load((run / "pretrain.yaml").read_text())
    assert pre["episodes"] == 2 and 0 < pre["demo_steps"] <= 400
    ckpt, stats = latest_checkpoint(run)
    assert ckpt.name == "ppo_1024_steps.zip" and stats is not None
    log = np.genfromtxt(run / "eval_log.csv", delimiter=",", names=True)
    assert log.size >= 1 and np.all(np.isfinite(np.atleast_1d(log["mean_peak_contact_force"])))
    free = np.atleast_1d(log["mean_delta_free"])
    assert np.all((free > 0.0) & (free <= 90.0))  # every episode starts in free space

    # as an older version wrote it (no shape columns), with an evaluation after the checkpoint resumed from
    old_columns = "timesteps,mean_reward,success_rate,mean_peak_contact_force,eval_seconds"
    old_rows = [",".join(row.split(",")[:5]) for row in (run / "eval_log.csv").read_text().split()[1:]]
    (run / "eval_log.csv").write_text("\n".join([old_columns, *old_rows, "99999,1.0,1.0,5.0,0.1"]) + "\n")
    resumed = apply_overrides(cfg, ["n_timesteps=1536"])
    train(resumed, run, 1, resume=True, progress_bar=False)
    assert latest_checkpoint(run)[0].name == "ppo_1536_steps.zip"
    log = np.genfromtxt(run / "eval_log.csv", delimiter=",", names=True)
    assert log.dtype.names == EVAL_LOG_COLUMNS and list(log["timesteps"]) == [512, 1024, 1536]
    assert np.isnan(log["mean_delta_free"][:2]).all() and np.isfinite(log["mean_delta_free"][2])
    # the shape action's exploration noise, as the policy checkpointed at the same step had it
    from stable_baselines3 import PPO

    policy = PPO.load(run / "checkpoints" / "ppo_1536_steps.zip", device="cpu").policy
    checkpointed = float(policy.log_std.detach().exp()[3])  # entry 3 of an action is the shape
    assert np.isnan(log["shape_action_std"][:2]).all() and log["shape_action_std"][2] == pytest.approx(checkpointed)
    assert 0.0 < checkpointed < 1.0  # log_std_init -1.5 after two short updates

    rows = evaluate("PPS-Insert-v0", ["stiff", str(run)], episodes=2, seed=123, workers=1)
    assert [r["policy"] for r in rows] == ["stiff", "stiff", str(run), str(run)]
    table = summary(rows, "PPS-Insert-v0")
    assert "| stiff | 2 |" in table and "| run | 2 |" in table
    last = evaluate(
        "PPS-Insert-v0", [f"{run}@1536"], episodes=2, seed=123, workers=1
    )  # the last checkpoint is the final policy
    assert [(r["success"], r["peak_force"]) for r in last] == [(r["success"], r["peak_force"]) for r in rows[2:]]
    first = evaluate("PPS-Insert-v0", [f"{run}@512"], episodes=2, seed=123, workers=1)
    assert [r["policy"] for r in first] == [f"{run}@512"] * 2
    with pytest.raises(ValueError, match=r"STEPS .* must be one of the checkpoints in .*: \[512, 1024, 1536\]"):
        evaluate("PPS-Insert-v0", [f"{run}@1000"], episodes=1, seed=123, workers=1)
    out = tmp_path / "eval"
    assert eval_main(["stiff", "--episodes", "1", "--workers", "1", "--out", str(out)]) == 0
    for name in ("episodes.csv", "summary.md", "traces.png", "success_vs_force.png"):
        assert (out / name).exists(), name


def test_same_seed_same_training(tmp_path):
    from stable_baselines3 import PPO

    cfg = apply_overrides(
        load_train_config(DEFAULT_CONFIG),
        [*SMALL, "n_envs=1", "n_timesteps=256", "eval_freq=100000", "checkpoint_freq=100000"],
    )
    models = []
    for k in range(2):
        train(cfg, tmp_path / f"r{k}", 7, progress_bar=False)
        models.append(PPO.load(str(tmp_path / f"r{k}" / "model.zip"), device="cpu"))
    obs = np.random.default_rng(0).uniform(-1, 1, (16, 33)).astype(np.float32)
    a0, _ = models[0].predict(obs, deterministic=True)
    a1, _ = models[1].predict(obs, deterministic=True)
    np.testing.assert_array_equal(a0, a1)
    p0 = models[0].policy.state_dict()
    assert all(np.array_equal(p0[k].numpy(), v.numpy()) for k, v in models[1].policy.state_dict().items())


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("n_envz=2", r"unknown config key 'n_envz'; the keys are \['n_envs', 'n_timesteps'"),
        ("n_envs=0", r"n_envs must be an integer in \[1, 64\]"),
        ("vec_env=threads", r"vec_env must be one of \['pinned', 'subproc', 'dummy'\]"),
        ("hyperparameters.learning_rate=2", r"learning_rate must be a number in \(0, 1\]"),
        ("hyperparameters.lr=0.1", r"unknown hyperparameters keys \['lr'\]: PPO takes \['batch_size', 'clip_range'"),
        ("hyperparameters.use_sde=3", r"hyperparameters.use_sde must be true or false, got 3"),
        (
            "hyperparameters.seed=3",
            r"hyperparameters may not set \['seed'\], which pps-train sets \(seed: pps-train --seed\)",
        ),
        ("hyperparameters.n_steps=1.5", r"hyperparameters.n_steps must be an integer, got 1.5"),
        ("policy_kwargs.activation_fn=Relu", r"policy_kwargs.activation_fn must be the name of a Module class"),
        (
            "policy_kwargs.net_arch=[64, x]",
            r"policy_kwargs.net_arch must be null or a list of \(an integer\) or a mapping",
        ),
        ("policy_kwargs.use_sde=true", r"policy_kwargs may not set \['use_sde'\].*hyperparameters.use_sde"),
        ("normalize.clip=5", r"unknown normalize keys \['clip'\]: VecNormalize takes \['clip_obs', 'clip_reward'"),
        ("env_kwargs.clearence=0.0003", r"unknown env_kwargs keys \['clearence'\]: PPS-Insert-v0 takes \["),
        ("env_kwargs", "must look like key=value"),
        (
            "pretrain.policy=expert",
            r"pretrain.policy must be one of \['stiff', 'compliant', 'switch', 'early_switch'\]",
        ),
        ("pretrain.episodes=0", r"pretrain.episodes must be null or an integer in \[1, 100000\], got 0"),
        ("pretrain.lr=0.1", r"pretrain has no key 'lr'; its keys are \['epochs', 'learning_rate', 'policy'"),
        ("pretrain={lr: 0.1}", "pretrain must be null or a mapping with exactly the keys"),
        ("pretrain.dataset=pps/insert-v0", "pretrain must have exactly the keys"),
        (
            "vec_env_kwargs={workers: 2}",
            r"unknown vec_env_kwargs keys \['workers'\]: PinnedSubprocVecEnv takes \['n_workers', 'pin_cpus'",
        ),
        ("torch_threads=0", r"torch_threads must be null .* or an integer in \[1, 64\]"),
        ("hyperparameters.learning_rate=lin_2", r"learning_rate must be a number in \(0, 1\] or 'lin_<number>'"),
        ("hyperparameters.clip_range=lin_x", r"clip_range must be a number in \(0, 1\] or 'lin_<number>'"),
        ("hyperparameters.gamma=lin_0.9", r"hyperparameters.gamma must be a number, got 'lin_0.9'"),
        ("init_from=pretrained", "init_from and pretrain are both warm starts"),
        ("init_from=3", r"init_from must be null or a non-empty string, got 3"),
        ("critic_warmup=-1", r"critic_warmup must be null or an integer in \[0, 1000000000\]"),
        ("schedule_min_timesteps=0", r"schedule_min_timesteps must be null .* or an integer in \[1, 1000000000\]"),
        ("schedule_min_timesteps=lin", r"schedule_min_timesteps must be null .*, got 'lin'"),
        ("residual={policy: switch, scale: 0.3}", "residual and pretrain do not combine"),
        ("residual={policy: switch, scale: 2}", r"residual.scale must be a number in \(0, 1\], got 2"),
    ],
)
def test_config_rejects_bad_keys_and_values(override, match):
    with pytest.raises(ValueError, match=match):
        apply_overrides(load_train_config(DEFAULT_CONFIG), [override])


def test_linear_schedules_decay_from_their_start_to_zero():
    from pps_agents.ppo.schedules import ppo_kwargs

    overrides = ["hyperparameters.learning_rate=lin_3e-4", "hyperparameters.clip_range=0.2"]
    cfg = apply_overrides(load_train_config(DEFAULT_CONFIG), overrides)
    hp = ppo_kwargs(cfg.hyperparameters)
    assert hp["learning_rate"](1.0) == pytest.approx(3e-4) and hp["learning_rate"](0.25) == pytest.approx(7.5e-5)
    assert hp["clip_range"] == 0.2
    assert cfg.hyperparameters["learning_rate"] == "lin_3e-4"  # the saved config keeps the text


def test_a_schedule_floor_makes_a_short_run_the_first_part_of_the_longer_schedule():
    from pps_agents.ppo.schedules import LinearSchedule, schedule_stretch

    # a 409 600-step run under a 1 M floor: at every env step t its rate is the 1 M run's at t
    short, full = LinearSchedule(3e-4, schedule_stretch(409_600, 1_000_000, 0)), LinearSchedule(3e-4)
    for t in (0, 100_000, 204_800, 409_600):
        assert short(1 - t / 409_600) == pytest.approx(full(1 - t / 1_000_000), rel=1e-12)
    assert short(0.0) == pytest.approx(3e-4 * (1 - 0.4096))  # it ends where the 1 M schedule is at 409 600
    # no floor, or one the budget reaches: rl-zoo3's lin_ exactly (bit for bit, so 1 M runs are unchanged)
    assert schedule_stretch(1_000_000, 1_000_000, 0) == schedule_stretch(409_600, None, 0) == 1.0
    assert schedule_stretch(2_000_000, 1_000_000, 0) == 1.0
    assert all(full(p) == p * 3e-4 for p in np.linspace(0, 1, 101))
    # the schedule counts PPO's steps: the budget less the warm start's demonstrations
    assert schedule_stretch(1_000, 2_000, 200) == pytest.approx(1_800 / 800)


def test_pps_train_says_what_part_of_a_floored_schedule_a_short_run_trains():
    from pps_agents.ppo.recipe import Recipe, schedule_notes

    base = apply_overrides(load_train_config(DEFAULT_CONFIG), ["hyperparameters.learning_rate=lin_3e-4"])
    short = apply_overrides(base, ["n_timesteps=250000", "schedule_min_timesteps=1000000"])
    assert schedule_notes(Recipe.single(short)) == [
        "learning_rate falls to 0 over 1000000 env steps (schedule_min_timesteps): this run of 250000 trains the "
        "first 25 % of that schedule"
    ]
    reached = apply_overrides(short, ["n_timesteps=1000000"])
    constant = apply_overrides(short, ["hyperparameters.learning_rate=0.0003"])
    assert schedule_notes(Recipe.single(reached)) == schedule_notes(Recipe.single(constant)) == []


def test_a_run_under_a_schedule_floor_ends_at_the_floors_rate(tmp_path):
    from pps_agents.ppo.train import learn, prepare
    from pps_agents.runs import demo_steps

    lin = ["hyperparameters.learning_rate=lin_3e-4", "hyperparameters.clip_range=lin_0.2", "n_timesteps=1024"]
    rates = {}
    for name, floor in (("own", "null"), ("floor", "4096")):
        cfg = apply_overrides(load_train_config(DEFAULT_CONFIG), [*SMALL, *lin, f"schedule_min_timesteps={floor}"])
        prepared = prepare(cfg, tmp_path / name, 0)
        learn(prepared, progress_bar=False)
        model, demos = prepared.model, demo_steps(tmp_path / name)
        assert 0 < demos < 1024
        horizon = (4096 if floor != "null" else 1024) - demos  # PPO's steps over which lin_ falls to 0
        rates[name] = model.policy.optimizer.param_groups[0]["lr"]
        assert rates[name] == pytest.approx(3e-4 * (1 - model.num_timesteps / horizon), abs=1e-12)
        assert model.clip_range(model._current_progress_remaining) == pytest.approx(
            0.2 * (1 - model.num_timesteps / horizon), abs=1e-12
        )
    assert rates["own"] <= 1e-12 < 1e-4 < rates["floor"]


def test_config_accepts_no_pretrain():
    assert apply_overrides(load_train_config(DEFAULT_CONFIG), ["pretrain=null"]).pretrain is None


def test_warm_start_fits_the_demonstrations():
    from pps_agents.ppo.pretrain import collect_demonstrations, warm_start
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    demos = collect_demonstrations("PPS-Insert-v0", "switch", 2, seed=77)
    assert demos.steps == len(demos.obs) == len(demos.rewards) and demos.starts.sum() == 2
    venv = VecNormalize(make_vec_env("PPS-Insert-v0", n_envs=1, seed=0))
    try:
        model = PPO("MlpPolicy", venv, seed=0, device="cpu", policy_kwargs={"net_arch": [64, 64]})
        before, _ = model.predict(demos.obs, deterministic=True)
        losses = warm_start(model, venv, demos, epochs=60, learning_rate=1e-3, seed=0)
        after, _ = model.predict(venv.normalize_obs(demos.obs), deterministic=True)
    finally:
        venv.close()
    mse_before = float(np.mean((before - demos.actions) ** 2))
    mse_after = float(np.mean((after - demos.actions) ** 2))
    assert mse_after < 0.25 * mse_before and losses["actor_mse"] < 0.25 * mse_before
    assert venv.obs_rms.count > demos.steps  # normalisation initialised from the demonstrations


def test_demonstrations_do_not_depend_on_the_worker_count():
    from pps_agents.ppo.pretrain import collect_demonstrations

    one = collect_demonstrations("PPS-Insert-v0", "switch", 3, seed=55, workers=1)
    two = collect_demonstrations("PPS-Insert-v0", "switch", 3, seed=55, workers=2)
    for name in ("obs", "actions", "rewards", "starts", "successes"):
        np.testing.assert_array_equal(getattr(one, name), getattr(two, name), err_msg=name)
    assert one.starts.sum() == 3
    with pytest.raises(ValueError, match="workers must be an integer >= 1"):
        collect_demonstrations("PPS-Insert-v0", "switch", 3, workers=0)


def test_config_file_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("PPS-Insert-v0:\n  n_envs: 2\nOther-v0: {}\n")
    with pytest.raises(
        ValueError, match=r"expected one top-level key, a registered env id .*, got \['Other-v0', 'PPS-Insert-v0'\]"
    ):
        load_train_config(bad)
    with pytest.raises(ValueError, match="unknown top-level keys"):
        load_train_config(bad, "PPS-Insert-v0")
    with pytest.raises(ValueError, match="missing config keys"):
        TrainConfig.parse({"n_envs": 2}, "PPS-Insert-v0")


def test_a_config_changes_its_base(tmp_path):
    base = load_train_config(DEFAULT_CONFIG)
    (tmp_path / "child.yaml").write_text(
        f"base: {DEFAULT_CONFIG}\n"  # an absolute path: joined to the child's folder, it stays itself
        "PPS-Insert-v0:\n  n_timesteps: 4096\n  pretrain:\n    policy: early_switch\n"
        "  env_kwargs:\n    randomisation:\n      friction: [0.2, 1.0]\n"
    )
    (tmp_path / "grandchild.yaml").write_text("base: child.yaml\nPPS-Insert-v0:\n  pretrain: null\n")
    child = load_train_config(tmp_path / "child.yaml")
    assert child.n_timesteps == 4096 and child.env_kwargs == {"randomisation": {"friction": [0.2, 1.0]}}
    assert child.pretrain == dataclasses.replace(base.pretrain, policy="early_switch")  # merged key by key
    assert child.hyperparameters == base.hyperparameters
    grandchild = load_train_config(tmp_path / "grandchild.yaml")
    assert grandchild.pretrain is None and grandchild.n_timesteps == 4096  # null replaces
    assert config_env_id(tmp_path / "grandchild.yaml") == "PPS-Insert-v0"


@pytest.mark.parametrize(
    "text, match",
    [
        ("base: missing.yaml\nPPS-Insert-v0: {}\n", r"base 'missing.yaml' is not a file"),
        ("base: 3\nPPS-Insert-v0: {}\n", r"base must be the path of a config file"),
        ("base: self.yaml\nPPS-Insert-v0: {}\n", r"its base configs form a cycle: .*self.yaml -> .*self.yaml"),
        ("PPS-Insert-v0: [1]\n", r"PPS-Insert-v0 must be a mapping of config keys"),
    ],
)
def test_a_bad_base_is_named(tmp_path, text, match):
    path = tmp_path / "self.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_train_config(path)


def test_wilson_interval():
    lo, hi = wilson_interval(180, 200)
    assert lo < 0.9 < hi and 0.84 < lo and hi < 0.94
    assert wilson_interval(100, 100) == (pytest.approx(0.963, abs=1e-3), 1.0)  # exactly 1, not a few ulps short
    assert wilson_interval(0, 100) == (0.0, pytest.approx(0.037, abs=1e-3))


@pytest.mark.parametrize("vec_env", ["subproc", "pinned"])
def test_subprocess_workers_build_the_env(vec_env):
    from pps_agents.ppo.training_envs import vec_envs

    cfg = apply_overrides(load_train_config(DEFAULT_CONFIG), ["n_envs=3", f"vec_env={vec_env}"])
    venv, eval_env = vec_envs(cfg, 0)
    try:
        obs = venv.reset()
        assert obs.shape == (3, 33)
        obs, _, _, info = venv.step(np.zeros((3, 4), np.float32))
        assert obs.shape == (3, 33) and np.all(np.isfinite(obs)) and len(info) == 3
        from pps_gym.envs.vector import available_cpus

        workers = 3 if vec_env == "subproc" else min(3, len(available_cpus()))  # pinned: one per CPU
        assert eval_env.num_envs == workers
    finally:
        venv.close()
        eval_env.close()


def test_training_evaluations_start_at_the_tasks_own_shape_not_a_random_start_shape():
    from pps_agents.ppo.training_envs import vec_envs

    overrides = ["n_envs=2", "vec_env=dummy", "eval_episodes=1", "env_kwargs.start_shapes=[0.05, 0.3]"]
    venv, eval_env = vec_envs(apply_overrides(load_train_config(DEFAULT_CONFIG), overrides), 0)
    try:
        assert venv.get_attr("start_shapes") == [(0.05, 0.3)] * 2
        assert eval_env.get_attr("start_shapes") == [None]
        venv.reset()
        assert all(robot.delta_cmd in (0.05, 0.3) for robot in venv.get_attr("robot"))
    finally:
        venv.close()
        eval_env.close()


def test_same_seed_same_training_with_pinned_workers(tmp_path):
    """Two worker processes stepping two envs each train bit-identically for equal seeds."""
    from stable_baselines3 import PPO

    cfg = apply_overrides(
        load_train_config(DEFAULT_CONFIG),
        [*SMALL, "n_envs=4", "vec_env=pinned", "n_timesteps=512", "hyperparameters.n_steps=64", "pretrain=null"],
    )
    params = []
    for k in range(2):
        train(cfg, tmp_path / f"r{k}", 3, progress_bar=False)
        params.append(PPO.load(str(tmp_path / f"r{k}" / "model.zip"), device="cpu").policy.state_dict())
    assert all(np.array_equal(params[0][k].numpy(), v.numpy()) for k, v in params[1].items())


def test_init_from_starts_from_a_saved_policy_and_its_normalisation(tmp_path):
    import pickle

    from pps_agents.ppo.train import learn, prepare
    from pps_agents.runs import INIT_RECORD
    from stable_baselines3 import PPO

    base = apply_overrides(load_train_config(DEFAULT_CONFIG), [*SMALL, "n_timesteps=512", "pretrain=null"])
    source = tmp_path / "source"
    train(apply_overrides(base, ["env_kwargs.randomisation={friction: [0.5, 0.6]}"]), source, 3, progress_bar=False)
    tuned = apply_overrides(base, [f"init_from={source}", "hyperparameters.learning_rate=5e-5"])
    prepared = prepare(tuned, tmp_path / "tuned", 4)
    try:
        loaded = PPO.load(str(source / "model.zip"), device="cpu").policy.state_dict()
        mine = prepared.model.policy.state_dict()
        assert set(mine) == set(loaded) and all(np.array_equal(mine[k].numpy(), loaded[k].numpy()) for k in mine)
        assert prepared.model.learning_rate == 5e-5  # this config's hyperparameters stay
        with (source / "vecnormalize.pkl").open("rb") as f:
            np.testing.assert_array_equal(prepared.venv.obs_rms.mean, pickle.load(f).obs_rms.mean)
    finally:
        learn(prepared, progress_bar=False)  # closes the envs
    record = yaml.safe_load((tmp_path / "tuned" / INIT_RECORD).read_text())
    assert record["init_from"] == str(source) and record["env_kwargs"] == {}  # its interface: the defaults
    import hashlib

    assert record["model_sha256"] == hashlib.sha256((source / "model.zip").read_bytes()).hexdigest()
    assert record["source_env_steps"] == 512  # no demonstrations, 512 PPO steps
    from pps_agents.evaluation.protocol import INSERT_PROTOCOL
    from pps_agents.evaluation.report import _budget_check
    from pps_agents.runs import source_steps

    assert source_steps(str(tmp_path / "tuned")) == 512 and source_steps(str(source)) == 0
    text, ok = _budget_check(str(tmp_path / "tuned"), 0, 1024, INSERT_PROTOCOL.max_env_steps)
    assert ok and text.endswith("0 demonstration + 1,024 PPO + 512 of the policy it was fine-tuned from")

    pose = apply_overrides(tuned, ["env_kwargs.control_mode=pose"])
    refused = r"this config has env_kwargs.control_mode='pose', init_from .* was trained with 'actuator'"
    with pytest.raises(ValueError, match=refused):
        prepare(pose, tmp_path / "refused", 4)
    assert not (tmp_path / "refused").exists()
    bigger = apply_overrides(tuned, ["policy_kwargs.net_arch=[64, 64]"])
    with pytest.raises(ValueError, match="does not fit this config's policy"):
        prepare(bigger, tmp_path / "bigger", 4)
    with pytest.raises(ValueError, match="is neither a scripted policy of the task"):
        prepare(apply_overrides(tuned, [f"init_from={tmp_path / 'nothing'}"]), tmp_path / "r", 4)


def test_a_trained_policy_is_evaluated_under_the_evaluation_conditions_not_its_training_randomisation(tmp_path):
    from pps_agents.evaluation.policies import resolve_policy
    from pps_agents.evaluation.rollouts import _close_cached, _env_and_policy
    from pps_agents.runs import trained_env_kwargs

    small = [*SMALL, "n_envs=1", "n_timesteps=256", "checkpoint_freq=256", "pretrain=null"]
    cfg = apply_overrides(load_train_config(DEFAULT_CONFIG), small)
    overrides = ["env_kwargs.randomisation={friction: [0.8, 1.0]}", "env_kwargs.reward_weights={force: 1.0}"]
    run = tmp_path / "dr"
    robot = ["env_kwargs.design={gamma: 1.2}", "env_kwargs.tool_length=0.1"]  # another robot: kept in evaluation
    train(apply_overrides(cfg, [*overrides, *robot, "env_kwargs.control_mode=pose"]), run, 0, progress_bar=False)
    kept = {"control_mode": "pose", "design": {"gamma": 1.2}, "tool_length": 0.1}
    assert trained_env_kwargs(str(run)) == kept
    assert trained_env_kwargs(f"{run}@256") == kept  # a checkpoint acts as its run does
    env, _ = _env_and_policy(resolve_policy(str(run), ("stiff",)), {}, "PPS-Insert-v0")
    try:
        assert env.unwrapped.robot.control_mode == "pose"
        assert env.unwrapped.design.gamma == 1.2 and env.unwrapped.tool.length == 0.1
        assert env.unwrapped.randomisation.friction == (0.2, 0.4)  # the default conditions
        assert env.unwrapped.reward_weights.force == 0.2
    finally:
        _close_cached()


def _tiny_track_run(tmp_path, *overrides):
    from pps_agents.ppo.train import prepare

    small = [
        "n_envs=1",
        "vec_env=dummy",
        "n_timesteps=64",
        "hyperparameters.n_steps=64",
        "hyperparameters.batch_size=32",
    ]
    cfg = apply_overrides(
        load_train_config(DEFAULT_CONFIG.parent / "ppo_track.yaml"), [*small, "pretrain=null", *overrides]
    )
    return prepare(cfg, tmp_path / "run", 0)


@pytest.mark.parametrize("name", ["ReLU", "torch.nn.ReLU"])
def test_an_activation_named_in_the_config_builds_the_policy_with_it(tmp_path, name):
    import torch
    from pps_agents.ppo.train import learn

    prepared = _tiny_track_run(tmp_path, f"policy_kwargs.activation_fn={name}")
    modules = {type(m) for m in prepared.model.policy.mlp_extractor.modules()}
    assert torch.nn.ReLU in modules and torch.nn.Tanh not in modules
    learn(prepared, progress_bar=False)
    assert (
        yaml.safe_load((tmp_path / "run" / "config.yaml").read_text())["PPS-Track-v0"]["policy_kwargs"]["activation_fn"]
        == name
    )  # the saved config keeps the name


def test_use_sde_reaches_ppo_and_its_policy_samples_state_dependent_noise(tmp_path):
    from pps_agents.ppo.train import learn
    from pps_agents.runs import find_run
    from stable_baselines3 import PPO
    from stable_baselines3.common.distributions import StateDependentNoiseDistribution

    prepared = _tiny_track_run(tmp_path, "hyperparameters.use_sde=true", "hyperparameters.sde_sample_freq=4")
    assert prepared.model.use_sde and prepared.model.sde_sample_freq == 4
    assert isinstance(prepared.model.policy.action_dist, StateDependentNoiseDistribution)
    learn(prepared, progress_bar=False)
    rows = evaluate("PPS-Track-v0", [str(tmp_path / "run")], 1, 500000, workers=1)
    assert len(rows) == 1 and PPO.load(find_run(str(tmp_path / "run")).model).use_sde  # evaluated as saved

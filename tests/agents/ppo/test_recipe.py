"""Staged recipes: the shipped recipe's stages, what a stage may change, and a staged run end to end
(stage folders, the recipe record, the published policy, resuming, the sweep's trial of a recipe)."""

import csv
import dataclasses
import textwrap

import pytest
import yaml
from pps_agents.evaluation.protocol import INSERT_PROTOCOL
from pps_agents.ppo import recipe as recipe_module
from pps_agents.ppo.cli import main as train_main
from pps_agents.ppo.config import DEFAULT_CONFIG, SHIPPED_RECIPE, load_train_config
from pps_agents.ppo.recipe import load_recipe, train_recipe
from pps_agents.runs import find_run, source_env_steps, training_steps

SMALL = [
    "n_envs=2",
    "vec_env=dummy",
    "eval_freq=256",
    "eval_episodes=1",
    "checkpoint_freq=256",
    "hyperparameters.n_steps=128",
    "hyperparameters.batch_size=128",
    "hyperparameters.n_epochs=1",
]


def _recipe_file(tmp_path, stages: str, first: str = "") -> str:
    path = tmp_path / "recipe.yaml"
    path.write_text(f"base: {DEFAULT_CONFIG}\nPPS-Insert-v0:\n{textwrap.indent(first, '  ')}  stages:\n")
    with path.open("a") as fh:
        fh.write(textwrap.indent(textwrap.dedent(stages), "    "))
    return str(path)


def test_the_shipped_recipe_is_its_three_fine_tunes_within_the_budget():
    recipe = load_recipe(SHIPPED_RECIPE)
    assert recipe.staged and recipe.names == ["warm_start", "friction", "patient_critic"]
    first, friction, critic = (s.config for s in recipe.stages)
    prices = {"reward_weights": {"free_shape": 0.1, "peak": 8.0}}
    insert = load_train_config(DEFAULT_CONFIG)
    assert first == dataclasses.replace(insert, env_kwargs=prices)  # the Insert config with both prices
    assert all(s.config.env_kwargs["reward_weights"] == prices["reward_weights"] for s in recipe.stages)  # inherited
    assert first.pretrain is not None and friction.pretrain is None and critic.pretrain is None
    assert all(s.config.init_from is None for s in recipe.stages)  # the runner names the stage before
    assert friction.env_kwargs["randomisation"] == {"friction": [0.2, 1.0]}
    assert critic.policy == "AsymmetricMlpPolicy" and critic.env_kwargs["critic_observation"] is True
    assert critic.env_kwargs["randomisation"] == friction.env_kwargs["randomisation"]  # inherited
    assert critic.hyperparameters["gamma"] == 0.999 and critic.hyperparameters["learning_rate"] == 1e-4
    assert [s.config.n_timesteps for s in recipe.stages] == [1_000_000, 500_000, 450_000]
    assert recipe.n_timesteps <= INSERT_PROTOCOL.max_env_steps
    assert recipe.stage("friction").config == friction
    with pytest.raises(ValueError, match=r"is a staged recipe .*warm_start, friction, patient_critic"):
        load_train_config(SHIPPED_RECIPE)
    with pytest.raises(ValueError, match=r"stage must be one of \['warm_start', 'friction', 'patient_critic'\]"):
        recipe.stage("robust")


@pytest.mark.parametrize(
    ("stages", "message"),
    [
        ("- name: a\n- name: b\n  pretrain: null\n", r"stage 'b' sets \['pretrain'\]: a later stage starts from"),
        ("- name: a\n- name: b\n  init_from: pretrained\n", r"stage 'b' sets \['init_from'\]"),
        ("- name: a\n- name: a\n", "stage names must be distinct, 'a' is there twice"),
        ("- name: Big\n", r"stages\[0\] must be a mapping with a name of lower-case letters"),
        ("- {n_timesteps: 5}\n", r"stages\[0\] must be a mapping with a name"),
        ("- name: a\n- name: b\n  env_kwargs: {control_mode: pose}\n", "stage 'b' has env_kwargs.control_mode='pose'"),
        ("- name: a\n- name: b\n  n_envs: 0\n", r"stage 'b'.*n_envs must be an integer in \[1, 64\], got 0"),
        ("- name: a\n- name: b\n  policy: AsymmetricMlpPolicy\n", "needs env_kwargs.critic_observation true"),
    ],
)
def test_a_stage_that_cannot_follow_is_refused_by_name(tmp_path, stages, message):
    with pytest.raises(ValueError, match=message):
        load_recipe(_recipe_file(tmp_path, stages))


def test_an_empty_stage_list_and_a_staged_budget_override_are_refused(tmp_path):
    with pytest.raises(ValueError, match="stages must be a non-empty list of stages"):
        load_recipe(_recipe_file(tmp_path, "[]\n"))
    recipe = load_recipe(SHIPPED_RECIPE)
    with pytest.raises(ValueError, match="n_timesteps cannot be overridden in a staged recipe"):
        recipe.with_overrides(["n_timesteps=100"])
    changed = recipe.with_overrides(["hyperparameters.learning_rate=5e-5", "pretrain.episodes=7"])
    assert all(s.config.hyperparameters["learning_rate"] == 5e-5 for s in changed.stages)
    assert changed.stages[0].config.pretrain.episodes == 7 and changed.stages[1].config.pretrain is None


def _tiny_recipe(tmp_path):
    path = _recipe_file(
        tmp_path,
        """\
        - name: warm_start
          n_timesteps: 512
        - name: friction
          n_timesteps: 256
          env_kwargs: {randomisation: {friction: [0.2, 1.0]}}
        """,
        first="pretrain: {policy: switch, episodes: 2, epochs: 1, learning_rate: 0.001}\n",
    )
    return load_recipe(path).with_overrides(SMALL)


def _csv_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_a_staged_run_trains_each_stage_from_the_one_before_and_resumes(tmp_path):
    recipe = _tiny_recipe(tmp_path)
    run = tmp_path / "run"
    assert train_recipe(recipe, run, 3, progress_bar=False) == run / "model.zip"
    record = yaml.safe_load((run / "recipe.yaml").read_text())
    assert record["seed"] == 3 and [s["folder"] for s in record["stages"]] == [
        "stages/1_warm_start",
        "stages/2_friction",
    ]
    assert all(s["finished"] and s["seconds"] > 0 for s in record["stages"])
    first, second = (run / s["folder"] for s in record["stages"])
    assert (first / "pretrain.yaml").exists() and not (second / "pretrain.yaml").exists()
    init = yaml.safe_load((run / "init_from.yaml").read_text())
    assert init["init_from"] == "stages/1_warm_start"  # relative to the run: no machine's path
    assert init["source_env_steps"] == source_env_steps(str(first)) == record["stages"][0]["env_steps"]
    assert (run / "model.zip").read_bytes() == (second / "model.zip").read_bytes()
    whole, own = _csv_rows(run / "eval_log.csv"), [_csv_rows(f / "eval_log.csv") for f in (first, second)]
    assert len(own[0]) >= 1 and len(own[1]) >= 1 and len(whole) == len(own[0]) + len(own[1])
    assert [r["stage"] for r in whole] == ["warm_start"] * len(own[0]) + ["friction"] * len(own[1])
    offsets = [0] * len(own[0]) + [record["stages"][0]["env_steps"]] * len(own[1])
    assert [int(r["timesteps"]) for r in whole] == [
        int(float(r["timesteps"])) + o for r, o in zip(own[0] + own[1], offsets, strict=True)
    ]
    assert whole[-1]["success_rate"] == own[1][-1]["success_rate"]
    published = yaml.safe_load((run / "config.yaml").read_text())["PPS-Insert-v0"]
    assert published["env_kwargs"]["randomisation"] and published["init_from"] == "stages/1_warm_start"
    demo, ppo = training_steps(str(run))
    assert demo == 0 and ppo >= 256 and source_env_steps(str(run)) == record["stages"][1]["env_steps"]
    assert find_run(str(run)).model == run / "model.zip"

    stamp = {p: p.stat().st_mtime_ns for p in (first / "model.zip", second / "model.zip")}
    train_recipe(recipe, run, 3, resume=True, progress_bar=False)  # every stage finished: nothing to train
    assert {p: p.stat().st_mtime_ns for p in stamp} == stamp
    with pytest.raises(ValueError, match="holds a staged run already: continue it with --resume"):
        train_recipe(recipe, run, 3, progress_bar=False)


def test_an_interrupted_stage_stops_the_recipe_and_resume_goes_on_from_it(tmp_path, monkeypatch):
    recipe = _tiny_recipe(tmp_path)
    run = tmp_path / "run"
    learn = recipe_module.learn

    def interrupted_learn(prepared, progress_bar=True, extra_callbacks=None):
        path = learn(prepared, progress_bar, extra_callbacks)
        if prepared.run.name == "2_friction":
            prepared.interrupted = True  # as Ctrl-C leaves it: saved, not finished
        return path

    monkeypatch.setattr(recipe_module, "learn", interrupted_learn)
    assert train_recipe(recipe, run, 0, progress_bar=False) == run / "stages/2_friction/model.zip"
    record = yaml.safe_load((run / "recipe.yaml").read_text())
    assert [s["finished"] for s in record["stages"]] == [True, False] and not (run / "model.zip").exists()
    monkeypatch.setattr(recipe_module, "learn", learn)
    assert train_main(["--resume", str(run), "--no-progress"]) == 0
    record = yaml.safe_load((run / "recipe.yaml").read_text())
    assert [s["finished"] for s in record["stages"]] == [True, True] and (run / "model.zip").exists()


class Killed(Exception):
    """What stops a trial from outside, past every handler of the run (a stopped sweep kills its actors)."""


def test_a_stage_killed_from_outside_keeps_its_wall_time_up_to_its_last_evaluation(tmp_path):
    recipe = _tiny_recipe(tmp_path)
    run = tmp_path / "run"

    def killed_in_the_second_stage(evaluation):
        if (run / "stages" / "2_friction" / "eval_log.csv").exists():
            raise Killed

    with pytest.raises(Killed):
        train_recipe(recipe, run, 0, progress_bar=False, on_evaluation=killed_in_the_second_stage)
    first, second = yaml.safe_load((run / "recipe.yaml").read_text())["stages"]
    assert first["finished"] and not second.get("finished") and second["seconds"] > 0
    train_recipe(recipe, run, 0, resume=True, progress_bar=False)
    resumed = yaml.safe_load((run / "recipe.yaml").read_text())["stages"][1]
    assert resumed["finished"] and resumed["seconds"] > second["seconds"]  # the time before the kill is kept


def test_a_sweep_over_a_staged_recipe_keeps_its_stages_budgets(tmp_path):
    from pps_agents.sweep.driver import load_sweep, trial_config
    from pps_agents.sweep.report import _budget

    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"base_config: {SHIPPED_RECIPE}\nseeds: [0, 1]\ncpus_per_trial: 2\n"
        "evaluation: {episodes: 10, seed: 5000000}\n"
    )
    spec = load_sweep(sweep)
    assert spec.n_timesteps is None and _budget(spec) == 1_950_000
    recipe = trial_config(spec, {}, {})
    assert recipe.names == ["warm_start", "friction", "patient_critic"]
    assert [s.config.n_timesteps for s in recipe.stages] == [1_000_000, 500_000, 450_000]
    assert all(s.config.vec_env_kwargs == {"n_workers": 2, "pin_cpus": False} for s in recipe.stages)
    sweep.write_text(sweep.read_text() + "n_timesteps: 1000\n")
    with pytest.raises(ValueError, match="n_timesteps cannot be overridden in a staged recipe"):
        load_sweep(sweep)


def test_a_one_stage_recipe_keeps_the_policy_it_was_fine_tuned_from(tmp_path):
    source = tmp_path / "source"
    train_recipe(_tiny_recipe(tmp_path), source, 0, progress_bar=False)
    path = _recipe_file(
        tmp_path, "- name: fine_tune\n  n_timesteps: 256\n", first=f"init_from: {source}\npretrain: null\n"
    )
    run = tmp_path / "run"
    assert train_recipe(load_recipe(path).with_overrides(SMALL), run, 0, progress_bar=False) == run / "model.zip"
    assert yaml.safe_load((run / "config.yaml").read_text())["PPS-Insert-v0"]["init_from"] == str(source)
    assert yaml.safe_load((run / "init_from.yaml").read_text())["init_from"] == str(source)


def test_a_three_stage_eval_log_counts_each_stage_from_the_env_steps_before_it(tmp_path):
    """A hand-written record of three stages: ``env_steps`` is the recipe's count at each stage's end, so the
    third stage starts at the second's count (an ``offset +=`` would start it at the first two's sum)."""
    import csv

    import yaml
    from pps_agents.ppo.callbacks import EVAL_LOG_COLUMNS
    from pps_agents.ppo.recipe_record import write_recipe_eval_log
    from pps_agents.runs import EVAL_LOG, RECIPE_RECORD

    stages = [("warm_start", 1000), ("friction", 1500), ("patient_critic", 1950)]
    record = {"stages": [{"name": n, "folder": f"stages/{i}_{n}", "env_steps": e} for i, (n, e) in enumerate(stages)]}
    (tmp_path / RECIPE_RECORD).write_text(yaml.safe_dump(record))
    for i, (name, _) in enumerate(stages):
        folder = tmp_path / "stages" / f"{i}_{name}"
        folder.mkdir(parents=True)
        with open(folder / EVAL_LOG, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=EVAL_LOG_COLUMNS, restval="0")
            writer.writeheader()
            writer.writerows([{"timesteps": 100}, {"timesteps": 400}])
    rows = list(csv.DictReader(write_recipe_eval_log(tmp_path).open()))
    assert [(r["stage"], int(r["timesteps"])) for r in rows] == [
        ("warm_start", 100), ("warm_start", 400), ("friction", 1100), ("friction", 1400),
        ("patient_critic", 1600), ("patient_critic", 1900),
    ]  # fmt: skip

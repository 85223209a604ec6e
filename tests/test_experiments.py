"""The studies under experiments/ (not installed): every training config, sweep and study file there still loads and
validates against today's library, and every analysis script runs on its committed data."""

import math
import shutil
from pathlib import Path

import pytest
import yaml
from pps_agents.design.study import load_study
from pps_agents.ppo.recipe import load_recipe
from pps_agents.sweep.driver import load_sweep

EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments"
YAMLS = sorted(p for p in EXPERIMENTS.rglob("*.yaml") if "results" not in p.relative_to(EXPERIMENTS).parts)


def _load_script(path: Path):
    import importlib.util
    import sys

    name = f"experiments.{path.parent.name}.{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up while the class is made
    spec.loader.exec_module(module)
    return module


def _write_shipped_record(run: Path, seed: int, **first_stage) -> dict:
    """A ``recipe.yaml`` in ``run`` of the shipped recipe trained with ``seed``, its first stage's entry updated
    with ``first_stage`` (finished, seconds, ...); returns that first entry."""
    from pps_agents.runs import stage_folder

    shipped = load_recipe(EXPERIMENTS.parent / "configs" / "ppo_insert_recipe.yaml")
    stages = [
        {"name": s.name, "folder": str(stage_folder(Path(), i, s.name)), "config": s.config.as_dict()}
        for i, s in enumerate(shipped.stages, 1)
    ]
    stages[0].update(first_stage)
    (run / "recipe.yaml").write_text(yaml.safe_dump({"env_id": shipped.env_id, "seed": seed, "stages": stages}))
    return stages[0]


def test_there_are_studies():
    assert (EXPERIMENTS / "README.md").exists() and YAMLS


@pytest.mark.parametrize("path", YAMLS, ids=lambda p: str(p.relative_to(EXPERIMENTS)))
def test_every_config_and_sweep_of_a_study_loads(path):
    data = yaml.safe_load(path.read_text())
    if "base_config" in data:
        spec = load_sweep(path)
        assert spec.seeds
    elif "parts" in data:  # a design study
        assert load_study(path).n_designs
    else:
        assert load_recipe(path).stages


def test_the_pooled_judgement_runs_on_its_committed_episodes(capsys):
    pooled = _load_script(EXPERIMENTS / "shipped_evaluations" / "pooled.py")
    pooled.main(["--results", "critic", "--blocks", "5300000", "5400000", "5500000"])
    out = capsys.readouterr().out
    committed = (EXPERIMENTS / "shipped_evaluations/results/critic_5300000/pooled.txt").read_text()
    assert "pooled, 600 episodes:" in out and "| stiff | 600 |" in out
    # the stiff-relative peak of the candidate judged then is in the committed record; the script's table agrees
    assert "13.5" in out.split("| stiff | 600 |")[1].split("\n")[0] and "44.1%" in committed


def test_the_sweeps_of_the_60_deg_config_still_start_at_60_deg():
    """The from-scratch config gained start shapes on 2026-12-17; the sweeps run before must still make the
    trials they reported, and those after train with the config's start shapes."""
    from pps_agents.sweep.driver import trial_config

    from pps_gym.envs.robot import SHAPE_RANGE

    def start_shapes(name: str) -> list[object | None]:
        spec = load_sweep(EXPERIMENTS / "scratch" / "sweeps" / f"{name}.yaml")
        return [
            trial_config(spec, v, {}).stages[0].config.env_kwargs.get("start_shapes") for v in spec.variants.values()
        ]

    for name in ("scratch", "scratch_seeds", "scratch_target", "scratch_force"):
        assert start_shapes(name) == [None], name
    for name in ("scratch_start_shape", "scratch_ablation"):
        (shapes,) = start_shapes(name)
        assert len(shapes) == 9 and (min(shapes), max(shapes)) == pytest.approx(SHAPE_RANGE, abs=1e-6), name


def test_the_free_shape_study_tables_come_from_its_committed_episodes(capsys):
    tables = _load_script(EXPERIMENTS / "recipe_free_shape" / "tables.py")
    tables.main([])
    out = capsys.readouterr().out
    # seed 1's free-space delta at each stage, then with the last stage priced (the README's figures)
    assert "| s1_1_warm_start | 50 |" in out and "34.9 / 2.5" in out
    assert "| s1_3_patient_critic_free_shape | 50 |" in out and "37.8 / 3.2" in out
    assert "| default_s1 | 200 | 100.0%" in out and "34.5 / 2.9" in out
    # the priced recipe's seed 0 on the held-out block, beside stiff's peak (the 51 % of the README)
    assert "| free_shape_s0 | 200 | 100.0%" in out and "56.7 / 16.1" in out and "| stiff | 200 | 82.0%" in out


def test_the_two_stage_study_starts_from_a_finished_first_stage_of_the_same_config(tmp_path):
    """Its runs reuse the shipped recipe's first stage: only a finished one, trained with the same config, is
    taken, and the new run's record is the two-stage recipe's."""
    from pps_agents.ppo.recipe import recipe_of_run
    from pps_agents.runs import stage_folder

    seed_run = _load_script(EXPERIMENTS / "recipe_two_stages" / "from_first_stage.py").seed_run
    shipped = load_recipe(EXPERIMENTS.parent / "configs" / "ppo_insert_recipe.yaml")
    two = load_recipe(EXPERIMENTS / "recipe_two_stages" / "ppo_insert_recipe_two_stages.yaml")

    def source(name: str, first_config: dict, finished: bool = True) -> Path:
        run = tmp_path / name
        stage_folder(run, 1, "warm_start").mkdir(parents=True)
        (stage_folder(run, 1, "warm_start") / "model.zip").write_bytes(b"model")
        _write_shipped_record(run, 3, config=first_config, finished=finished, seconds=12.5, env_steps=1000)
        return run

    first = shipped.stages[0].config.as_dict()
    seed_run(source("ok", {**first, "torch_threads": 1}), tmp_path / "new")  # how it ran is not what it trains
    recipe, seed = recipe_of_run(tmp_path / "new")
    assert seed == 3 and recipe.difference(two) is None
    record = yaml.safe_load((tmp_path / "new" / "recipe.yaml").read_text())
    assert record["stages"][0]["finished"] and record["stages"][0]["seconds"] == 12.5
    assert not record["stages"][1].get("finished")
    assert (stage_folder(tmp_path / "new", 1, "warm_start") / "model.zip").read_bytes() == b"model"
    with pytest.raises(ValueError, match="n_timesteps"):
        seed_run(source("other", {**first, "n_timesteps": 5}), tmp_path / "new2")
    with pytest.raises(ValueError, match="not finished"):
        seed_run(source("unfinished", first, finished=False), tmp_path / "new3")


def test_the_short_first_stage_starts_from_a_checkpoint_of_the_shipped_first_stage(tmp_path):
    """A candidate with a shorter first stage starts from that stage's checkpoint: the checkpoint and the training
    evaluations up to it are kept, nothing trained after it, and the stage is left for pps-train --resume to end."""
    from pps_agents.ppo.recipe import recipe_of_run
    from pps_agents.runs import checkpoints, demo_steps, stage_folder

    script = _load_script(EXPERIMENTS / "recipe_two_stages" / "from_first_stage.py")
    short_file = EXPERIMENTS / "recipe_two_stages" / "ppo_insert_recipe_short_first_stage.yaml"
    short = load_recipe(short_file)
    source = tmp_path / "shipped"
    first = stage_folder(source, 1, "warm_start")
    (first / "checkpoints").mkdir(parents=True)
    for steps in (250, 500):
        (first / "checkpoints" / f"ppo_{steps}_steps.zip").write_bytes(b"model %d" % steps)
        (first / "checkpoints" / f"ppo_vecnormalize_{steps}_steps.pkl").write_bytes(b"stats %d" % steps)
    (first / "model.zip").write_bytes(b"the 1 M policy")
    (first / "pretrain.yaml").write_text("demo_steps: 20\n")
    (first / "eval_log.csv").write_text("timesteps,success_rate\n250,0.5\n500,0.9\n750,1.0\n")
    first_entry = _write_shipped_record(source, 4, finished=True, seconds=12.5, env_steps=1000)

    script.seed_run(source, tmp_path / "new", short_file, checkpoint=500)
    recipe, seed = recipe_of_run(tmp_path / "new")
    assert seed == 4 and recipe.difference(short) is None
    record = yaml.safe_load((tmp_path / "new" / "recipe.yaml").read_text())
    assert not record["stages"][0].get("finished") and "seconds" not in record["stages"][0]
    kept = stage_folder(tmp_path / "new", 1, "warm_start")
    assert sorted(checkpoints(kept)) == [500] and not (kept / "model.zip").exists()
    assert (kept / "checkpoints" / "ppo_500_steps.zip").read_bytes() == b"model 500"
    assert (kept / "eval_log.csv").read_text().split() == ["timesteps,success_rate", "250,0.5", "500,0.9"]
    assert demo_steps(kept) == 20
    with pytest.raises(ValueError, match=r"checkpoint must be one of .*\[250, 500\]"):
        script.seed_run(source, tmp_path / "new2", short_file, checkpoint=400)
    with pytest.raises(ValueError, match="n_timesteps"):  # without a checkpoint the budgets must agree
        script.seed_run(source, tmp_path / "new3", short_file)
    assert not script._budget_free({**first_entry["config"], "hyperparameters": {"learning_rate": "lin_3e-4"}})
    assert not script._budget_free({**first_entry["config"], "curriculum": {"start": 0.0}})


def test_the_learned_comparison_of_a_design_with_itself_has_no_gap(tmp_path, capsys):
    """The comparison script on the task-optimal tilt's committed records against themselves: every gap is zero
    with an interval around it, a seed beats another as often as it loses, and designs evaluated on other
    episodes are refused."""
    learned = _load_script(EXPERIMENTS / "design_study" / "learned.py")
    records = EXPERIMENTS / "recipe_seeds" / "previous_model" / "results"
    out = tmp_path / "comparison.md"
    learned.main(["--task-optimal", str(records), "--index-optimal", str(records), "--out", str(out)])
    text = out.read_text()
    assert text.startswith("# Learned policies at two designs") and text.endswith(capsys.readouterr().out)
    learned_cell = "0.998 [0.995, 1] / 4.97 [4.67, 5.14] / stuck 1 (of 600)"  # episode 6100134 of seed 1
    assert f"| learned (IQM over seeds) | {learned_cell} | {learned_cell} |" in text
    switch_cell = "0.980 [0.950, 0.992] / 12.1 / damage 3, stuck 1"
    assert f"| switch (scripted) | {switch_cell} | {switch_cell} |" in text
    assert "| learned | +0.0 [-0.3, +0.3] | +0.00 [-0.32, +0.32] | 0.5 [" in text
    assert "| stiff (scripted) | +0.0 [+0.0, +0.0] | +0.00 [+0.00, +0.00] | - |" in text
    assert "IQM trims none" in text

    other = tmp_path / "other"
    shutil.copytree(records, other)
    rows = (records / "scripted_eval.csv").read_text().splitlines()
    (other / "scripted_eval.csv").write_text("\n".join(rows[:-1]) + "\n")  # one episode fewer
    with pytest.raises(ValueError, match="different episode seeds"):
        learned.comparison(learned.load_design("a", records), learned.load_design("b", other))


def test_the_committed_learned_comparison_comes_from_the_committed_records(tmp_path, capsys):
    """results/learned_comparison.md is what learned.py makes of the two designs' committed sweep records (the
    three seeds at gamma 90 deg beside the recipe's seeds at gamma 60 deg), so a changed record or script shows."""
    learned = _load_script(EXPERIMENTS / "design_study" / "learned.py")
    out = tmp_path / "comparison.md"
    learned.main(["--out", str(out)])
    capsys.readouterr()
    committed = EXPERIMENTS / "design_study" / "results" / "learned_comparison.md"
    assert out.read_text() == committed.read_text()
    assert "training seeds 0 1 2) and at gamma 90 deg (training seeds 0 1 2)" in committed.read_text()


def _early_fixture(tmp_path: Path, seeds: tuple[int, ...]) -> Path:
    """A sweep record with the from-scratch start-shape study's committed logs of ``seeds`` (eval logs written
    before the shape columns existed, curriculum logs) under the layout ``pps-sweep --records`` keeps."""
    source = EXPERIMENTS / "scratch" / "results" / "scratch_start_shape_fix"
    sweep = tmp_path / "sweep_1m"
    lines = ["configuration,seed,episodes,success,switches"]
    for seed in seeds:
        run = sweep / "runs" / f"default_s{seed}"
        run.mkdir(parents=True)
        (run / "eval_log.csv").write_text((source / f"eval_log_s{seed}.csv").read_text())
        (run / "curriculum.csv").write_text((source / f"curriculum_s{seed}.csv").read_text())
        lines.append(f"default,{seed},200,1.0,True")
    (sweep / "trials.csv").write_text("\n".join(lines) + "\n")
    return sweep


def test_the_early_steps_table_reads_each_trials_logs(tmp_path):
    early = _load_script(EXPERIMENTS / "scratch_over_seeds" / "early.py")
    sweep = _early_fixture(tmp_path, (1, 2))
    out = tmp_path / "early.md"
    early.main(["--sweeps", str(sweep), "--until", "150000", "--out", str(out)])
    text = out.read_text()
    header = "| configuration | seed | held-out success, switching | 50,000 steps | 100,000 steps | 150,000 steps |"
    assert header in text
    # seed 1's log: 54 % at 50 000 steps with the curriculum at 0.2 (its raise to 0.3 came at 52 256), 0.8 at
    # 100 000 (0.9 at 106 752), 1.0 from 116 880 on; a log of that time has no shape columns
    row = "| 1 | 100.0 %, switches | 54 % / -, - deg / - / 0.2 | 78 % / -, - deg / - / 0.8 | 94 % / -, - deg / - / 1.0"
    row = f"| default {row}"
    assert row in text
    steps = [{"timesteps": "0", "difficulty": "0"}, {"timesteps": "10", "difficulty": "0.1"}]
    assert (early.difficulty_at(steps, 9.0), early.difficulty_at(steps, 10.0)) == (0.0, 0.1)

    # no config.yaml in these records: the learning columns are left empty
    assert "| default | 1 | 100.0 %, switches | 117 k | - | - | - |" in text


def test_the_learning_after_the_curriculum_follows_each_trials_schedule(tmp_path):
    early = _load_script(EXPERIMENTS / "scratch_over_seeds" / "early.py")
    # the 1 M schedule from 100 k to 400 k: 300 k - (400 k^2 - 100 k^2) / 2 M = 225 k; a constant rate: 300 k
    assert early.full_rate_steps(100e3, 400e3, 1e6) == pytest.approx(225e3)
    assert early.full_rate_steps(100e3, 400e3, math.inf) == 300e3
    assert early.full_rate_steps(100e3, 500e3, 400e3) == pytest.approx(300e3 - (400e3**2 - 100e3**2) / 800e3)
    sweep = _early_fixture(tmp_path, (1,))
    run = sweep / "runs" / "default_s1"
    config = {"n_timesteps": 409600, "hyperparameters": {"learning_rate": "lin_3e-4"}}
    for floor, horizon in ((None, 409600.0), (100, 409600.0), (1000000, 1000000.0)):  # the last one stays
        (run / "config.yaml").write_text(yaml.safe_dump({"PPS-Insert-v0": {**config, "schedule_min_timesteps": floor}}))
        assert early.schedule_of(run) == (409600, horizon)
    (run / "eval_log.csv").write_text("timesteps,success_rate,mean_delta_contact\n50000,0.5,40\n150000,0.9,12\n")
    row = next(line for line in early.schedule_lines(sweep) if line.startswith("| default | 1 |"))
    # curriculum at 1.0 from 116 880; switching first at 150 000; the floored (1 M) schedule after 116 880
    to_switch = early.full_rate_steps(116880, 150000, 1e6) / 1000
    to_end = early.full_rate_steps(116880, 409600, 1e6) / 1000
    assert row == f"| default | 1 | 100.0 %, switches | 117 k | 150 k | {to_switch:,.0f} k | {to_end:,.0f} k |"


def test_the_early_steps_table_refuses_trials_evaluated_at_other_steps(tmp_path):
    early = _load_script(EXPERIMENTS / "scratch_over_seeds" / "early.py")
    sweep = _early_fixture(tmp_path, (1, 2))
    (sweep / "runs" / "default_s2" / "eval_log.csv").write_text("timesteps,success_rate\n60000,0.5\n")
    with pytest.raises(ValueError, match=r"training evaluations at \[60000\], the sweep's first trial at"):
        early.report((sweep,), 150000)


def test_the_admittance_tuning_reproduces_a_committed_row(capsys):
    """The script behind early_switch's gain runs against today's library and prints the rows it is asked for;
    its committed output has one row per policy and gain."""
    tune = _load_script(EXPERIMENTS / "contact_model" / "tune_admittance.py")
    tune.main(["--episodes", "1", "--policies", "early_switch", "--gains", "2e-4", "3e-4"])
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "development seeds 2400-2400, 1 episodes per row"
    assert [line.split(":")[0] for line in lines[1:]] == [
        "early_switch, admittance 2.0e-04",
        "early_switch, admittance 3.0e-04",
    ]
    committed = (EXPERIMENTS / "contact_model" / "results" / "tune_admittance.txt").read_text().splitlines()
    assert committed[0] == "development seeds 2400-2439, 40 episodes per row"
    assert len(committed) == 1 + len(tune.POLICIES) * len(tune.GAINS)


def test_the_engines_comparison_regenerates_its_committed_table(tmp_path):
    compare = _load_script(EXPERIMENTS / "engines" / "compare.py")
    results = EXPERIMENTS / "engines" / "results"
    lines = compare.compare(results)
    assert "\n".join(lines) == (results / "agreement.md").read_text()
    assert "| PPS-Insert-v0 | stiff | 7700000-7700199 | 76.5 / 88.0 |" in lines[6]
    assert "Every policy agrees: no." in lines and "| mujoco | pretrained | 7600000-7600199 | 99.5 | 8.11 |" in lines

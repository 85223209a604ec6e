"""The sweep summary's per-trial table, read from kept trial records (the recipe over seeds)."""

import shutil
from pathlib import Path

import numpy as np
import yaml
from pps_agents.sweep.report import _trial_lines, collect, learning_curves

REPO = Path(__file__).resolve().parents[3]
KEPT = REPO / "experiments" / "recipe_seeds" / "previous_model" / "results"


def test_the_per_trial_table_gives_each_seeds_result_and_its_training_wall_time(tmp_path):
    trials = collect(KEPT)
    assert [t.seed for t in trials][:2] == [0, 1] and all(t.episodes == 200 for t in trials)
    for t in trials:
        stages = yaml.safe_load((KEPT / "runs" / f"default_s{t.seed}" / "recipe.yaml").read_text())["stages"]
        assert t.train_seconds == sum(stage["seconds"] for stage in stages)
    lines = _trial_lines(trials)
    row = next(line for line in lines if line.startswith("| default | 1 |"))
    assert row.endswith(f"| {trials[1].train_seconds / 60:.0f} |") and "yes" in row

    bare = tmp_path / "runs" / "default_s0"  # a trial without a recipe record: no wall time
    shutil.copytree(KEPT / "runs" / "default_s0", bare, ignore=shutil.ignore_patterns("recipe.yaml", "*.zip", "*.pkl"))
    (only,) = collect(tmp_path)
    assert np.isnan(only.train_seconds) and _trial_lines([only])[5].endswith("| - |")
    assert only.stage_starts == ()


def test_a_recipes_curves_span_its_stages_from_the_kept_records():
    """Today's records of the recipe: each trial's eval log holds all three stages, counted from the recipe's
    start, and the curves reach its end."""
    kept = REPO / "experiments" / "recipe_seeds" / "results"
    trials = collect(kept)
    for t in trials:
        stages = yaml.safe_load((kept / "runs" / f"default_s{t.seed}" / "recipe.yaml").read_text())["stages"]
        assert t.stage_starts == (stages[0]["env_steps"], stages[1]["env_steps"])
        assert t.curve[0, 0] < t.stage_starts[0] < t.stage_starts[1] < t.curve[-1, 0] <= stages[2]["env_steps"]
    (curve,) = learning_curves(trials).values()
    assert curve[-1, 0] > 1_900_000 and np.all(np.diff(curve[:, 0]) > 0)


def test_trials_come_by_configuration_and_then_by_seed_as_a_number(tmp_path):
    for name in ("default_s10", "default_s9", "another_s2"):
        shutil.copytree(
            KEPT / "runs" / "default_s0", tmp_path / "runs" / name, ignore=shutil.ignore_patterns("*.zip", "*.pkl")
        )
        meta = yaml.safe_load((tmp_path / "runs" / name / "trial.yaml").read_text())
        configuration, seed = name.rsplit("_s", 1)
        meta.update(configuration=configuration, seed=int(seed))
        (tmp_path / "runs" / name / "trial.yaml").write_text(yaml.safe_dump(meta))
    assert [(t.configuration, t.seed) for t in collect(tmp_path)] == [("another", 2), ("default", 9), ("default", 10)]

"""A sweep's kept records: an unfinished staged trial keeps its records and the one policy it goes on from,
resumes from them on another machine, and loses its resume point once it has finished."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
import yaml
from pps_agents.ppo.config import DEFAULT_CONFIG
from pps_agents.ppo.recipe import load_recipe, train_recipe
from pps_agents.runs import checkpoints
from pps_agents.sweep.driver import check_kept_trial
from pps_agents.sweep.records import UNFINISHED, restore_records, resume_policy, save_records

from ..ppo.test_recipe import SMALL, Killed


def _recipe(tmp_path: Path, learning_rate: float = 3e-4):
    path = tmp_path / f"recipe_{learning_rate}.yaml"
    stages = """\
        - name: warm_start
          n_timesteps: 512
        - name: friction
          n_timesteps: 768
          env_kwargs: {randomisation: {friction: [0.2, 1.0]}}
        """
    path.write_text(
        f"base: {DEFAULT_CONFIG}\nPPS-Insert-v0:\n  hyperparameters: {{learning_rate: {learning_rate}}}\n"
        "  pretrain: {policy: switch, episodes: 2, epochs: 1, learning_rate: 0.001}\n  stages:\n"
        + textwrap.indent(textwrap.dedent(stages), "    ")
    )
    return load_recipe(path).with_overrides(SMALL)


def _killed_in_the_second_stage(tmp_path: Path, run: Path):
    """The tiny recipe trained into ``run`` until the second evaluation of its second stage."""
    recipe = _recipe(tmp_path)
    log = run / "stages" / "2_friction" / "eval_log.csv"

    def killed(evaluation):
        if log.exists() and len(log.read_text().splitlines()) >= 3:
            raise Killed

    run.mkdir(parents=True)
    (run / "trial.yaml").write_text(yaml.safe_dump({"configuration": "default", "seed": 0}))
    with pytest.raises(Killed):
        train_recipe(recipe, run, 0, progress_bar=False, on_evaluation=killed)
    return recipe


def test_an_unfinished_trial_keeps_only_the_policy_it_goes_on_from_and_resumes_on_another_machine(tmp_path):
    out, kept, elsewhere = tmp_path / "out", tmp_path / "kept", tmp_path / "elsewhere"
    run = out / "runs" / "default_s0"
    recipe = _killed_in_the_second_stage(tmp_path, run)
    second = run / "stages" / "2_friction"
    newest = max(checkpoints(second))
    assert resume_policy(run) == list(checkpoints(second)[newest])

    assert save_records(out, kept) == ["default_s0"]
    point = kept / UNFINISHED / "default_s0"
    zips = sorted(p.relative_to(point).as_posix() for p in point.rglob("*.zip"))
    assert zips == [f"stages/2_friction/checkpoints/ppo_{newest}_steps.zip"]  # not the first stage's policy
    assert (point / "recipe.yaml").exists() and (point / "stages/1_warm_start/eval_log.csv").exists()
    assert not (kept / "runs").exists()  # no final record of a trial that has none

    assert restore_records(kept, elsewhere) == ["default_s0"]
    moved = elsewhere / "runs" / "default_s0"
    check_kept_trial(moved, recipe, 0)
    with pytest.raises(ValueError, match=r"learning_rate=0.0005 here, 0.0003 there"):
        check_kept_trial(moved, _recipe(tmp_path, learning_rate=5e-4), 0)
    assert train_recipe(recipe, moved, 0, resume=True, progress_bar=False) == moved / "model.zip"
    record = yaml.safe_load((moved / "recipe.yaml").read_text())
    assert [s["finished"] for s in record["stages"]] == [True, True]
    assert record["stages"][1]["env_steps"] >= 768 and newest in checkpoints(moved / "stages" / "2_friction")

    (moved / "final_eval.csv").write_text("policy,seed,success\ndefault_s0,0,True\n")  # as the trial ends
    assert save_records(elsewhere, kept) == ["default_s0"]
    assert not (kept / UNFINISHED).exists() and (kept / "runs" / "default_s0" / "final_eval.csv").exists()


def test_a_stage_without_a_checkpoint_goes_on_from_the_stage_before(tmp_path):
    run = tmp_path / "out" / "runs" / "default_s0"
    _killed_in_the_second_stage(tmp_path, run)
    second, first = run / "stages" / "2_friction", run / "stages" / "1_warm_start"
    for path in (second / "checkpoints").iterdir():
        path.unlink()
    assert resume_policy(run) == [first / "model.zip", first / "vecnormalize.pkl"]
    kept = tmp_path / "kept"
    save_records(tmp_path / "out", kept)
    point = kept / UNFINISHED / "default_s0"
    assert (point / "stages/1_warm_start/model.zip").exists() and not (point / "stages/2_friction").exists()
    restored = tmp_path / "restored"
    (restored / "runs" / "default_s0").mkdir(parents=True)  # this machine's own run of the trial is kept
    assert restore_records(kept, restored) == []

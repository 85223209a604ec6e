"""Every committed training config (``configs/``, the experiments' and the runs' saved ``config.yaml``) loads to
the configs it loaded to before the schema became the dataclasses' fields (``data/committed_configs.json``,
written by the loader of that time): a change of the loader that trains something else fails here."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from pps_agents.ppo.config import TrainConfig
from pps_agents.ppo.recipe import load_recipe
from pps_agents.runs import read_run_config

REPO = Path(__file__).resolve().parents[3]
EXPECTED = json.loads((Path(__file__).parent / "data" / "committed_configs.json").read_text())


def _loaded(path: Path) -> dict:
    if "seed" in yaml.safe_load(path.read_text()):  # a run's saved config: its seed beside its env id
        env_id, section, _ = read_run_config(path)
        return {"staged": False, "stages": [{"name": "train", "config": TrainConfig.parse(section, env_id).as_dict()}]}
    recipe = load_recipe(path)
    return {"staged": recipe.staged, **recipe.as_dict()}


def test_the_snapshot_holds_the_shipped_and_the_users_configs():
    assert {"configs/ppo_insert.yaml", "configs/ppo_insert_recipe.yaml", "agents/pretrained/config.yaml"} <= set(
        EXPECTED
    )
    assert len(EXPECTED) == 52


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_committed_config_loads_to_the_config_it_loaded_to(name):
    assert json.loads(json.dumps(_loaded(REPO / name))) == EXPECTED[name]

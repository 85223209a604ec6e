"""The config-key reference is generated from the fields of the training config and its sections."""

import sys
from dataclasses import fields
from pathlib import Path

from pps_agents.ppo.config import Curriculum, PretrainSpec, ResidualSpec, TrainConfig

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "docs"))

import configpage


def test_every_config_key_and_section_key_is_on_the_page_with_its_range():
    page = configpage.page()
    names = [f.name for f in fields(TrainConfig) if f.name != "env_id"]
    for section, cls in (("pretrain", PretrainSpec), ("curriculum", Curriculum), ("residual", ResidualSpec)):
        names += [f"{section}.{f.name}" for f in fields(cls)]
    for name in [*names, "stages"]:
        assert f"| `{name}` |" in page, name
    assert "| `n_envs` | required | an integer in [1, 64] |" in page
    assert "| `residual.scale` | required | a number in (0, 1] |" in page
    assert "one of ['pinned', 'subproc', 'dummy']" in page
    assert "any argument of `PPO` (`batch_size`, `clip_range`, `clip_range_vf`" in page and "`use_sde`" in page


def test_the_page_is_rewritten_only_when_it_changes(tmp_path):
    path = configpage.write_page(tmp_path)
    stamp = path.stat().st_mtime_ns
    configpage.write_page(tmp_path)
    assert path.stat().st_mtime_ns == stamp and path.read_text() == configpage.page()

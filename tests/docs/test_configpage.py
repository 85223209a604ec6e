"""The config-key reference is generated from the training config's fields, schema and key docs."""

import sys
from dataclasses import fields
from pathlib import Path

from pps_agents.ppo.config import KEY_DOCS, TrainConfig

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "docs"))

import configpage


def test_every_config_key_is_documented_and_on_the_page():
    names = {f.name for f in fields(TrainConfig)} - {"env_id"}
    assert set(KEY_DOCS) == names
    page = configpage.page()
    for name in [*names, "stages"]:
        assert f"| `{name}` |" in page, name
    assert "integer in [1, 64]" in page and "one of `pinned`, `subproc`, `dummy`" in page


def test_the_page_is_rewritten_only_when_it_changes(tmp_path):
    path = configpage.write_page(tmp_path)
    stamp = path.stat().st_mtime_ns
    configpage.write_page(tmp_path)
    assert path.stat().st_mtime_ns == stamp and path.read_text() == configpage.page()

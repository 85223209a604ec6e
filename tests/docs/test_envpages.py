"""The environment pages of the docs are generated from the code: each names every observation entry with
its indices, bounds and unit, every info key, and the docstring's sections."""

import sys
from pathlib import Path

import pytest

import pps_gym
from pps_gym.envs import env_class

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "docs"))
import envpages


@pytest.mark.parametrize("env_id", sorted(pps_gym.ENVIRONMENTS))
def test_an_env_page_holds_the_layout_the_info_keys_and_the_docstring(env_id):
    text = envpages.page(env_id)
    cls = env_class(env_id)
    for e in cls.task_class.layout().values():
        assert (
            f"| `{e.name}` | {e.slice.start}-{e.slice.stop - 1} | {e.size} | {e.low:g} | {e.high:g} | {e.unit} |"
            in text
        )
    for key in cls.task_class.info_keys:
        assert f"| `{key}` |" in text
    for section in ("Description", "Action Space", "Observation Space", "Rewards", "Episode End", "Info"):
        assert f"\n## {section}\n" in text
    assert ":class:" not in text and "-----" not in text.split("## Observation layout")[0]


def test_the_pages_are_written_for_every_shipped_env(tmp_path):
    written = envpages.write_pages(tmp_path)
    assert sorted(p.stem for p in written) == sorted(pps_gym.ENVIRONMENTS)

"""An optional package is imported where it is used; its absence names the extra of pps_gym that installs it,
read from the package's own requirements."""

import sys

import pytest

from pps_gym.extras import MissingExtraError, extras_of, require


def test_each_optional_package_is_found_under_its_extra():
    assert extras_of("minari") == ("data",)
    assert extras_of("stable_baselines3") == ("train",)
    assert extras_of("ray") == ("sweep",)
    assert extras_of("rl_zoo3") == ("zoo",)
    assert extras_of("pybullet") == ("sim",)
    assert extras_of("numpy") == ()  # a dependency of every install


def test_a_missing_optional_package_names_what_needs_it_and_the_extra(monkeypatch):
    for name in [n for n in sys.modules if n == "minari" or n.startswith("minari.")] + ["minari"]:
        monkeypatch.setitem(sys.modules, name, None)  # import minari now fails as if it were not installed
    with pytest.raises(
        MissingExtraError, match=r'a dataset needs minari, which is not installed: pip install "pps_gym\[data\]"'
    ):
        require("minari", "a dataset")
    from pps_agents.datasets import check_dataset_name

    with pytest.raises(MissingExtraError, match=r"pps_gym\[data\]"):
        check_dataset_name("pps/insert-v0")


def test_a_missing_module_of_no_extra_is_the_plain_error():
    with pytest.raises(ModuleNotFoundError) as caught:
        require("pps_gym.no_such_module", "this test")
    assert not isinstance(caught.value, MissingExtraError)


def test_each_console_script_of_pps_agents_goes_through_the_launcher_that_names_extras():
    from pathlib import Path

    import tomllib
    from pps_agents import cli

    scripts = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())["project"]["scripts"]
    launched = {prog: target for prog, target in scripts.items() if target.startswith("pps_agents")}
    assert sorted(launched) == sorted(cli.COMMANDS)
    for prog, target in launched.items():
        module, _, name = target.partition(":")
        assert module == "pps_agents.cli" and getattr(cli, name).__doc__ == f"``{prog}``."

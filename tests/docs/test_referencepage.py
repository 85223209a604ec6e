"""The module reference covers every public module and name, and ``make test`` builds the docs nitpicky, so
that a docstring's cross-reference to something that does not exist fails the build."""

import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "docs"))

import referencepage  # noqa: E402


def test_every_public_module_has_a_section_and_every_public_name_a_docstring():
    page = referencepage.page()
    names = [m.__name__ for m in referencepage.public_modules()]
    assert {
        "pps_gym.core",
        "pps_gym.sim",
        "pps_agents.ppo.config",
        "pps_agents.ppo.recipe",
        "pps_agents.schema",
    } <= set(names)
    for name in names:
        assert f"## `{name}`" in page, name
    assert ".. autoclass:: pps_gym.sim.CellSim" in page  # a re-exported class under its public path, once
    assert page.count(".. autoclass:: pps_gym.sim.cell.CellSim") == 0
    assert referencepage.undocumented() == []


def test_make_test_builds_the_docs_nitpicky_and_warnings_fail_it():
    target = re.search(r"^test:.*?(?=^\S)", (REPO / "Makefile").read_text(), re.DOTALL | re.MULTILINE)[0]
    build = next(line for line in target.splitlines() if "sphinx-build" in line).split()
    assert "-n" in build and "-W" in build

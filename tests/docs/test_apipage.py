"""The API reference of writing a task is generated from the modules' ``__all__``: every name the docs' example
tasks import from pps_gym and pps_agents has an entry, and a public name without a docstring fails the build."""

from __future__ import annotations

import ast
import importlib
import sys
import types
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "docs"))
import apipage

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples"


def _documented_objects() -> tuple[set[int], set[str]]:
    """The ids of the classes and functions the page documents, and the names of its constants."""
    ids, names = set(), set()
    for line in apipage.page().splitlines():
        if line.startswith(".. auto"):
            kind, dotted = line.split("::")[0][len(".. auto") :], line.split("::")[1].strip()
            module, _, attr = dotted.rpartition(".")
            obj = getattr(importlib.import_module(module), attr)
            (names.add(attr) if kind == "data" else ids.add(id(obj)))
    return ids, names


def test_every_name_the_example_tasks_import_has_an_entry():
    ids, names = _documented_objects()
    imported = [
        (node.module, alias.name)
        for path in EXAMPLES.glob("*.py")
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] in ("pps_gym", "pps_agents")
        for alias in node.names
    ]
    assert len(imported) >= 20
    core = ("pps_gym.core", "pps_gym.core.rotations")  # the analytic core's reference is its own page section
    missing = [
        f"{module}.{name}"
        for module, name in imported
        if module not in core and id(getattr(importlib.import_module(module), name)) not in ids and name not in names
    ]
    assert not missing
    assert ".. autoclass:: pps_gym.sim.CellSim\n   :members:" in apipage.page()  # add_fixture, contacts, ...


def test_each_public_name_is_documented_once_and_all_have_docstrings():
    directives = [line for line in apipage.page().splitlines() if line.startswith(".. auto")]
    assert len(directives) == len(set(directives)) > 60
    assert apipage.undocumented() == []


def test_a_public_name_or_method_without_a_docstring_is_reported(monkeypatch):
    probe = types.ModuleType("pps_gym._probe")

    def bare(x):
        return x

    class Documented:
        """A class whose public method says nothing."""

        def method(self):
            return None

    bare.__module__ = Documented.__module__ = "pps_gym._probe"
    probe.bare, probe.Documented, probe.__all__ = bare, Documented, ["bare", "Documented"]
    monkeypatch.setitem(sys.modules, "pps_gym._probe", probe)
    monkeypatch.setattr(apipage, "SECTIONS", {"Probe": ("pps_gym._probe",)})
    assert apipage.undocumented() == ["pps_gym._probe.bare", "pps_gym._probe.Documented.method"]

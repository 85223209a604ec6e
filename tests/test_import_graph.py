"""The import graph of pps_gym and pps_agents, read from the source with ``ast``: no cycles, every import of
the project's own modules at module level (import-time order is the dependency order), the arrows one way
(the core imports no simulator, only ``pps_gym.sim`` imports pybullet, pps_gym never imports pps_agents)."""

from __future__ import annotations

import ast
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: package name -> its source folder
PACKAGES = {"pps_gym": ROOT / "pps_gym", "pps_agents": ROOT / "agents"}


@dataclass(frozen=True)
class Import:
    """An import statement of ``source``: the project module or the outside module it names, and whether
    it runs at import time (module level) or inside a function."""

    source: str
    target: str
    module_level: bool


def modules() -> dict[str, Path]:
    """Every module of the two packages by dotted name (a package by its own name)."""
    found = {}
    for package, folder in PACKAGES.items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join((package, *parts))] = path
    return found


def _resolve(name: str, known: dict[str, Path]) -> str:
    """The project module ``name`` is, or the longest known package that holds it, or ``name`` itself."""
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name


def imports(module: str, path: Path, known: dict[str, Path]) -> list[Import]:
    """The imports of ``module`` (at ``path``), relative ones resolved."""
    tree = ast.parse(path.read_text())
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    in_function = {
        id(n) for f in ast.walk(tree) if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef) for n in ast.walk(f)
    }
    found = []
    for node in ast.walk(tree):
        level = id(node) not in in_function
        if isinstance(node, ast.Import):
            found += [Import(module, _resolve(a.name, known) or a.name, level) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, *([base] if base else [])])
            for alias in node.names:
                candidate = f"{base}.{alias.name}"
                target = candidate if candidate in known else (_resolve(base, known) or base)
                found.append(Import(module, target, level))
    return found


def graph() -> tuple[dict[str, Path], list[Import]]:
    known = modules()
    return known, [i for m, p in known.items() for i in imports(m, p, known)]


def cycles(nodes: list[str], edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module, or of one that imports itself (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in edges.get(v, ()):
                found.append(sorted(component))

    for v in nodes:
        if v not in index:
            visit(v)
    return found


def layers(known: dict[str, Path]) -> Counter[str]:
    """Module count per layer: each package's sub-packages (``pps_agents.ppo``, ...) and top-level modules."""
    return Counter(".".join(m.split(".")[:2]) if known[m].parent != PACKAGES[m.split(".")[0]] else m for m in known)


def test_the_project_has_no_import_cycle():
    known, found = graph()
    edges: dict[str, set[str]] = {}
    for i in found:
        if i.target in known and i.target != i.source:
            edges.setdefault(i.source, set()).add(i.target)
    assert cycles(sorted(known), edges) == []
    print("\n".join(f"{layer}: {count} modules" for layer, count in sorted(layers(known).items())))


def test_the_project_imports_its_own_modules_at_import_time():
    known, found = graph()
    inside = sorted(f"{i.source} -> {i.target}" for i in found if i.target in known and not i.module_level)
    assert inside == []


def test_the_arrows_point_one_way():
    _, found = graph()
    wrong = []
    for i in found:
        top, core = i.target.split(".")[0], i.source.startswith("pps_gym.core")
        if i.source.startswith("pps_gym") and top == "pps_agents":
            wrong.append(f"{i.source} imports {i.target}: pps_gym never imports pps_agents")
        if core and (top in ("pybullet", "gymnasium") or i.target.startswith(("pps_gym.sim", "pps_gym.envs"))):
            wrong.append(f"{i.source} imports {i.target}: the core is NumPy/SciPy only")
        if top == "pybullet" and not i.source.startswith("pps_gym.sim"):
            wrong.append(f"{i.source} imports pybullet: only pps_gym.sim does")
    assert wrong == []


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("import os\n", []),
        ("from . import b\n", ["pkg.b"]),
        ("def f():\n    from .b import x\n", ["pkg.b (in a function)"]),
    ],
)
def test_the_reader_finds_module_and_function_imports(tmp_path, source, expected):
    (tmp_path / "a.py").write_text(source)
    known = {"pkg": tmp_path / "__init__.py", "pkg.a": tmp_path / "a.py", "pkg.b": tmp_path / "b.py"}
    found = [i for i in imports("pkg.a", tmp_path / "a.py", known) if i.target in known]
    assert [i.target + ("" if i.module_level else " (in a function)") for i in found] == expected


def test_a_cycle_is_found():
    assert cycles(["a", "b", "c"], {"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c"]]
    assert cycles(["a", "b"], {"a": {"b"}}) == []

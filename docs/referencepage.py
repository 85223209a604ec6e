"""The reference of every public module of pps_gym and pps_agents, generated at every build: one section per
module that has an ``__all__``, one autodoc entry per public name, documented once under its public path (a
package that re-exports it, else the module that defines it). With Sphinx's nitpicky mode (``make test`` builds with
``-n -W``), a docstring's cross-reference to a module, class or function that does not exist fails the build."""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

from sphinx.pycode import ModuleAnalyzer

#: the packages documented
PACKAGES = ("pps_gym", "pps_agents")
PAGE = "reference.md"
#: packages whose ``__all__`` only re-exports, lazily, names of their modules
LAZY_EXPORTS = ("pps_agents",)


def public_modules() -> list[ModuleType]:
    """Every module of :data:`PACKAGES` with an ``__all__``, none whose name has a part starting with ``_``."""
    found = []
    for package_name in PACKAGES:
        package = importlib.import_module(package_name)
        names = [package_name] + [
            m.name for m in pkgutil.walk_packages(package.__path__, f"{package_name}.") if "._" not in m.name
        ]
        for name in names:
            module = importlib.import_module(name)
            if isinstance(getattr(module, "__all__", None), list | tuple):
                found.append(module)
    return found


def _homes() -> dict[int, str]:
    """Each public class's and function's home: the first public module (a package before its modules) whose
    ``__all__`` has it, so that its public path (``pps_gym.sim.CellSim``) is the one documented; autodoc adds
    the path of the module that defines it as its canonical name, so both resolve."""
    homes: dict[int, str] = {}
    modules = public_modules()  # pps_agents' lazy exports last: each is documented where its module is
    for module in sorted(modules, key=lambda m: m.__name__ in LAZY_EXPORTS):
        for attr in module.__all__:
            obj = getattr(module, attr)
            if not _is_data(obj):
                homes.setdefault(id(obj), module.__name__)
    return homes


def data_home(attr: str, obj: Any) -> str | None:
    """The module of these packages whose ``#:`` doc comment documents the constant ``obj``, public as
    ``attr``, where it is assigned; None where there is none."""
    modules = [m for n, m in sorted(sys.modules.items()) if n.split(".")[0] in ("pps_gym", "pps_agents") and m]
    for module in modules:
        if getattr(module, attr, None) is obj and hasattr(module, "__file__"):
            if ("", attr) in ModuleAnalyzer.for_module(module.__name__).find_attr_docs():
                return module.__name__
    return None


def _documented_here(obj: Any, attr: str, module: ModuleType, homes: dict[int, str]) -> bool:
    """Whether ``module`` documents ``obj``: its home, or (a constant) the module of its ``#:`` doc comment."""
    if _is_data(obj):
        return data_home(attr, obj) == module.__name__
    return homes[id(obj)] == module.__name__


def _directive(obj: Any, dotted: str) -> str:
    if inspect.isclass(obj):
        return f".. autoclass:: {dotted}\n   :members:\n   :show-inheritance:\n"
    if _is_function(obj):
        return f".. autofunction:: {dotted}\n"
    return f".. autodata:: {dotted}\n   :no-value:\n"


def entries() -> list[tuple[str, list[str]]]:
    """(module name, [the autodoc directives of the names it defines]) for every public module."""
    homes = _homes()
    out = []
    for module in public_modules():
        rows = []
        for attr in module.__all__:
            obj = getattr(module, attr)
            if _documented_here(obj, attr, module, homes):
                rows.append(_directive(obj, f"{module.__name__}.{attr}"))
        out.append((module.__name__, rows))
    return out


def _is_data(obj: Any) -> bool:
    return not (inspect.isclass(obj) or _is_function(obj))


def _is_function(obj: Any) -> bool:
    """A function, or one wrapped by ``functools.cache``."""
    return inspect.isfunction(obj) or inspect.isfunction(getattr(obj, "__wrapped__", None))


def page() -> str:
    """The Markdown page: a section per public module, its docstring and its names."""
    parts = [
        "# Module reference",
        "",
        "Every public module of `pps_gym` and `pps_agents` with the names of its `__all__`, generated from their "
        "docstrings at every build. [Writing a task](api-tasks.md) gathers what a task's author imports.",
    ]
    for name, rows in entries():
        body = "\n".join([f".. automodule:: {name}\n   :no-members:\n", *rows])
        parts += ["", f"## `{name}`", "", "```{eval-rst}", body.rstrip(), "```"]
    return "\n".join(parts) + "\n"


def write_page(folder: Path) -> Path:
    """Write the page into ``folder`` (only when it changed, so that Sphinx does not rebuild it)."""
    path = folder / PAGE
    text = page()
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path


def undocumented() -> list[str]:
    """The public names of every public module that have no docstring (a constant: no ``#:`` doc comment
    where it is assigned), which the page could not say anything of."""
    missing = []
    for module in public_modules():
        for attr in module.__all__:
            obj = getattr(module, attr)
            if (_is_data(obj) and data_home(attr, obj) is None) or (not _is_data(obj) and not inspect.getdoc(obj)):
                missing.append(f"{module.__name__}.{attr}")
    return missing

"""The API reference of what a task's author imports, generated at every build from the modules' ``__all__``
(autodoc: each name's docstring, with its units), and the check that fails the build where a public name, or a
public method of a public class, has no docstring: every public name has an entry that says what it is."""

from __future__ import annotations

import importlib
import inspect
from pathlib import Path
from typing import Any

import referencepage
from referencepage import data_home

#: section title -> the modules whose ``__all__`` it documents, in order; a name re-exported by a later
#: module (``pps_gym.envs`` re-exports the task interface) is documented once, where it first appears
SECTIONS: dict[str, tuple[str, ...]] = {
    "Registering a task": ("pps_gym",),
    "The task interface": (
        "pps_gym.envs.core",
        "pps_gym.envs.pps_env",
        "pps_gym.envs.layout",
        "pps_gym.envs.robot",
        "pps_gym.envs.registry",
        "pps_gym.envs.config",
        "pps_gym.envs.thresholds",
        "pps_gym.core.checks",
    ),
    "The cell: the tool, fixtures and contacts": ("pps_gym.sim",),
    "The shipped tasks": ("pps_gym.envs",),
    "A task's agents: scripted policies and the evaluation's contract": (
        "pps_agents.tasks",
        "pps_agents.scripted",
        "pps_agents.scripted.base",
    ),
    "Optional packages and worker processes": ("pps_gym.extras", "pps_gym.workers"),
}
PAGE = "api-tasks.md"


def _kind(obj: Any) -> str:
    if inspect.isclass(obj):
        return "class"
    if inspect.isfunction(obj):
        return "function"
    return "data"


def _entries() -> list[tuple[str, list[tuple[str, str, Any]]]]:
    """(section, [(kind, dotted name, object)]) with each object once."""
    seen: set[Any] = set()
    sections = []
    reference_homes = referencepage._homes()
    for title, modules in SECTIONS.items():
        rows = []
        for name in modules:
            module = importlib.import_module(name)
            for attr in module.__all__:
                obj = getattr(module, attr)
                kind = _kind(obj)
                # under the path the module reference documents it at, so that its cross-references resolve
                home = (data_home(attr, obj) or name) if kind == "data" else reference_homes.get(id(obj), name)
                key = (home, attr) if kind == "data" else id(obj)  # small ints are one object
                if key in seen:
                    continue
                seen.add(key)
                rows.append((kind, f"{home}.{attr}", obj))
        sections.append((title, rows))
    return sections


def _directive(kind: str, dotted: str) -> str:
    """An entry of the page; the module reference (``referencepage.py``) holds the one that links resolve to."""
    if kind == "class":
        return f".. autoclass:: {dotted}\n   :members:\n   :show-inheritance:\n   :no-index:\n"
    return f".. auto{kind}:: {dotted}\n   :no-index:\n"


def page() -> str:
    """The Markdown page: one section per :data:`SECTIONS` entry, one autodoc directive per public name."""
    parts = [
        "# API reference: writing a task",
        "",
        "Every public name a task's author imports, generated from the modules' `__all__` (the build fails "
        "where one has no docstring). [Adding a task](examples/README.md) and [a contact task of one's "
        "own](examples/contact-task.md) use them.",
    ]
    for title, rows in _entries():
        directives = "\n".join(_directive(kind, dotted) for kind, dotted, _ in rows)
        parts += ["", f"## {title}", "", "```{eval-rst}", directives.rstrip(), "```"]
    return "\n".join(parts) + "\n"


def write_page(folder: Path) -> Path:
    """Write the page into ``folder`` (the docs' source folder); returns its path."""
    path = folder / PAGE
    path.write_text(page())
    return path


def _public_members(cls: type) -> list[str]:
    """The public methods and properties ``cls`` itself defines."""
    return [
        name
        for name, value in vars(cls).items()
        if not name.startswith("_") and (inspect.isfunction(value) or isinstance(value, property | classmethod))
    ]


def _documented_member(cls: type, name: str) -> bool:
    """Whether ``cls.name`` has a docstring of its own or of the class of these packages it overrides (one
    inherited from another package, such as Gymnasium's ``Env.step``, does not say what it does here)."""
    for base in cls.__mro__:
        if name in vars(base):
            value = vars(base)[name]
            doc = (value.fget if isinstance(value, property) else getattr(value, "__func__", value)).__doc__
            if doc:
                return base.__module__.split(".")[0] in ("pps_gym", "pps_agents")
    return False


def undocumented() -> list[str]:
    """The public names of the page, and the public methods of its classes, that have no docstring."""
    missing = []
    for _, rows in _entries():
        for kind, dotted, obj in rows:
            if kind == "data":
                if data_home(dotted.rpartition(".")[2], obj) is None:
                    missing.append(dotted)
                continue
            if not inspect.getdoc(obj):
                missing.append(dotted)
            if kind == "class":
                missing += [f"{dotted}.{m}" for m in _public_members(obj) if not _documented_member(obj, m)]
    return missing

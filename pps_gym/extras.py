"""Optional packages, imported where they are used: a missing one is an error that names the extra of
``pps_gym`` that installs it, read from the installed package's own requirements (``pyproject.toml``)."""

from __future__ import annotations

import importlib
from importlib import metadata
from types import ModuleType

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name  # packaging: a dependency of matplotlib

__all__ = ["MissingExtraError", "extras_of", "missing_package", "require"]


class MissingExtraError(ModuleNotFoundError):
    """An optional package is missing; the message names what needs it and the extra that installs it."""


def extras_of(module: str) -> tuple[str, ...]:
    """The extras of ``pps_gym`` whose requirements install the top-level module ``module`` (its distribution
    named like it, e.g. ``stable_baselines3`` -> ``stable-baselines3``); empty where none does or where the
    package's metadata is not installed."""
    try:
        meta = metadata.metadata("pps_gym")
    except metadata.PackageNotFoundError:
        return ()
    wanted = canonicalize_name(module.split(".")[0])
    requirements = [Requirement(line) for line in meta.get_all("Requires-Dist") or []]
    return tuple(
        extra
        for extra in meta.get_all("Provides-Extra") or []
        if any(
            canonicalize_name(r.name) == wanted and r.marker and r.marker.evaluate({"extra": extra})
            for r in requirements
        )
    )


def missing_package(exc: ModuleNotFoundError, needed_by: str) -> str | None:
    """What to say of ``exc`` when the module it misses is installed by an extra of ``pps_gym``: that
    ``needed_by`` needs it and the ``pip install`` that brings it; None for any other missing module."""
    missing = (exc.name or "").split(".")[0]
    extras = extras_of(missing) if missing else ()
    if not extras:
        return None
    return f'{needed_by} needs {missing}, which is not installed: pip install "pps_gym[{extras[0]}]"'


def require(module: str, needed_by: str) -> ModuleType:
    """``importlib.import_module(module)``; where it, or a package it imports, is an optional one that is
    not installed, :class:`MissingExtraError` saying that ``needed_by`` needs it and which extra installs it
    (``pip install "pps_gym[data]"``)."""
    try:
        return importlib.import_module(module)
    except MissingExtraError:
        raise  # said already, where the package was imported
    except ModuleNotFoundError as exc:
        message = missing_package(exc, needed_by)
        if message is None:
            raise
        raise MissingExtraError(message, name=exc.name) from None

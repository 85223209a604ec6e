"""A config's schema is its frozen dataclasses: each field carries its type (the annotation), its range and a
one-line doc (:func:`key`); :func:`check_fields` checks them once, in ``__post_init__``, with errors that name
the key and the allowed values; :func:`parse_section` builds a section from its YAML mapping; :func:`allowed`
and :func:`field_doc` write the docs' rows. A section handed on to a library as keyword arguments (PPO's
hyperparameters, the policy's keyword arguments) is checked against that callable's signature instead
(:func:`check_kwargs`), so that every argument it takes is accepted, and typed where it is annotated.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import operator
import types
import typing
from collections.abc import Callable, Iterable, Mapping
from dataclasses import MISSING, Field, dataclass, field, fields, is_dataclass
from typing import Any

__all__ = [
    "KeySpec",
    "allowed",
    "check_fields",
    "check_kwargs",
    "describe",
    "field_doc",
    "fits",
    "key",
    "keyword_parameters",
    "parse_section",
    "resolve_class",
    "resolve_kwargs",
    "section_type",
]

_SPEC = "pps_key"


@dataclass(frozen=True)
class KeySpec:
    """A config key's range and doc: ``low``/``high`` bound a number (``low_open``: ``low`` excluded),
    ``choices`` list the values a string may take, ``null`` says what null means for a key that may be null."""

    doc: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    choices: tuple[Any, ...] | None = None
    null: str = ""


def key(
    doc: str,
    *,
    default: Any = MISSING,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    choices: Iterable[Any] | None = None,
    null: str = "",
) -> Any:
    """A dataclass field that is a config key: its doc, range and default (none: the key is required)."""
    spec = KeySpec(doc, low, high, low_open, None if choices is None else tuple(choices), null)
    return field(default=default, metadata={_SPEC: spec})


def _spec(f: Field[Any]) -> KeySpec:
    return f.metadata[_SPEC]


@functools.cache
def _hints(cls: Any) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _parts(hint: Any) -> tuple[Any, bool]:
    """The type a hint holds besides None, and whether it may be None."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        args = typing.get_args(hint)
        rest = [a for a in args if a is not type(None)]
        return functools.reduce(operator.or_, rest), type(None) in args
    return hint, False


def section_type(cls: type, name: str) -> type | None:
    """The dataclass of the section ``name`` of ``cls`` (a field typed ``Section | None``), or None."""
    base, _ = _parts(_hints(cls)[name])
    return base if isinstance(base, type) and is_dataclass(base) else None


def _phrase(base: Any, spec: KeySpec) -> str:
    """What a value of type ``base`` in the range of ``spec`` is, in words (``an integer in [1, 64]``)."""
    if spec.choices is not None:
        return "one of " + str(list(spec.choices))
    bounds = ""
    if spec.low is not None and spec.high is not None:
        number = (lambda v: str(int(v))) if base is int else (lambda v: f"{v:g}")
        bounds = f" in {'(' if spec.low_open else '['}{number(spec.low)}, {number(spec.high)}]"
    if base is int:
        return "an integer" + bounds
    if base is float:
        return "a number" + bounds
    if base is str:
        return "a non-empty string"
    if base is bool:
        return "true or false"
    if is_dataclass(base):
        return "a mapping of " + ", ".join(f.name for f in fields(base))
    return describe(base)


def allowed(cls: type, name: str) -> str:
    """The values the key ``name`` of ``cls`` takes, in words (the docs' column and the errors')."""
    base, nullable = _parts(_hints(cls)[name])
    spec = _spec(next(f for f in fields(cls) if f.name == name))
    phrase = _phrase(base, spec)
    return f"null{f' ({spec.null})' if spec.null else ''} or {phrase}" if nullable else phrase


def field_doc(cls: type, name: str) -> str:
    """The one-line doc of the key ``name`` of ``cls``."""
    return _spec(next(f for f in fields(cls) if f.name == name)).doc


def _in_range(value: float, spec: KeySpec) -> bool:
    if spec.low is not None and (value <= spec.low if spec.low_open else value < spec.low):
        return False
    return spec.high is None or value <= spec.high


def _checked(base: Any, value: Any, spec: KeySpec) -> tuple[bool, Any]:
    """Whether ``value`` is of ``base`` within ``spec`` (an int given for a float becomes a float)."""
    if base is int:
        ok = isinstance(value, int) and not isinstance(value, bool) and _in_range(value, spec)
    elif base is float:
        ok = isinstance(value, int | float) and not isinstance(value, bool) and _in_range(value, spec)
        value = float(value) if ok else value
    elif base is str:
        ok = isinstance(value, str) and bool(value) and (spec.choices is None or value in spec.choices)
    elif is_dataclass(base):
        ok = isinstance(value, base)  # type: ignore[arg-type]
    else:
        ok = fits(value, base)
    return ok, value


def check_fields(obj: Any, prefix: str = "") -> None:
    """Check every config key of the dataclass instance ``obj`` against its type and range, with errors
    naming ``prefix + key``; an int given for a float field is stored as a float."""
    cls: Any = type(obj)
    for f in fields(obj):
        if _SPEC not in f.metadata:
            continue
        value = getattr(obj, f.name)
        base, nullable = _parts(_hints(cls)[f.name])
        if value is None and nullable:
            continue
        ok, value = _checked(base, value, _spec(f))
        if not ok:
            raise ValueError(f"{prefix}{f.name} must be {allowed(cls, f.name)}, got {getattr(obj, f.name)!r}")
        object.__setattr__(obj, f.name, value)


def parse_section(cls: type, data: Any, name: str) -> Any:
    """The section ``name`` of dataclass ``cls`` from its YAML mapping ``data``: its required keys, any of
    its optional ones, nothing else."""
    required = [f.name for f in fields(cls) if f.default is MISSING]
    optional = [f.name for f in fields(cls) if f.default is not MISSING]
    if not isinstance(data, Mapping) or set(data) - {*required, *optional} or set(required) - set(data):
        also = f" and optionally {optional}" if optional else ""
        raise ValueError(f"{name} must be null or a mapping with the keys {required}{also}, got {data!r}")
    return cls(**data)


# -- keyword arguments checked against a callable's signature ------------------------------------------------


def _signature(function: Callable[..., Any]) -> inspect.Signature:
    try:
        return inspect.signature(function, eval_str=True)
    except (NameError, TypeError, SyntaxError):  # an annotation only a type checker resolves
        return inspect.signature(function)


@functools.cache
def keyword_parameters(target: Callable[..., Any]) -> Mapping[str, inspect.Parameter]:
    """The keyword parameters ``target`` takes, a class's ``**kwargs`` followed up its bases' ``__init__``
    (read once per target: every config built checks its sections against them)."""
    owners = [c for c in target.__mro__ if "__init__" in vars(c)] if isinstance(target, type) else [target]
    out: dict[str, inspect.Parameter] = {}
    for owner in owners:
        signature = _signature(vars(owner)["__init__"] if isinstance(owner, type) else owner)
        for name, p in signature.parameters.items():
            if name != "self" and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
                out.setdefault(name, p)
        if not any(p.kind is p.VAR_KEYWORD for p in signature.parameters.values()):
            break
    return types.MappingProxyType(out)


def _name(hint: Any) -> str:
    return getattr(hint, "__name__", str(hint))


def describe(hint: Any) -> str:
    """A type hint in words, as a YAML value of it is written."""
    base, nullable = _parts(hint)
    if nullable:
        return f"null or {describe(base)}"
    origin, args = typing.get_origin(base), typing.get_args(base)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(describe(a) for a in args)
    words = {int: "an integer", float: "a number", bool: "true or false", str: "a string"}
    if base in words:
        return words[base]
    if origin is list:
        return f"a list of ({describe(args[0])})" if args else "a list"
    if origin in (dict, Mapping) or base in (dict, Mapping):
        return "a mapping"
    if origin is type:
        return f"the name of a {_name(args[0])} class (torch.nn.ReLU, or ReLU)"
    if origin is Callable or base is Callable:
        return "rl-zoo3's 'lin_<number>' (a linear decay to 0)"
    return _name(base)


def resolve_class(name: str, base: type) -> type:
    """The subclass of ``base`` called ``name``: a dotted path (``torch.nn.ReLU``) or a name in ``torch.nn``,
    ``torch.optim`` or ``base``'s module."""
    module, _, attr = name.rpartition(".")
    candidates = [module] if module else ["torch.nn", "torch.optim", base.__module__]
    for where in candidates:
        try:
            found = getattr(importlib.import_module(where), attr, None)
        except ImportError:
            continue
        if isinstance(found, type) and issubclass(found, base):
            return found
    raise ValueError(f"{name!r} names no {base.__name__} class (looked in {', '.join(candidates)})")


def fits(value: Any, hint: Any) -> bool:
    """Whether a YAML value fits the type hint (a class named by a string for ``type[X]``, ``lin_<x>`` for a
    callable); a hint it cannot read (a string, a class no YAML value is) accepts anything."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any or isinstance(hint, str | typing.ForwardRef):
        return True
    if origin in (typing.Union, types.UnionType):
        return any(fits(value, a) for a in args)
    if hint is type(None):
        return value is None
    if hint is bool:
        return isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if hint is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if hint is str:
        return isinstance(value, str)
    if origin is list:
        return isinstance(value, list) and (not args or all(fits(v, args[0]) for v in value))
    if origin in (dict, Mapping) or hint in (dict, Mapping):
        return isinstance(value, Mapping) and (len(args) < 2 or all(fits(v, args[1]) for v in value.values()))
    if origin is type:
        if isinstance(value, type):
            return issubclass(value, args[0])
        try:
            return isinstance(value, str) and bool(resolve_class(value, args[0]))
        except ValueError:
            return False
    if origin is Callable or hint is Callable:
        return isinstance(value, str) and value.startswith("lin_")
    return True


def check_kwargs(name: str, given: Mapping[str, Any], target: Callable[..., Any], exclude: Mapping[str, str]) -> None:
    """Check the config section ``name`` as keyword arguments of ``target``: every key one of its parameters
    (``exclude``: the ones the trainer sets, each with where it comes from), every value of its annotation."""
    params = keyword_parameters(target)
    set_elsewhere = sorted(set(given) & set(exclude))
    if set_elsewhere:
        where = "; ".join(f"{k}: {exclude[k]}" for k in set_elsewhere)
        raise ValueError(f"{name} may not set {set_elsewhere}, which pps-train sets ({where})")
    unknown = sorted(set(given) - set(params))
    if unknown:
        takes = sorted(set(params) - set(exclude))
        raise ValueError(f"unknown {name} keys {unknown}: {_name(target)} takes {takes}")
    for k, value in given.items():
        hint = params[k].annotation
        if hint is not inspect.Parameter.empty and not fits(value, hint):
            raise ValueError(f"{name}.{k} must be {describe(hint)}, got {value!r}")


def resolve_kwargs(given: Mapping[str, Any], target: Callable[..., Any]) -> dict[str, Any]:
    """``given`` with each class named by a string (a ``type[X]`` parameter of ``target``) made that class."""
    params = keyword_parameters(target)
    out = dict(given)
    for k, value in given.items():
        hint, _ = _parts(params[k].annotation) if k in params else (None, False)
        if isinstance(value, str) and typing.get_origin(hint) is type:
            out[k] = resolve_class(value, typing.get_args(hint)[0])
    return out

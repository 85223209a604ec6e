"""Worker processes started from a script that lacks the ``if __name__ == "__main__":`` guard.

A worker started with the ``spawn`` or ``forkserver`` method imports the main script again before it runs
its job. A script whose top level calls the library outside the guard would start workers again from
that import: Python refuses (a ``RuntimeError`` in every worker), and a ``multiprocessing.Pool`` replaces
the failed workers for ever. :func:`can_start_workers` sees such a call before any worker starts and falls
back to the caller's own process, with a warning that says what to add.
"""

from __future__ import annotations

import ast
import multiprocessing
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from functools import cache
from pathlib import Path
from types import FrameType

__all__ = ["UnguardedMainWarning", "can_start_workers", "spawn_pool", "unguarded_main_call"]


class UnguardedMainWarning(UserWarning):
    """Work that would have gone to worker processes runs in this process: the main script calls the
    library at its top level outside ``if __name__ == "__main__":``."""


def _is_main_test(test: ast.expr) -> bool:
    """Whether ``test`` is ``__name__ == "__main__"`` (either way round)."""
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1 and isinstance(test.ops[0], ast.Eq)):
        return False
    sides = [test.left, *test.comparators]
    names = [s.id for s in sides if isinstance(s, ast.Name)]
    values = [s.value for s in sides if isinstance(s, ast.Constant)]
    return names == ["__name__"] and values == ["__main__"]


@cache
def _guarded_lines(path: str) -> tuple[tuple[int, int], ...]:
    """The line ranges of the ``if __name__ == "__main__":`` blocks of the script at ``path``."""
    try:
        tree = ast.parse(Path(path).read_text(), path)
    except (OSError, SyntaxError, ValueError):
        return ((1, sys.maxsize),)  # a source that cannot be read: trust it
    return tuple(
        (node.lineno, node.end_lineno or node.lineno)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and _is_main_test(node.test)
    )


def _main_module_frame(frame: FrameType | None) -> FrameType | None:
    """The frame of the main script's top-level code among ``frame`` and its callers, if any."""
    main = sys.modules.get("__main__")
    while frame is not None:
        if frame.f_code.co_name == "<module>" and main is not None and frame.f_globals is vars(main):
            return frame
        frame = frame.f_back
    return None


def unguarded_main_call() -> str | None:
    """``"script.py:LINE"`` where this call comes from the main script's top-level code outside an
    ``if __name__ == "__main__":`` block, so that a worker importing the script would run it again; None
    otherwise (a call from inside the guard, from a function only, from ``python -c`` or an interactive
    session, which a worker does not import)."""
    path = getattr(sys.modules.get("__main__"), "__file__", None)
    frame = _main_module_frame(sys._getframe(1))
    if path is None or frame is None:
        return None
    line = frame.f_lineno
    if any(first <= line <= last for first, last in _guarded_lines(str(path))):
        return None
    return f"{path}:{line}"


def can_start_workers(what: str) -> bool:
    """Whether ``what`` may start worker processes: False, with an :class:`UnguardedMainWarning`, where
    :func:`unguarded_main_call` finds this call outside the guard (``what`` then runs in this process)."""
    where = unguarded_main_call()
    if where is None:
        return True
    warnings.warn(
        f"{what} runs in this process, without worker processes: {where} calls it at the script's top level, "
        'which each worker would run again. Put that code under `if __name__ == "__main__":` to use workers.',
        UnguardedMainWarning,
        stacklevel=3,
    )
    return False


def spawn_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` processes started by ``spawn``: a worker that dies (as one that fails while it
    starts) breaks the pool, and waiting on its results raises ``BrokenProcessPool`` at once, where a
    ``multiprocessing.Pool`` would start new workers for ever."""
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))

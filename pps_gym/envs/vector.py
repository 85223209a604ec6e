"""Subprocess vector envs for short env steps on few cores: ``make_vec`` and its ``Worker``.

A PPS-Insert-v0 step is about 3 ms of physics. Between two steps, each subprocess of a Gymnasium
``AsyncVectorEnv`` blocks on its pipe while the main process gathers the results, so every step
starts with a wake-up, and the scheduler is free to move the worker to the other core. On the
2-core benchmark machine both cost: a process that sleeps 0.5 ms between steps needs more CPU
time per step than one that does not, and the default workers reach 1.2x-1.5x the throughput of
one process against about 2x for two free-running processes (``make bench`` prints both, and
this module's workers beside them).

``Worker`` runs Gymnasium's own worker loop unchanged, with two differences:

- it waits for the next command by polling the pipe for up to ``spin_wait`` seconds (yielding the
  core on every poll) before it blocks, so a worker that is handed the next action within that
  time was never put to sleep;
- it pins worker ``i`` to the ``i``-th CPU the process may use (Linux only; elsewhere a no-op),
  so each worker keeps its core.

Both pay off only while there are no more workers than cores, which is what the defaults check.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from functools import partial
from multiprocessing.connection import Connection
from typing import Any

import gymnasium as gym
from gymnasium.vector import AsyncVectorEnv

from ..core.checks import check_range

__all__ = ["SPIN_WAIT", "Worker", "make_vec"]

#: Default polling time of a waiting worker before it blocks, s: longer than the main process
#: needs to gather one vector step and send the next actions (well under 1 ms here).
SPIN_WAIT = 0.002
MAX_SPIN_WAIT = 0.1
_yield: Callable[[], None] = getattr(os, "sched_yield", lambda: None)


def available_cpus() -> list[int]:
    """CPUs this process may run on (all of ``os.cpu_count()`` where affinity is not supported)."""
    if hasattr(os, "sched_getaffinity"):
        return sorted(os.sched_getaffinity(0))
    return list(range(os.cpu_count() or 1))


def pin_to_cpu(index: int) -> int | None:
    """Pin the calling process to the ``index``-th available CPU (modulo their number).

    Returns the CPU, or None where the platform has no ``os.sched_setaffinity``.
    """
    if not hasattr(os, "sched_setaffinity"):
        return None
    cpus = available_cpus()
    cpu = cpus[index % len(cpus)]
    os.sched_setaffinity(0, {cpu})
    return cpu


class SpinningConnection:
    """A ``Connection`` whose ``recv`` polls for up to ``spin_wait`` s before it blocks.

    Everything else is the wrapped connection's own.
    """

    def __init__(self, conn: Connection, spin_wait: float) -> None:
        self._conn = conn
        self._spin_wait = spin_wait

    def recv(self) -> Any:
        """Receive the next object; poll first, yielding the CPU between polls."""
        conn = self._conn
        deadline = time.perf_counter() + self._spin_wait
        while not conn.poll() and time.perf_counter() < deadline:
            _yield()
        return conn.recv()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._conn, name)


def _gymnasium_worker() -> Callable[..., None]:
    from gymnasium.vector import async_vector_env

    worker = getattr(async_vector_env, "_async_worker", None)
    if worker is None:  # pragma: no cover - depends on the installed Gymnasium
        raise ImportError("pps_gym.envs.vector.Worker needs gymnasium>=1.0 (async_vector_env._async_worker)")
    return worker


class Worker:
    """``AsyncVectorEnv(worker=...)`` target: Gymnasium's worker loop with spin-then-block waits
    and CPU pinning (see the module docstring). Picklable, so any start method works.

    spin_wait : polling time before blocking, s, in [0, 0.1]; 0 blocks at once as Gymnasium does.
    pin_cpus : pin worker ``i`` to the ``i``-th available CPU.
    """

    def __init__(self, spin_wait: float = SPIN_WAIT, pin_cpus: bool = True) -> None:
        self.spin_wait = check_range("spin_wait", spin_wait, 0.0, MAX_SPIN_WAIT)
        if not isinstance(pin_cpus, bool):
            raise ValueError(f"pin_cpus must be True or False, got {pin_cpus!r}")
        self.pin_cpus = pin_cpus

    def __call__(self, index: int, env_fn: Callable[[], gym.Env], pipe: Connection, *args: Any) -> None:
        if self.pin_cpus:
            pin_to_cpu(index)
        conn = SpinningConnection(pipe, self.spin_wait) if self.spin_wait > 0 else pipe
        _gymnasium_worker()(index, env_fn, conn, *args)

    @classmethod
    def for_envs(cls, num_envs: int, spin_wait: float | None = None, pin_cpus: bool | None = None) -> Worker:
        """The worker for ``num_envs`` subprocesses: unset options default to ``SPIN_WAIT`` and True
        when ``num_envs`` is at most the number of available CPUs, else to 0 and False (a spinning or
        pinned worker would then take a core from a stepping one)."""
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        fits = num_envs <= len(available_cpus())
        return cls(
            spin_wait=(SPIN_WAIT if fits else 0.0) if spin_wait is None else spin_wait,
            pin_cpus=fits if pin_cpus is None else pin_cpus,
        )

    def __repr__(self) -> str:
        return f"Worker(spin_wait={self.spin_wait:g}, pin_cpus={self.pin_cpus})"


def make_vec(
    env_id: str,
    num_envs: int = 2,
    *,
    spin_wait: float | None = None,
    pin_cpus: bool | None = None,
    vector_kwargs: dict[str, Any] | None = None,
    **env_kwargs: Any,
) -> AsyncVectorEnv:
    """An ``AsyncVectorEnv`` of ``num_envs`` subprocesses running ``gym.make(env_id, **env_kwargs)``
    with ``Worker.for_envs(num_envs, spin_wait, pin_cpus)`` (spin_wait in s).

    ``vector_kwargs`` go to ``AsyncVectorEnv`` (e.g. ``context``, ``shared_memory``). The same
    worker through Gymnasium's own factory::

        gym.make_vec(env_id, num_envs, vectorization_mode="async", vector_kwargs={"worker": Worker()})
    """
    worker = Worker.for_envs(num_envs, spin_wait, pin_cpus)
    kwargs = dict(vector_kwargs or {})
    if "worker" in kwargs:
        raise ValueError("vector_kwargs must not set 'worker': make_vec supplies its own (use spin_wait, pin_cpus)")
    env_fn = partial(gym.make, env_id, **env_kwargs)
    return AsyncVectorEnv([env_fn] * num_envs, worker=worker, **kwargs)

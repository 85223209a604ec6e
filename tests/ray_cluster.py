"""A Ray cluster of a test's own on loopback, told from every other Ray instance on the machine by its GCS port.

``ray stop`` ends every Ray process on the machine (a user's sweep, another checkout's test run); a test
stops only the processes of its own cluster, and so needs no machine without Ray to run on.
"""

from __future__ import annotations

import os
import re
import signal
import socket
from pathlib import Path


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _read(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError:
        return b""


def _children() -> dict[int, list[int]]:
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        fields = _read(stat).rsplit(b")", 1)[-1].split()
        if len(fields) > 2:
            children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    return children


def descendants(pid: int) -> list[int]:
    """``pid`` and every process under it, parents before children."""
    children, out, todo = _children(), [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo += children.get(p, [])
    return out


def cmdline(pid: int) -> bytes:
    return _read(Path(f"/proc/{pid}/cmdline"))


def cluster_processes(port: int) -> list[int]:
    """The processes of the cluster whose GCS listens on ``port``: the GCS server, and every process started
    with its address ``--gcs-address=IP:port`` (raylets, agents, workers)."""
    mark = re.compile(rf"(--gcs_server_port=|=[0-9.]+:){port}(?!\d)".encode())  # Ray gives the GCS the host's IP
    return [int(p.parent.name) for p in Path("/proc").glob("[0-9]*/cmdline") if mark.search(_read(p))]


def raylets(port: int) -> set[int]:
    """The raylets (one per node) of the cluster on ``port``."""
    return {pid for pid in cluster_processes(port) if b"raylet" in cmdline(pid).split(b"\0")[0]}


def kill(pids: list[int]) -> None:
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def stop_cluster(port: int) -> None:
    """``ray stop --force`` for this cluster alone: its processes and theirs."""
    kill([pid for top in cluster_processes(port) for pid in reversed(descendants(top))])

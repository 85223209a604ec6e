"""What the Ray Tune drivers share (``pps-sweep``, ``pps-design``): Ray on this machine or a cluster, a Tuner
made new or restored from its state, and their common command-line arguments. Ray is imported on use."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from pps_gym.extras import require

__all__ = ["add_tune_arguments", "new_or_restored", "ray_session", "run_config"]


@contextmanager
def ray_session(address: str | None) -> Iterator[None]:
    """Ray embedded on this machine, or connected to the cluster at ``address`` (default ``RAY_ADDRESS``).

    Embedded means a Ray instance of this run's own (``ray.init(address="local")``), even where a cluster
    started with ``ray start`` runs on this machine: Ray's own default would join that cluster unasked."""
    ray = require("ray", "a Ray Tune run")

    ray.init(address=address or os.environ.get("RAY_ADDRESS") or "local", include_dashboard=False,
             log_to_driver=False, ignore_reinit_error=True)  # fmt: skip
    try:
        yield
    finally:
        ray.shutdown()


def run_config(state: Path, max_failures: int) -> Any:
    """Tune's run config for the state folder ``state``: a failed trial is retried ``max_failures`` times."""
    from ray import tune

    return tune.RunConfig(
        name=state.name,
        storage_path=str(state.parent),
        failure_config=tune.FailureConfig(max_failures=max_failures),
        verbose=1,
    )


def new_or_restored(state: Path, trainable: Any, resume: bool, what: str, make: Callable[[], Any]) -> Any:
    """The Tuner whose state is ``state``: restored with its unfinished and errored trials (``resume``), or
    ``make()``'s new one; a new one where a state exists, or a resume without one, is a ``ValueError``
    naming the flag (``what`` names the run: "sweep", "study")."""
    from ray import tune

    if resume:
        if not tune.Tuner.can_restore(str(state)):
            raise ValueError(f"nothing to resume in {state}: run the {what} without --resume first")
        return tune.Tuner.restore(str(state), trainable=trainable, resume_unfinished=True, resume_errored=True)
    if state.exists():
        raise ValueError(f"{state} holds a {what} already: continue it with --resume, or choose another --out")
    return make()


def add_tune_arguments(parser: argparse.ArgumentParser, what: str, folder: str) -> None:
    """``--out`` (the ``folder``'s description), ``--address`` and ``--resume``."""
    parser.add_argument("--out", type=Path, required=True, help=f"{what} folder ({folder})")
    parser.add_argument("--address", help="Ray cluster address (default: RAY_ADDRESS, else embedded Ray)")
    parser.add_argument("--resume", action="store_true", help=f"continue an interrupted {what} in --out")

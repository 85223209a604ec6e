"""The console scripts, each a module's ``main``: a package that the command needs and that an extra of
``pps_gym`` installs, when it is missing, is a one-line error naming the extra (exit status 2)."""

from __future__ import annotations

import sys

from pps_gym.extras import MissingExtraError, missing_package, require

__all__ = ["collect", "design", "evaluate", "robust", "sweep", "train"]


def _run(module: str, prog: str) -> int:
    try:
        return int(require(module, "this command").main() or 0)
    except MissingExtraError as exc:  # what needs the package, said where it was imported
        print(f"{prog}: {exc}", file=sys.stderr)
    except ModuleNotFoundError as exc:  # an optional package imported without require
        message = missing_package(exc, prog)
        if message is None:
            raise
        print(f"{prog}: {message}", file=sys.stderr)
    return 2


def train() -> int:
    """``pps-train``."""
    return _run("pps_agents.ppo.train", "pps-train")


def evaluate() -> int:
    """``pps-eval``."""
    return _run("pps_agents.evaluation.cli", "pps-eval")


def sweep() -> int:
    """``pps-sweep``."""
    return _run("pps_agents.sweep.driver", "pps-sweep")


def robust() -> int:
    """``pps-robust``."""
    return _run("pps_agents.evaluation.robustness", "pps-robust")


def collect() -> int:
    """``pps-collect``."""
    return _run("pps_agents.collect", "pps-collect")


def design() -> int:
    """``pps-design``."""
    return _run("pps_agents.design.driver", "pps-design")

"""The console scripts, each a module's ``main``: a package that the command needs and that an extra of
``pps_gym`` installs, when it is missing, is a one-line error naming the extra (exit status 2)."""

from __future__ import annotations

import sys
from collections.abc import Callable

from pps_gym.extras import MissingExtraError, missing_package, require

__all__ = ["COMMANDS", "collect", "design", "evaluate", "robust", "sweep", "train"]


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


#: console script -> the module whose ``main`` it runs (``[project.scripts]`` points at the functions below)
COMMANDS = {
    "pps-train": "pps_agents.ppo.cli",
    "pps-eval": "pps_agents.evaluation.cli",
    "pps-sweep": "pps_agents.sweep.driver",
    "pps-robust": "pps_agents.evaluation.robustness",
    "pps-collect": "pps_agents.collect",
    "pps-design": "pps_agents.design.driver",
}


def _entry(prog: str) -> Callable[[], int]:
    def main() -> int:
        return _run(COMMANDS[prog], prog)

    main.__doc__ = f"``{prog}``."
    return main


train, evaluate, sweep, robust, collect, design = (_entry(prog) for prog in COMMANDS)

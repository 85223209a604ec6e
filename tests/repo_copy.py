"""A copy of the repository's files (tracked, and untracked but not ignored) for runs that must not touch the
working tree: the docs' code blocks, the planted errors."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def copy_repository(target: Path) -> Path:
    """The repository's files copied under ``target`` (links as links); returns ``target``."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=REPO, capture_output=True,
                            text=True, check=True).stdout.split()  # fmt: skip
    for name in listed:
        source, copy = REPO / name, target / name
        if source.is_file() or source.is_symlink():
            copy.parent.mkdir(parents=True, exist_ok=True)
            if source.is_symlink():
                copy.symlink_to(os.readlink(source))
            else:
                shutil.copy2(source, copy)
    return target

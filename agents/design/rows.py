"""A study folder's rows: the one module that knows where a design's row is kept."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .study import DesignPoint

__all__ = ["DESIGNS", "design_file", "read_episodes", "read_rows"]

#: DIR/designs/<part>/<design>.json: {"row": ..., "episodes": ...}
DESIGNS = "designs"


def design_file(out: Path, part: str, point: DesignPoint) -> Path:
    """Where a design's row is kept."""
    return out / DESIGNS / part / f"{point.key}.json"


def read_rows(out: Path) -> list[dict[str, Any]]:
    """Every design row kept in ``out``, in a stable order."""
    return [json.loads(p.read_text())["row"] for p in sorted((out / DESIGNS).glob("*/*.json"))]


def read_episodes(out: Path, part: str) -> dict[str, dict[str, list[float]]]:
    """Per design of ``part`` (by its key): its per-episode values of each result."""
    return {p.stem: json.loads(p.read_text())["episodes"] for p in sorted((out / DESIGNS / part).glob("*.json"))}

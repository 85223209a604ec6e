"""The training config-key reference, generated at every build from ``TrainConfig``'s fields, the schema's
types and ranges, and ``KEY_DOCS`` (so that the page cannot drift from the validation)."""

from __future__ import annotations

from dataclasses import MISSING, fields
from pathlib import Path

from pps_agents.ppo import config


def _allowed(name: str) -> str:
    spec = config._SCHEMA.get(name)
    if spec is None:
        return "optional (null or absent: off)"
    kind = spec[0]
    if kind is int:
        return f"integer in [{spec[1]:,}, {spec[2]:,}]"
    if kind is str:
        return "one of " + ", ".join(f"`{v}`" for v in spec[1])
    return "mapping"


def page() -> str:
    """The Markdown page of the config keys."""
    rows = []
    for f in fields(config.TrainConfig):
        if f.name == "env_id":
            continue
        required = "required" if f.default is MISSING else "optional"
        rows.append(f"| `{f.name}` | {required} | {_allowed(f.name)} | {config.KEY_DOCS[f.name]} |")
    rows.append(f"| `{config.STAGES_KEY}` | optional | list of stages | {config.STAGES_DOC} |")
    return "\n".join(
        [
            "# Config keys",
            "",
            "A training config is a YAML file whose one top-level key is the env id it trains (rl-zoo3's layout),",
            "beside an optional `base: <file>` that it changes. Every key is checked when the file is loaded; an",
            "error names the file, the stage, the key and the allowed values. `pps-train --set key.sub=value`",
            "overrides any key.",
            "",
            "| key | | allowed | meaning |",
            "|---|---|---|---|",
            *rows,
            "",
        ]
    )


def write_page(folder: Path) -> Path:
    """Write ``config-keys.md`` into ``folder`` (only when it changed, so that Sphinx does not rebuild it)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "config-keys.md"
    text = page()
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path

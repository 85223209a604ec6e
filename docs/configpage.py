"""The training config-key reference, generated at every build from the fields of ``TrainConfig`` and its
sections (type, range, doc: :mod:`pps_agents.schema`) and from the signatures the mapping sections are checked
against, so that the page cannot drift from the validation."""

from __future__ import annotations

from dataclasses import MISSING, fields
from pathlib import Path

from pps_agents.ppo import config, recipe
from pps_agents.ppo.sb3_sections import passed_to
from pps_agents.schema import allowed, field_doc, keyword_parameters, section_type

#: what each mapping section is passed to (the pinned workers' vec env for vec_env_kwargs)
_PASSED_TO = passed_to("MlpPolicy", "pinned")


def _takes(name: str) -> str:
    target, set_elsewhere = _PASSED_TO[name]
    names = sorted(set(keyword_parameters(target)) - set(set_elsewhere))
    return f"; its keys: any argument of `{target.__name__}` ({', '.join(f'`{n}`' for n in names)})"


def _rows(cls: type, prefix: str = "") -> list[str]:
    rows = []
    for f in fields(cls):
        if f.name == "env_id":
            continue
        required = "required" if f.default is MISSING else "optional"
        doc = field_doc(cls, f.name) + (_takes(f.name) if f.name in _PASSED_TO and not prefix else "")
        rows.append(f"| `{prefix}{f.name}` | {required} | {allowed(cls, f.name)} | {doc} |")
        section = section_type(cls, f.name)
        if section is not None:
            rows += _rows(section, f"{prefix}{f.name}.")
    return rows


def page() -> str:
    """The Markdown page of the config keys."""
    return "\n".join(
        [
            "# Config keys",
            "",
            "A training config is a YAML file whose one top-level key is the env id it trains (rl-zoo3's layout),",
            "beside an optional `base: <file>` that it changes. Every key is checked when the file is loaded; an",
            "error names the file, the stage, the key and the allowed values. `pps-train --set key.sub=value`",
            "overrides any key. The sections passed to stable-baselines3 take every argument of what they are",
            "passed to, checked against its signature (a class by its name: `activation_fn: ReLU`).",
            "",
            "| key | | allowed | meaning |",
            "|---|---|---|---|",
            *_rows(config.TrainConfig),
            f"| `{config.STAGES_KEY}` | optional | list of stages | {recipe.STAGES_DOC} |",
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

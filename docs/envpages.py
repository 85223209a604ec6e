"""One docs page per registered environment, generated from its env class's docstring, its task's
observation layout and its info keys (as Gymnasium generates its environment pages)."""

from __future__ import annotations

import re
from pathlib import Path

import gymnasium as gym

import pps_gym
from pps_gym.envs import env_class

SECTION = re.compile(r"^(?P<title>[A-Z][A-Za-z ]+)\n-{3,}\n", re.MULTILINE)
ROLE = re.compile(r":(?:class|func|meth|data|attr|mod):`~?([\w.]+)`")


def _markdown(docstring: str) -> str:
    """A Gymnasium-style docstring (summary, then sections underlined with dashes) as Markdown."""
    lines = docstring.expandtabs().splitlines()
    indent = min((len(x) - len(x.lstrip()) for x in lines[1:] if x.strip()), default=0)
    text = "\n".join([lines[0].strip(), *(x[indent:] for x in lines[1:])]).strip() + "\n"
    text = SECTION.sub(lambda m: f"## {m.group('title')}\n\n", text)
    return ROLE.sub(lambda m: f"``{m.group(1).rpartition('.')[2]}``", text)


def page(env_id: str) -> str:
    """The Markdown page of the registered env ``env_id``."""
    cls = env_class(env_id)
    spec = gym.spec(env_id)
    layout = cls.task_class.layout()
    summary, _, body = _markdown(cls.__doc__ or "").partition("\n")
    rows = [
        f"| `{e.name}` | {e.slice.start}-{e.slice.stop - 1} | {e.size} | {e.low:g} | {e.high:g} | {e.unit} |"
        for e in layout.values()
    ]
    infos = [f"| `{key}` | {meaning} |" for key, meaning in cls.task_class.info_keys.items()]
    return "\n".join(
        [
            f"# {env_id}",
            "",
            summary,
            "",
            "| | |",
            "|---|---|",
            f"| env class | `{cls.__module__}.{cls.__name__}` |",
            f"| task | `{cls.task_class.__module__}.{cls.task_class.__name__}` |",
            f"| observation | `Box(float32, ({layout.size},))` |",
            "| action | `Box(-1, 1, (4,), float32)` |",
            f"| time limit | {spec.max_episode_steps} steps of 40 ms |",
            f'| make | `gymnasium.make("{env_id}")` after `import pps_gym` |',
            "",
            body.strip(),
            "",
            "## Observation layout",
            "",
            "The observation is the concatenation of these entries, in this order, each clipped to its bounds.",
            "",
            "| entry | indices | size | low | high | unit |",
            "|---|---|---|---|---|---|",
            *rows,
            "",
            "## Info keys",
            "",
            "Every step's info and the reset info hold these keys (the reset info adds `scenario`).",
            "",
            "| key | meaning |",
            "|---|---|",
            *infos,
            "",
        ]
    )


def write_pages(folder: Path) -> list[Path]:
    """Write the page of every shipped env and the index of the environments into ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for env_id in pps_gym.ENVIRONMENTS:
        path = folder / f"{env_id}.md"
        text = page(env_id)
        if not path.exists() or path.read_text() != text:  # leave unchanged pages alone: Sphinx rebuilds less
            path.write_text(text)
        written.append(path)
    return written

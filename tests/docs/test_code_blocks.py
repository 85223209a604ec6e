"""Every fenced ``python`` and ``bash`` block of the README and the docs pages runs as written.

Each page's blocks run in order (a later block may use what an earlier one made) in a sandbox: a copy of the
repository's files with a ``.venv`` whose commands are this venv's, so that a block that writes into the
repository (``make ship``, a run folder) changes only the copy. A python block runs as a script file, as a
user who saves it runs it. A block that runs for minutes is marked, just before it, with a comment that
gives it a short budget through the same command::

    <!-- docs-test
    append: {pps-eval: --episodes 2}        # arguments added to every call of that command (argparse: the last wins)
                                            # ($TRAINING, $EVALUATION, ... name the BUDGETS below)
    replace: {configs/sweeps/seeds.yaml: configs/sweeps/tiny.yaml}   # text replaced in the block first
    skip-lines: {make test: the test command itself}   # lines not run, each with the reason
    env: {VAR: value}                       # environment variables of the block
    setup: "commands"                       # run first, for what another page made
    teardown: "commands"                    # run after the block, whether it passed or not
    run-by: tests/x.py::test_y              # a test of its own runs the block (a cluster, with its checks)
    lines-run-by: {pps-sweep configs/sweeps/tiny.yaml: docs/sweeps.md}   # lines that another page's blocks
                                            # run as written, or a test of its own (path::name), run once there
    -->

The budgets of a page's markers apply to all of its blocks (a wrapped command is wrapped for the page).

A command is a console script of the venv (``pps-eval``, as ``.venv/bin/pps-eval`` or on the PATH, and so
through a make target too) or ``python -m MODULE``.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import time
from pathlib import Path

import pytest
import yaml

from tests.repo_copy import copy_repository

REPO = Path(__file__).resolve().parents[2]
VENV = REPO / ".venv"
PAGES = ["README.md", *sorted(str(p.relative_to(REPO)) for p in (REPO / "docs").glob("**/*.md"))]
BLOCK = re.compile(r"(?:<!-- docs-test(?P<marker>.*?)-->\n)?```(?P<lang>python|bash)\n(?P<code>.*?)```", re.DOTALL)
#: the short budgets the markers name (``$TRAINING`` ...), written once here
BUDGETS = {
    "$TRAINING": "--max-timesteps 128 --n-envs 1 --vec-env dummy --set hyperparameters.n_steps=64 "
    "--set hyperparameters.batch_size=64 --set eval_freq=128 --set eval_episodes=1 --no-progress",
    "$DEMONSTRATIONS": "--set pretrain.episodes=2 --set pretrain.epochs=1",
    "$EVALUATION": "--episodes 2 --workers 1 --no-progress",
}
MARKER_KEYS = {"append", "replace", "skip-lines", "env", "setup", "teardown", "run-by", "lines-run-by"}
#: the only lines no test runs, and why: every other line of every block runs
SKIPPED = {"make test": "the test command itself, which runs this test"}
TIMEOUT = 900  # s per block: a block with a budget takes well under a minute


def blocks(page: str) -> list[tuple[str, str, dict]]:
    """The page's fenced python and bash blocks, in order: (language, code, marker)."""
    out = []
    for m in BLOCK.finditer((REPO / page).read_text()):
        text = m["marker"] or ""
        for name, budget in BUDGETS.items():
            text = text.replace(name, budget)
        marker = yaml.safe_load(text) if text else {}
        assert isinstance(marker, dict) and set(marker) <= MARKER_KEYS, f"{page}: bad docs-test marker {m['marker']!r}"
        out.append((m["lang"], m["code"], marker))
    return out


PAGES_WITH_BLOCKS = [page for page in PAGES if (REPO / page).exists() and blocks(page)]


def _sandbox(root: Path, append: dict[str, str]) -> Path:
    """A copy of the repository's files under ``root`` with a ``.venv`` of this venv's commands, those of
    ``append`` wrapped to add their budget."""
    copy_repository(root)
    bin_dir = root / ".venv" / "bin"
    bin_dir.mkdir(parents=True)
    for entry in ("lib", "pyvenv.cfg"):
        (root / ".venv" / entry).symlink_to(VENV / entry)
    modules = {k.split()[-1]: v for k, v in append.items() if k.startswith("python -m ")}
    for command in (VENV / "bin").iterdir():
        extra = append.get(command.name)
        if command.name in ("python", "python3") and modules:
            cases = "".join(f'  "-m {m}") exec {command} "$@" {v} ;;\n' for m, v in modules.items())
            _script(bin_dir / command.name, f'case "$1 $2" in\n{cases}esac\nexec {command} "$@"\n')
        elif extra:
            _script(bin_dir / command.name, f'exec {command} "$@" {extra}\n')
        else:
            (bin_dir / command.name).symlink_to(command)
    (root / ".venv" / ".installed").touch()  # newer than pyproject.toml: make's set-up is done
    return root


def _script(path: Path, body: str) -> None:
    path.write_text("#!/usr/bin/env bash\n" + body)
    path.chmod(0o755)


def _run(code: str, lang: str, cwd: Path, env: dict[str, str], index: int) -> None:
    if lang == "python":
        script = cwd / f"docs_block_{index}.py"
        script.write_text(code)
        argv = [str(cwd / ".venv" / "bin" / "python"), script.name]
    else:
        argv = ["bash", "-e", "-o", "pipefail", "-c", code]
    started = time.perf_counter()
    done = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    print(f"{cwd.parent.name} block {index}: {time.perf_counter() - started:.1f} s")  # shown by pytest -s
    assert done.returncode == 0, f"block {index}:\n{code}\n{done.stdout[-2000:]}\n{done.stderr[-4000:]}"


def _lines_run(code: str, skip: dict[str, str], run_by: dict[str, str]) -> str:
    """``code`` without the lines that start with a key of ``skip`` (each a known skip) or of ``run_by``
    (each run where its value says: :func:`_run_there`)."""
    assert set(skip) <= set(SKIPPED), f"lines skipped without a reason the test knows: {set(skip) - set(SKIPPED)}"
    for line, where in run_by.items():
        assert any(k.startswith(line) for k in code.splitlines()), f"no line {line!r} in the block"
        _run_there(line, where)
    kept = [line for line in code.splitlines() if not any(line.startswith(k) for k in (*skip, *run_by))]
    return "\n".join(kept) + "\n"


def _run_there(line: str, where: str) -> None:
    """That the command ``line`` runs elsewhere: as written in a block of the page ``where`` (through the venv's
    ``.venv/bin/`` or the PATH alike), which that page's test runs, or in the test ``where`` (path::name)."""
    if "::" in where:
        path, _, name = where.partition("::")
        assert f"def {name}(" in (REPO / path).read_text(), f"no test {where}"
        return
    ran = [
        text.removeprefix(".venv/bin/")
        for _, code, marker in blocks(where)
        if not marker.get("run-by") and not marker.get("replace")
        for text in code.splitlines()
    ]
    assert any(text.startswith(line) for text in ran), f"{where} runs no line {line!r} as written"


@pytest.mark.parametrize("page", PAGES_WITH_BLOCKS)
def test_every_block_of_the_page_runs_as_written(page, tmp_path):
    found = blocks(page)
    append = {k: str(v) for _, _, marker in found for k, v in (marker.get("append") or {}).items()}
    root = _sandbox(tmp_path / "repo", append)
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    env |= {"PATH": f"{root / '.venv' / 'bin'}:{env['PATH']}", "MINARI_DATASETS_PATH": str(tmp_path / "minari")}
    env |= {"MPLBACKEND": "Agg", "HOME": str(tmp_path / "home")}
    for index, (lang, code, marker) in enumerate(found):
        if marker.get("run-by"):
            path, _, name = marker["run-by"].partition("::")
            assert f"def {name}(" in (REPO / path).read_text(), f"{page}: no test {marker['run-by']}"
            continue
        for old, new in (marker.get("replace") or {}).items():
            assert old in code, f"{page} block {index}: the marker replaces {old!r}, which the block lacks"
            code = code.replace(old, str(new))
        code = _lines_run(code, marker.get("skip-lines") or {}, marker.get("lines-run-by") or {})
        block_env = env | {k: str(v) for k, v in (marker.get("env") or {}).items()}
        if marker.get("setup"):
            _run(marker["setup"], "bash", root, block_env, index)
        try:
            _run(code, lang, root, block_env, index)
        finally:
            if marker.get("teardown"):
                subprocess.run(["bash", "-c", marker["teardown"]], cwd=root, env=block_env, capture_output=True)


def test_the_pages_have_blocks_and_markers_that_name_their_commands():
    assert {"README.md", "docs/getting-started.md", "docs/examples/contact-task.md"} <= set(PAGES_WITH_BLOCKS)
    for page in PAGES_WITH_BLOCKS:
        for _, _, marker in blocks(page):
            for command, args in (marker.get("append") or {}).items():
                assert shlex.split(str(args)), f"{page}: an empty budget for {command}"

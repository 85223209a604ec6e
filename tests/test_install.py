"""A plain (non-editable) install with exactly the extras the README names works: build the wheel, install
it into a fresh venv, run the tools there.

The fresh venv gets the wheel alone (``--no-deps``). Its dependencies are exactly those of the extras
installed: a folder of links to the distributions that ``pps_gym[extras]`` requires, followed through their
own requirements in this venv's installed metadata, added through a ``.pth`` line (which adds the folder
without running its ``.pth`` files, so this checkout's editable install stays invisible). A package of
another extra is not there, as after ``pip install ".[sim,train]"``. Every command runs outside the
repository.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import venv
import zipfile
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from tests.repo_copy import copy_repository

REPO = Path(__file__).resolve().parents[1]
#: the extras of the README's library install, ``pip install ".[sim,train]"``
README_EXTRAS = tuple(re.search(r'pip install "\.\[([a-z,]+)\]"', (REPO / "README.md").read_text())[1].split(","))


def requirement_closure(extras: tuple[str, ...]) -> set[str]:
    """The distributions ``pps_gym[extras]`` needs, by their installed metadata (canonical names)."""
    needed: dict[str, set[str]] = {}
    todo: list[tuple[str, set[str]]] = [("pps_gym", set(extras))]
    while todo:
        name, wanted = todo.pop()
        key = canonicalize_name(name)
        if key in needed and wanted <= needed[key]:
            continue
        needed[key] = needed.get(key, set()) | wanted
        try:
            requires = metadata.distribution(name).requires or []
        except metadata.PackageNotFoundError:
            continue  # an optional dependency of a dependency that is not installed here
        for line in requires:
            req = Requirement(line)
            if req.marker is None or any(req.marker.evaluate({"extra": e}) for e in {"", *wanted}):
                todo.append((req.name, set(req.extras)))
    needed.pop("pps-gym")
    return set(needed)


def link_distributions(names: set[str], folder: Path) -> None:
    """Links in ``folder`` to the top-level files and folders of each installed distribution of ``names``."""
    folder.mkdir(parents=True)
    for name in sorted(names):
        try:
            dist = metadata.distribution(name)
        except metadata.PackageNotFoundError:
            continue
        base = Path(str(dist.locate_file("")))
        tops = {Path(str(f)).parts[0] for f in dist.files or [] if not str(f).startswith("..")}
        for top in sorted(tops - {"__pycache__"}):
            if not top.endswith(".pth") and (base / top).exists() and not (folder / top).exists():
                (folder / top).symlink_to(base / top)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel, built from a copy of the repository's files (setuptools writes build/ into the source tree)."""
    source = copy_repository(tmp_path_factory.mktemp("source") / "pps_gym")
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(source)],
        check=True,
        capture_output=True,
    )
    (path,) = out.glob("pps_gym-*.whl")
    return path


def _installed(wheel: Path, extras: tuple[str, ...], tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh venv with the wheel installed and exactly the dependencies of ``extras``; its bin folder."""
    root = tmp_path_factory.mktemp("venv")
    dependencies = tmp_path_factory.mktemp("dependencies") / "site"
    link_distributions(requirement_closure(extras), dependencies)
    venv.create(root, with_pip=True)
    python = root / "bin" / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    Path(site, "dependencies.pth").write_text(f"{dependencies}\n")
    subprocess.run(
        [str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True, capture_output=True
    )
    return root / "bin"


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """The README's library install: the wheel with its extras (``sim`` and ``train``) and no others."""
    return _installed(wheel, README_EXTRAS, tmp_path_factory)


@pytest.fixture(scope="module")
def installed_sim(wheel, tmp_path_factory) -> Path:
    """The wheel with the ``sim`` extra alone: the envs and the scripted policies, no training."""
    return _installed(wheel, ("sim",), tmp_path_factory)


def _run(bin_dir: Path, args: list[str], cwd: Path, returncode: int = 0) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    done = subprocess.run(
        [str(bin_dir / args[0]), *args[1:]], cwd=cwd, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == returncode, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout + done.stderr if returncode else done.stdout


def test_the_readme_names_the_sim_and_train_extras_and_their_install_holds_no_other():
    assert README_EXTRAS == ("sim", "train")
    names = requirement_closure(README_EXTRAS)
    assert {"pybullet", "gymnasium", "stable-baselines3", "torch"} <= names
    assert not names & {"minari", "ray", "optuna", "rl-zoo3", "sphinx", "pytest", "panda-gym"}


def test_wheel_holds_the_packages_configs_and_policy_and_no_generic_names(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"pps_gym", "pps_agents"}
    for path in (
        "pps_agents/configs/ppo_insert.yaml",
        "pps_agents/configs/ppo_insert_recipe.yaml",
        "pps_agents/configs/task_insert.yaml",
        "pps_agents/configs/rl_zoo3/ppo.yml",
        "pps_agents/configs/sweeps/seeds.yaml",
        "pps_agents/pretrained/model.zip",
        "pps_agents/pretrained/vecnormalize.pkl",
    ):
        assert path in names, path
    assert not [n for n in names if "experiments" in n or "robust_patient" in n]  # studies are not installed


def test_installed_package_makes_envs_and_finds_its_data_outside_the_repo(installed, tmp_path):
    script = (
        "import importlib.util, gymnasium as gym, pps_gym, pps_agents\n"
        "from pps_agents.ppo.config import DEFAULT_CONFIG\n"
        "from pps_agents.runs import PRETRAINED\n"
        f"assert not pps_gym.__file__.startswith({str(REPO)!r}), pps_gym.__file__\n"
        "assert 'site-packages' in pps_agents.__file__ and DEFAULT_CONFIG.exists() and PRETRAINED.is_dir()\n"
        "assert importlib.util.find_spec('agents') is None\n"
        "env = gym.make('PPS-Insert-v0'); env.reset(seed=0); env.step(env.action_space.sample()); env.close()\n"
        "print('ok')\n"
    )
    assert _run(installed, ["python", "-c", script], tmp_path).strip().endswith("ok")


def test_installed_console_scripts_run(installed, tmp_path):
    # the README's extras: no Minari (the data extra) is there, and pps-eval and pps-train do not need it
    assert "minari" in _run(installed, ["python", "-c", "import minari"], tmp_path, returncode=1)
    out = _run(installed, ["pps-eval", "pretrained", "--episodes", "2", "--workers", "2", "--no-progress"], tmp_path)
    assert "pretrained" in out and (tmp_path / "out" / "eval" / "summary.md").exists()
    tiny = ["--n-timesteps", "300", "--n-envs", "2", "--set", "hyperparameters.n_steps=64"]
    tiny += ["--set", "hyperparameters.batch_size=64", "--set", "pretrain.episodes=2", "--set", "pretrain.epochs=1"]
    config = _run(
        installed, ["python", "-c", "from pps_agents.ppo.config import DEFAULT_CONFIG; print(DEFAULT_CONFIG)"], tmp_path
    )
    _run(installed, ["pps-train", "--config", config.strip(), "--run-dir", "run", "--no-progress", *tiny], tmp_path)
    assert (tmp_path / "run" / "model.zip").exists() and (tmp_path / "run" / "config.yaml").exists()
    _run(installed, ["pps-maps", "--out", "maps", "--n-workspace", "3"], tmp_path)
    assert (tmp_path / "maps" / "reproduction.md").exists()
    out = _run(installed, ["pps-collect", "stiff", "--env-id", "PPS-Insert-v0", "--episodes", "1", "--seed", "0",
                           "--dataset", "x/y-v0"], tmp_path, returncode=2)  # fmt: skip
    assert 'pps-collect: recording a dataset needs minari, which is not installed: pip install "pps_gym[data]"' in out


def test_the_sim_extra_alone_makes_envs_and_runs_the_scripted_policies(installed_sim, tmp_path):
    script = "import gymnasium as gym, pps_gym\nenv = gym.make('PPS-Flush-v0'); env.reset(seed=0)\n"
    script += "print(env.step(env.action_space.sample())[1])"
    _run(installed_sim, ["python", "-c", script], tmp_path)
    out = _run(installed_sim, ["pps-eval", "stiff", "switch", "--episodes", "2", "--no-progress"], tmp_path)
    assert "| stiff | 2 |" in out and "| switch | 2 |" in out
    out = _run(installed_sim, ["pps-eval", "pretrained", "--episodes", "1", "--no-progress"], tmp_path, returncode=2)
    assert "the trained policy 'pretrained' needs torch, which is not installed: pip install \"pps_gym[train]\"" in out
    out = _run(installed_sim, ["pps-train", "--help"], tmp_path, returncode=2)
    # the first of the train extra's packages it imports is named
    assert re.search(
        r"pps-train: this command needs (torch|stable_baselines3), which is not installed: "
        r'pip install "pps_gym\[train\]"',
        out,
    )

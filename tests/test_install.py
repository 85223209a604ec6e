"""A plain (non-editable) install works: build the wheel, install it into a fresh venv, run the tools there.

The fresh venv gets the wheel alone (``--no-deps``); its dependencies come from this venv's site-packages
through a ``.pth`` line, which adds the folder without running its ``.pth`` files, so this checkout's
editable install stays invisible. Every command runs outside the repository.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel, built from a copy of the tracked files (setuptools writes build/ into the source tree)."""
    source = tmp_path_factory.mktemp("source") / "pps_gym"
    tracked = subprocess.run(["git", "ls-files"], cwd=REPO, check=True, capture_output=True, text=True).stdout
    for name in tracked.split():
        target = source / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if (REPO / name).is_symlink():
            target.symlink_to(os.readlink(REPO / name))
        else:
            shutil.copy2(REPO / name, target)
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(source)],
        check=True,
        capture_output=True,
    )
    (path,) = out.glob("pps_gym-*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """A fresh venv with the wheel installed; returns its bin folder."""
    root = tmp_path_factory.mktemp("venv")
    venv.create(root, with_pip=True)
    python = root / "bin" / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    Path(site, "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run(
        [str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True, capture_output=True
    )
    return root / "bin"


def _run(bin_dir: Path, args: list[str], cwd: Path) -> str:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    done = subprocess.run(
        [str(bin_dir / args[0]), *args[1:]], cwd=cwd, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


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
    out = _run(installed, ["pps-eval", "pretrained", "--episodes", "1", "--workers", "1", "--no-progress"], tmp_path)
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

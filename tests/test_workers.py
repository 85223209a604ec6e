"""A script without the ``if __name__ == "__main__":`` guard: every library call that starts worker processes
finishes (in the script's own process, with a warning that says what to add) instead of hanging, and a
worker that dies while starting fails the call at once."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

from pps_gym.workers import UnguardedMainWarning, _guarded_lines, can_start_workers

TIMEOUT = 180  # s: the unguarded scripts below finish in a few seconds each; a hang is caught well before CI's


def _run_script(tmp_path: Path, body: str, name: str = "script.py") -> subprocess.CompletedProcess[str]:
    script = tmp_path / name
    script.write_text(textwrap.dedent(body))
    env = {**os.environ, "MINARI_DATASETS_PATH": str(tmp_path / "datasets")}
    return subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=TIMEOUT
    )


def test_an_unguarded_evaluation_with_workers_finishes_in_the_scripts_process(tmp_path):
    # the getting-started snippet as a user saves it: no guard, the default two workers
    done = _run_script(
        tmp_path,
        """
        import pps_agents

        rows = pps_agents.evaluate("PPS-Insert-v0", ["stiff"], episodes=2, workers=2)
        print("episodes", len(rows), sorted({r["policy"] for r in rows}))
        """,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert "episodes 2 ['stiff']" in done.stdout
    assert "UnguardedMainWarning" in done.stderr and 'if __name__ == "__main__":' in done.stderr
    assert "script.py:4" in done.stderr  # the line that calls it
    assert "bootstrapping phase" not in done.stderr


def test_a_guarded_evaluation_uses_its_workers_and_warns_nothing(tmp_path):
    done = _run_script(
        tmp_path,
        """
        import pps_agents

        def main():
            rows = pps_agents.evaluate("PPS-Insert-v0", ["stiff"], episodes=2, workers=2)
            print("episodes", len(rows))

        if __name__ == "__main__":
            main()
        """,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert "episodes 2" in done.stdout and "UnguardedMainWarning" not in done.stderr


def test_unguarded_training_and_its_warm_start_run_in_the_scripts_process(tmp_path):
    done = _run_script(
        tmp_path,
        """
        from pathlib import Path
        import pps_agents
        from pps_agents.ppo.config import DEFAULT_CONFIG, apply_overrides

        tiny = ["n_timesteps=128", "n_envs=2", "vec_env=subproc", "hyperparameters.n_steps=64",
                "hyperparameters.batch_size=64", "pretrain.episodes=2", "pretrain.epochs=1"]
        cfg = apply_overrides(pps_agents.load_train_config(DEFAULT_CONFIG), tiny)
        print("saved", pps_agents.train(cfg, Path("run"), 0, progress_bar=False).name)
        """,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert "saved" in done.stdout and (tmp_path / "run" / "model.zip").exists()
    assert "training's vector env runs in this process" in done.stderr
    assert "the warm start runs in this process" in done.stderr


def test_an_unguarded_collection_with_workers_finishes(tmp_path):
    done = _run_script(
        tmp_path,
        """
        from pps_agents.collect import collect

        dataset = collect("stiff", "PPS-Insert-v0", episodes=2, seed=0, dataset="test/unguarded-v0", workers=2)
        print("episodes", dataset.total_episodes)
        """,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert "episodes 2" in done.stdout and "collect runs in this process" in done.stderr


def test_a_worker_that_dies_while_starting_fails_the_call_at_once(tmp_path):
    # without the check, each spawned worker raises while it imports the script: the pool breaks at once
    done = _run_script(
        tmp_path,
        """
        import pps_gym.workers
        pps_gym.workers.unguarded_main_call = lambda: None  # the check switched off
        import pps_agents

        pps_agents.evaluate("PPS-Insert-v0", ["stiff"], episodes=2, workers=2)
        """,
    )
    assert done.returncode != 0 and "BrokenProcessPool" in done.stderr


def test_the_guard_is_found_either_way_round_and_nested(tmp_path):
    script = tmp_path / "s.py"
    script.write_text(
        "x = 1\n"
        "if __name__ == '__main__':\n"
        "    y = 2\n"
        "try:\n"
        "    if '__main__' == __name__:\n"
        "        z = 3\n"
        "except ImportError:\n"
        "    pass\n"
        "if __name__ != '__main__':\n"
        "    w = 4\n"
    )
    assert _guarded_lines(str(script)) == ((2, 3), (5, 6))


def test_a_call_from_a_test_or_a_function_may_start_workers():
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnguardedMainWarning)
        assert can_start_workers("this test")


def test_python_dash_c_imports_no_script_and_keeps_its_workers(tmp_path):
    code = "import pps_agents; print(pps_agents.evaluate('PPS-Insert-v0', ['stiff'], 1, workers=2)[0]['policy'])"
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip().endswith("stiff") and "UnguardedMainWarning" not in done.stderr


def test_a_pinned_vector_env_built_at_the_top_level_fails_at_once_saying_what_to_add(tmp_path):
    done = _run_script(
        tmp_path,
        """
        import gymnasium as gym
        import pps_gym
        from pps_agents.ppo.vec_env import PinnedSubprocVecEnv

        PinnedSubprocVecEnv([lambda: gym.make("PPS-Insert-v0")] * 2)
        """,
    )
    assert done.returncode != 0
    assert 'script.py:6 builds it at the script\'s top level: put that code under `if __name__ == "__main__":`' in (
        done.stderr
    )

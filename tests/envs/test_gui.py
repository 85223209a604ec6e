"""Human mode for real, on a virtual X display (Xvfb, installed by the set-up), and headless safety.

Each case runs in a subprocess: PyBullet's GUI is process-global, and without a display its C code
would end the test process.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Xvfb is an X11 server")


@dataclass(frozen=True)
class Display:
    """A running Xvfb: its DISPLAY name, process and log."""

    name: str
    server: subprocess.Popen
    log: Path

    def state(self) -> str:
        """Whether the server still runs, and the end of its log (for failure messages)."""
        code = self.server.poll()
        alive = "Xvfb runs" if code is None else f"Xvfb exited with {code}"
        return f"{alive}; its log ends: {self.log.read_text()[-2000:]}"


@pytest.fixture
def display(tmp_path):
    """A fresh Xvfb server for each test; yields it as a ``Display``.

    ``-noreset``: the server does not regenerate when its last client leaves. Its log is kept, and a
    test that cannot reach it is told whether it died and what it said.
    """
    if shutil.which("Xvfb") is None:
        pytest.fail("Xvfb is missing: the README's set-up (make install) installs Debian's xvfb")
    log = tmp_path / "xvfb.log"
    read, write = os.pipe()
    with log.open("w") as sink:
        server = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24", "-nolisten", "tcp", "-noreset"],
            pass_fds=(write,),
            stdout=subprocess.DEVNULL,
            stderr=sink,
        )
    os.close(write)
    with os.fdopen(read) as fh:
        number = fh.readline().strip()
    assert number, f"Xvfb did not report its display; it said: {log.read_text()[-2000:]}"
    yield Display(f":{number}", server, log)
    server.terminate()
    server.wait(timeout=10)


def _python(code: str, display: Display | None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    if display is not None:
        env["DISPLAY"] = display.name
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, env=env, timeout=300
    )


HUMAN = """
    import json, os, time
    import gymnasium as gym, numpy as np, pps_gym
    from PIL import ImageGrab

    env = gym.make("PPS-Insert-v0", render_mode="human", render_distance=0.6, render_yaw=50.0, render_pitch=-25.0,
                   render_target_position=(0.0, 0.0, 0.15))
    env.reset(seed=0)
    pacer = env.unwrapped._pacer
    frames = [pacer.last_frame]  # when each frame was shown (time.perf_counter())
    for _ in range(25):
        env.step(np.zeros(4, np.float32))
        frames.append(pacer.last_frame)
    intervals = np.diff(frames).tolist()
    camera = env.unwrapped.robot.sim._pb.client.getDebugVisualizerCamera()
    shot = np.asarray(ImageGrab.grab(xdisplay=os.environ["DISPLAY"]).convert("RGB"))
    env.close()
    env.close()
    colours = len(np.unique(shot.reshape(-1, 3), axis=0))
    lit = float(np.mean(shot.max(axis=-1) > 0))
    print(json.dumps({"intervals": intervals, "yaw": camera[8], "pitch": camera[9], "distance": camera[10],
                      "target": list(camera[11]), "colours": colours, "lit": lit, "std": float(shot.std())}))
"""


def test_human_mode_opens_paces_to_render_fps_shows_the_scene_and_closes(display):
    done = _python(HUMAN, display)
    assert done.returncode == 0, f"{done.stderr[-3000:]}\n{display.state()}"
    result = json.loads(done.stdout.strip().splitlines()[-1])
    # paced to render_fps = 25: no frame comes sooner than 40 ms after the one before (real time). How
    # much later it comes depends on the machine (software OpenGL on a busy CPU takes up to 0.6 s a
    # frame), so that is not held here; tests/envs/test_core.py checks the pacing on a fake clock.
    intervals = np.array(result["intervals"])
    assert len(intervals) == 25 and intervals.min() >= 0.04, intervals
    assert result["yaw"] == pytest.approx(50.0) and result["pitch"] == pytest.approx(-25.0)
    assert result["distance"] == pytest.approx(0.6) and result["target"] == pytest.approx([0.0, 0.0, 0.15])
    # Xvfb's root window is black: the GUI window with the lit, shaded scene covers much of the screen
    assert result["lit"] > 0.3 and result["colours"] > 100 and result["std"] > 10, result


CHECK_ENV = """
    import gymnasium as gym, pps_gym
    from gymnasium.utils.env_checker import check_env

    env = gym.make("PPS-Insert-v0", render_mode="rgb_array")
    try:
        check_env(env.unwrapped)
        print("check_env passed")
    except RuntimeError as exc:
        print("raised:", exc)
    print("survived")
"""


def test_default_argument_check_env_passes_with_a_display(display):
    done = _python(CHECK_ENV, display)
    assert done.returncode == 0, f"{done.stderr[-3000:]}\n{display.state()}"
    assert "check_env passed" in done.stdout and "survived" in done.stdout


def test_default_argument_check_env_raises_without_a_display_and_the_process_survives():
    done = _python(CHECK_ENV, None)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "raised: PyBullet's GUI needs a display, and DISPLAY is not set" in done.stdout
    assert "survived" in done.stdout

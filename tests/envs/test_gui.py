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

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Xvfb is an X11 server")


@pytest.fixture(scope="module")
def display():
    """A fresh Xvfb server; yields its DISPLAY name (":N")."""
    if shutil.which("Xvfb") is None:
        pytest.fail("Xvfb is missing: the README's set-up (make install) installs Debian's xvfb")
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
        pass_fds=(write,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as fh:
        number = fh.readline().strip()
    assert number, "Xvfb did not report its display"
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)


def _python(code: str, display: str | None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    if display is not None:
        env["DISPLAY"] = display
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
    frames = [env.unwrapped._last_frame]  # when each frame was shown (time.perf_counter())
    for _ in range(25):
        env.step(np.zeros(4, np.float32))
        frames.append(env.unwrapped._last_frame)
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
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    # paced to render_fps = 25: no frame comes sooner than 40 ms after the one before (real time);
    # software OpenGL on Xvfb sometimes stalls a frame, so only the median is held near the period
    intervals = np.array(result["intervals"])
    assert intervals.min() >= 0.04 and np.median(intervals) < 0.06, intervals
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
    assert done.returncode == 0, done.stderr[-3000:]
    assert "check_env passed" in done.stdout and "survived" in done.stdout


def test_default_argument_check_env_raises_without_a_display_and_the_process_survives():
    done = _python(CHECK_ENV, None)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "raised: PyBullet's GUI needs a display, and DISPLAY is not set" in done.stdout
    assert "survived" in done.stdout

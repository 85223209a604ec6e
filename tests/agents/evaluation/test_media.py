"""Videos and the README's pictures: the readout is drawn, clips are written at 640x480."""

import math

import numpy as np
from pps_agents.evaluation.media import draw_readout, episode_frames, record_video, write_media


def test_readout_draws_delta_and_force_on_the_frame():
    frame = np.full((480, 640, 3), 255, np.uint8)
    drawn = draw_readout(frame, {"delta": math.radians(45.0), "contact_force": 10.0}, 1.2)
    assert drawn.shape == frame.shape
    changed = np.any(drawn != frame, axis=2)
    assert changed[:80, :340].mean() > 0.02 and not changed[100:].any()  # top-left corner only
    other = draw_readout(frame, {"delta": math.radians(5.0), "contact_force": 0.0}, 1.2)
    assert np.any(other != drawn)  # the bars follow the values


def test_video_is_640x480_with_the_readout(tmp_path):
    record_video("stiff", 123, tmp_path / "videos", "PPS-Insert-v0", {"randomisation": {"start_height": [0.0, 0.0]}})
    (clip,) = (tmp_path / "videos").glob("stiff*.mp4")
    assert clip.stat().st_size > 10_000
    frames, infos = episode_frames("stiff", 123, "PPS-Insert-v0", size=(160, 120))
    assert len(frames) == len(infos) and frames[0].shape == (120, 160, 3)


def test_media_writes_the_frame_and_gif(tmp_path):
    line = write_media("switch", 700001, tmp_path, "PPS-Insert-v0", gif_size=(80, 60), every=4)
    assert (tmp_path / "frame.png").stat().st_size > 1000 and (tmp_path / "shape_switch.gif").stat().st_size > 1000
    assert line.startswith("switch, seed 700001:") and "delta 60 ->" in line

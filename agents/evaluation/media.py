"""Pictures of policies at work: videos with the shape and the contact force drawn on every frame, and the
README's frame and GIF of a shape switch (``python -m pps_agents.evaluation.media``, ``make media``).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray
from PIL import Image, ImageDraw, ImageFont

from pps_gym.envs.thresholds import CONTACT_FORCE

from ..tasks import task
from .policies import ResolvedPolicy, load_policy, policy_env_kwargs, resolve_policy, start_episode

__all__ = ["DEFAULT_ENV_ID", "InfoOverlay", "episode_frames", "record_video", "write_media", "main"]

#: the task ``python -m pps_agents.evaluation.media`` shows unless told another
DEFAULT_ENV_ID = "PPS-Insert-v0"

VIDEO_SIZE = (640, 480)  # pixels, width x height
FORCE_SCALE = 20.0  # N at the full length of the force bar


class InfoOverlay(gym.Wrapper):
    """Draws the base shape delta (deg) and the contact force (N) of the latest step on ``rgb_array``
    frames, as text and two bars in the top-left corner; everything else passes through."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self._info: dict[str, Any] = {}
        self._steps = 0

    def reset(self, **kwargs: Any) -> Any:
        """Reset the env and keep its reset info for the first frame."""
        obs, info = self.env.reset(**kwargs)
        self._info, self._steps = info, 0
        return obs, info

    def step(self, action: Any) -> Any:
        """Step the env and keep the step's info for the next frame."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._info = info
        self._steps += 1
        return obs, reward, terminated, truncated, info

    def render(self) -> Any:
        """The env's frame with the latest step's shape and contact force drawn on it."""
        frame: Any = self.env.render()
        if frame is None or not self._info:
            return frame
        return draw_readout(frame, self._info, self._steps * self.env.get_wrapper_attr("dt"))


def draw_readout(frame: NDArray[np.uint8], info: dict[str, Any], time: float) -> NDArray[np.uint8]:
    """``frame`` with t (s), delta (deg, bar to 90 deg) and, for a task that reports one, the contact force
    (N, bar to 20 N) drawn on it."""
    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    scale = max(frame.shape[0] / 480, 0.5)
    font = ImageFont.load_default(size=max(int(16 * scale), 8))
    delta = math.degrees(info["delta"])
    lines: list[tuple[str, float | None, tuple[int, int, int]]] = [
        (f"t {time:4.2f} s", None, (0, 0, 0)),
        (f"delta {delta:5.1f} deg", delta / 90.0, (40, 90, 200)),
    ]
    if "contact_force" in info:
        force = float(info["contact_force"])
        lines.append((f"contact force {force:5.1f} N", force / FORCE_SCALE, (200, 60, 40)))
    x, y, step, bar = int(10 * scale), int(8 * scale), int(22 * scale), int(120 * scale)
    for text, fraction, colour in lines:
        draw.text((x, y), text, fill=colour, font=font)
        if fraction is not None:
            left = x + int(190 * scale)
            draw.rectangle([left, y + 3, left + bar, y + step - 6], outline=colour)
            draw.rectangle([left, y + 3, left + int(bar * min(max(fraction, 0.0), 1.0)), y + step - 6], fill=colour)
        y += step
    return np.asarray(image)


def _make_env(env_id: str, env_kwargs: dict[str, Any], size: tuple[int, int]) -> InfoOverlay:
    base = gym.make(env_id, render_mode="rgb_array", render_width=size[0], render_height=size[1], **env_kwargs)
    return InfoOverlay(base)


def _play(env: gym.Env, resolved: ResolvedPolicy, seed: int, on_frame: Any = None) -> dict[str, Any]:
    """One seeded episode of the policy ``resolved``; ``on_frame`` gets every rendered frame. Returns the last
    info."""
    policy = load_policy(resolved, env)
    obs, info = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    if on_frame is not None:
        on_frame(env.render())
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        if on_frame is not None:
            on_frame(env.render())
        if terminated or truncated:
            return info


def record_video(
    spec: str | ResolvedPolicy,
    seed: int,
    folder: Path,
    env_id: str,
    env_kwargs: dict[str, Any] | None = None,
    size: tuple[int, int] = VIDEO_SIZE,
) -> None:
    """One episode of ``spec`` on ``seed`` as an mp4 in ``folder`` (Gymnasium's ``RecordVideo``), frames
    ``size`` pixels with the delta and force readout."""
    policy = resolve_policy(spec, task(env_id).policies)
    env = gym.wrappers.RecordVideo(
        _make_env(env_id, policy_env_kwargs(policy, env_kwargs), size),
        str(folder),
        name_prefix=Path(policy.label).name,
        episode_trigger=lambda episode: True,
        disable_logger=True,
    )
    try:
        _play(env, policy, seed)
    finally:
        env.close()


def episode_frames(
    spec: str | ResolvedPolicy,
    seed: int,
    env_id: str,
    env_kwargs: dict[str, Any] | None = None,
    size: tuple[int, int] = VIDEO_SIZE,
) -> tuple[list[NDArray[np.uint8]], list[dict[str, Any]]]:
    """Every frame of one episode (the reset frame first) and the info of each step (reset info first)."""
    policy = resolve_policy(spec, task(env_id).policies)
    env = _make_env(env_id, policy_env_kwargs(policy, env_kwargs), size)
    frames: list[NDArray[np.uint8]] = []
    infos: list[dict[str, Any]] = []

    def keep(frame: NDArray[np.uint8]) -> None:
        frames.append(frame)
        infos.append(dict(env._info))

    try:
        _play(env, policy, seed, keep)
    finally:
        env.close()
    return frames, infos


def write_media(
    spec: str, seed: int, out: Path, env_id: str, gif_size: tuple[int, int] = (400, 300), every: int = 2
) -> str:
    """``out/frame.png`` (640x480, the first frame in contact) and ``out/shape_switch.gif`` (every
    ``every``-th frame scaled to ``gif_size``, real time); returns a one-line description."""
    frames, infos = episode_frames(spec, seed, env_id)
    out.mkdir(parents=True, exist_ok=True)
    touched = next(
        (i for i, info in enumerate(infos) if info.get("contact_force", 0.0) >= CONTACT_FORCE), len(frames) - 1
    )
    Image.fromarray(frames[touched]).save(out / "frame.png")
    images = [
        Image.fromarray(f).resize(gif_size, Image.Resampling.LANCZOS).quantize(colors=128) for f in frames[::every]
    ]
    images[0].save(out / "shape_switch.gif", save_all=True, append_images=images[1:], duration=int(40 * every), loop=0)
    deltas = [math.degrees(info["delta"]) for info in infos]
    return (
        f"{spec}, seed {seed}: {len(frames) - 1} steps, delta {deltas[0]:.0f} -> {min(deltas):.0f} deg, "
        f"first contact at step {touched}, success {bool(infos[-1]['is_success'])}"
    )


def main(argv: list[str] | None = None) -> int:
    """``python -m pps_agents.evaluation.media``: the README's frame and GIF of a shape switch."""
    parser = argparse.ArgumentParser(prog="python -m pps_agents.evaluation.media", description=main.__doc__)
    parser.add_argument("--env-id", default=DEFAULT_ENV_ID, help=f"the task (default {DEFAULT_ENV_ID})")
    parser.add_argument("--policy", default="pretrained", help="a scripted policy, 'pretrained' or a run directory")
    parser.add_argument("--seed", type=int, default=700_000)
    parser.add_argument("--out", type=Path, default=Path("docs/media"))
    args = parser.parse_args(argv)
    print(write_media(args.policy, args.seed, args.out, args.env_id))
    return 0


if __name__ == "__main__":
    sys.exit(main())

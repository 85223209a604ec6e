"""The visual-only geometry: it shows the mechanism and changes nothing in the dynamics."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import pps_gym  # noqa: F401


def _rollout(scenery: bool, seed: int, control_mode: str) -> tuple[list[np.ndarray], list[dict]]:
    env = gym.make("PPS-Insert-v0", scenery=scenery, control_mode=control_mode)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    out, infos = [obs], []
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        out.append(np.append(obs, reward))
        infos.append({k: v for k, v in info.items() if k != "reward_terms"})
        if terminated or truncated:
            obs, _ = env.reset(seed=seed + 1)
    env.close()
    return out, infos


@pytest.mark.parametrize(("seed", "control_mode"), [(11, "actuator"), (12, "pose")])
def test_seeded_rollouts_are_identical_with_and_without_scenery(seed, control_mode):
    with_obs, with_info = _rollout(True, seed, control_mode)
    without_obs, without_info = _rollout(False, seed, control_mode)
    np.testing.assert_array_equal(np.array(with_obs[1:]), np.array(without_obs[1:]))
    np.testing.assert_array_equal(with_obs[0], without_obs[0])
    assert with_info == without_info


def test_scenery_draws_rails_sliders_floor_and_the_shape_change():
    def frames(scenery: bool) -> tuple[np.ndarray, np.ndarray]:
        env = gym.make("PPS-Insert-v0", render_mode="rgb_array", render_width=160, render_height=120, scenery=scenery)
        env.reset(seed=0)
        stiff = env.render()
        for _ in range(40):  # the shape actuator to delta = 2 deg
            env.step(np.array([0.0, 0.0, 0.0, -1.0], np.float32))
        compliant = env.render()
        env.close()
        return stiff, compliant

    stiff, compliant = frames(True)
    plain, _ = frames(False)
    background = np.array([255, 255, 255])
    drawn = lambda f: np.mean(np.any(f != background, axis=2))  # noqa: E731
    assert drawn(stiff) > drawn(plain) + 0.2  # the floor, rails and pedestal fill the frame
    assert np.mean(np.any(stiff != compliant, axis=2)) > 0.01  # the rails turn with delta
    # nothing cut off: the mechanism (not floor-coloured) stays clear of the left, right and top edges
    floor = np.array([219, 217, 204])
    for edge in (stiff[:, :3], stiff[:, -3:], stiff[:3, :]):
        assert np.all(np.all(edge == background, axis=-1) | (np.abs(edge.astype(int) - floor).max(axis=-1) < 40))

"""PinnedSubprocVecEnv: SB3 VecEnv semantics with grouped, pinned, polling workers."""

import gymnasium as gym
import numpy as np
import pytest
from pps_agents.ppo.vec_env import PinnedSubprocVecEnv, _groups, learner_threads
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

from pps_gym.envs.vector import available_cpus


class CountingEnv(gym.Env):
    """Tiny deterministic env: the observation counts steps; episodes last ``length`` steps."""

    observation_space = gym.spaces.Box(-1e6, 1e6, (2,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, length: int = 3) -> None:
        self.length = length
        self.tag = "plain"

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        self.offset = float(self.np_random.uniform(0, 100))
        start = float((options or {}).get("start", 0.0))
        return np.array([self.offset + start, 0.0], np.float32), {"offset": self.offset}

    def step(self, action):
        self.t += 1
        obs = np.array([self.offset + self.t, float(action[0])], np.float32)
        return obs, float(self.t), self.t >= self.length, False, {"t": self.t}

    def scaled_length(self, factor: int) -> int:
        return self.length * factor


def _fns(n: int):
    return [lambda k=k: Monitor(CountingEnv(length=2 + k)) for k in range(n)]


@pytest.fixture
def pair():
    vecs = PinnedSubprocVecEnv(_fns(5), n_workers=2), DummyVecEnv(_fns(5))
    yield vecs
    for v in vecs:
        v.close()


def test_groups_are_contiguous_and_balanced():
    assert _groups(5, 2) == [[0, 1, 2], [3, 4]]
    assert _groups(2, 2) == [[0], [1]]
    assert _groups(8, 2) == [[0, 1, 2, 3], [4, 5, 6, 7]]


def test_steps_match_dummy_vec_env_through_autoresets(pair):
    pinned, dummy = pair
    assert pinned.groups == [[0, 1, 2], [3, 4]]
    for v in pair:
        v.seed(11)
        v.set_options([{"start": 0.5 * k} for k in range(5)])
    np.testing.assert_array_equal(pinned.reset(), dummy.reset())
    assert list(pinned.reset_infos) == dummy.reset_infos
    rng = np.random.default_rng(0)
    dones_seen = 0
    for _ in range(9):
        actions = rng.uniform(-1, 1, (5, 1)).astype(np.float32)
        o1, r1, d1, i1 = pinned.step(actions)
        o2, r2, d2, i2 = dummy.step(actions)
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
        np.testing.assert_array_equal(d1, d2)
        for a, b in zip(i1, i2, strict=True):
            assert a.keys() == b.keys()
            if "terminal_observation" in a:
                np.testing.assert_array_equal(a["terminal_observation"], b["terminal_observation"])
                assert a["TimeLimit.truncated"] == b["TimeLimit.truncated"]
                assert a["episode"]["r"] == b["episode"]["r"]
        dones_seen += int(d1.sum())
    assert dones_seen >= 5  # every env went through at least one autoreset


def test_per_env_queries_follow_the_requested_order(pair):
    pinned, dummy = pair
    pinned.reset()
    assert pinned.get_attr("length") == [2, 3, 4, 5, 6]
    assert pinned.get_attr("length", indices=[4, 0, 3]) == [6, 2, 5]
    assert pinned.env_method("scaled_length", 10, indices=[3, 1]) == [50, 30]
    assert pinned.env_method("scaled_length", factor=2) == dummy.env_method("scaled_length", factor=2)
    pinned.set_attr("tag", "changed", indices=[1, 4])
    assert pinned.get_attr("tag") == ["plain", "changed", "plain", "plain", "changed"]
    assert pinned.has_attr("scaled_length") and not pinned.has_attr("no_such_attribute")
    assert pinned.env_is_wrapped(Monitor) == [True] * 5


def test_close_twice_and_bad_worker_counts():
    v = PinnedSubprocVecEnv(_fns(2))
    assert len(v.processes) == min(2, len(available_cpus()))  # one per CPU, at most one per env
    v.close()
    v.close()
    for bad in (0, 3, 1.5, True):
        with pytest.raises(ValueError, match=r"n_workers must be an integer in \[1, 2\]"):
            PinnedSubprocVecEnv(_fns(2), n_workers=bad)


def test_workers_are_pinned_and_spin_by_default():
    import os

    v = PinnedSubprocVecEnv(_fns(4), n_workers=2)
    try:
        assert v.worker_options.pin_cpus and v.worker_options.spin_wait > 0
        cpus = available_cpus()
        for i, process in enumerate(v.processes):  # pinned before building their envs
            assert os.sched_getaffinity(process.pid) == {cpus[i % len(cpus)]}
    finally:
        v.close()
    v = PinnedSubprocVecEnv(_fns(4), n_workers=2, spin_wait=0.0, pin_cpus=False)
    try:
        assert not v.worker_options.pin_cpus and v.worker_options.spin_wait == 0.0
        assert os.sched_getaffinity(v.processes[0].pid) == set(available_cpus())
        v.reset()
        v.step(np.zeros((4, 1), np.float32))
    finally:
        v.close()


def test_insert_env_bit_identical_to_dummy_vec_env():
    kwargs = {"n_envs": 3, "seed": 5}
    pinned = make_vec_env("pps_gym:PPS-Insert-v0", vec_env_cls=PinnedSubprocVecEnv, **kwargs)
    dummy = make_vec_env("pps_gym:PPS-Insert-v0", vec_env_cls=DummyVecEnv, **kwargs)
    try:
        np.testing.assert_array_equal(pinned.reset(), dummy.reset())
        rng = np.random.default_rng(1)
        for _ in range(5):
            actions = rng.uniform(-1, 1, (3, 4)).astype(np.float32)
            o1, r1, d1, _ = pinned.step(actions)
            o2, r2, d2, _ = dummy.step(actions)
            np.testing.assert_array_equal(o1, o2)
            np.testing.assert_array_equal(r1.astype(np.float32), r2)  # DummyVecEnv stores rewards as float32
            np.testing.assert_array_equal(d1, d2)
    finally:
        pinned.close()
        dummy.close()


def test_learner_threads_take_the_cpus_the_workers_leave():
    assert learner_threads(2, cpus=2) == 1
    assert learner_threads(2, cpus=8) == 6
    assert learner_threads(0, cpus=4) == 4

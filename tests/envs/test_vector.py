import multiprocessing as mp
import os
import pickle
import threading
import time

import gymnasium as gym
import numpy as np
import pytest

import pps_gym
from pps_gym.envs.vector import SPIN_WAIT, SpinningConnection, Worker, available_cpus, make_vec, pin_to_cpu

ENV_IDS = sorted(pps_gym.ENVIRONMENTS)
HAS_AFFINITY = hasattr(os, "sched_setaffinity")


def _actions(seed: int, n: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1, 1, (n, 2, 4)).astype(np.float32)


def _record(env, action):
    obs, reward, term, trunc, info = env.step(action)
    return obs, np.array([reward, info["delta"]]), term, trunc


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("spin_wait, pin_cpus", [(SPIN_WAIT, True), (0.0, False)])
def test_make_vec_steps_exactly_as_separate_envs_through_autoreset(env_id, spin_wait, pin_cpus):
    limit = 5  # episodes truncate at step 5; vector step 6 is the autoreset (Gymnasium's next-step mode)
    actions = _actions(0, limit + 2)
    vec = make_vec(env_id, 2, spin_wait=spin_wait, pin_cpus=pin_cpus, max_episode_steps=limit)
    try:
        vec_obs = [vec.reset(seed=[11, 12])[0]]
        vec_out, vec_trunc = [], []
        for a in actions:
            obs, reward, _, trunc, info = vec.step(a)
            vec_obs.append(obs)
            vec_trunc.append(trunc)
            vec_out.append(np.stack([reward, info["delta"]], axis=1) if "delta" in info else None)
    finally:
        vec.close()
    assert vec_trunc[limit - 1].all() and not vec_trunc[limit].any()
    for i, seed in enumerate((11, 12)):
        env = gym.make(env_id, max_episode_steps=limit)
        np.testing.assert_array_equal(vec_obs[0][i], env.reset(seed=seed)[0])
        for k in range(limit + 2):
            if k == limit:
                np.testing.assert_array_equal(vec_obs[k + 1][i], env.reset()[0])
                continue
            obs, out, _, trunc = _record(env, actions[k][i])
            np.testing.assert_array_equal(vec_obs[k + 1][i], obs)
            np.testing.assert_array_equal(vec_out[k][i], out)
            assert trunc == (k == limit - 1)
        env.close()


def test_make_vec_call_and_double_close():
    vec = make_vec("PPS-Insert-v0", 2)
    vec.reset(seed=0)
    assert vec.call("spec")[0].id == "PPS-Insert-v0"
    vec.close()
    vec.close()


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"num_envs": 0}, "num_envs must be an integer >= 1"),
        ({"num_envs": 1.5}, "num_envs must be an integer >= 1"),
        ({"num_envs": True}, "num_envs must be an integer >= 1"),
        ({"spin_wait": -0.001}, r"spin_wait must be in \[0, 0.1\]"),
        ({"spin_wait": float("nan")}, r"spin_wait must be in \[0, 0.1\]"),
        ({"spin_wait": 1.0}, r"spin_wait must be in \[0, 0.1\]"),
        ({"pin_cpus": "yes"}, "pin_cpus must be True or False"),
        ({"vector_kwargs": {"worker": None}}, "vector_kwargs must not set 'worker'"),
    ],
)
def test_bad_arguments_name_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_vec("PPS-Insert-v0", **kwargs)


def test_worker_defaults_follow_the_cpu_count():
    n = len(available_cpus())
    fits = Worker.for_envs(n)
    assert (fits.spin_wait, fits.pin_cpus) == (SPIN_WAIT, True)
    crowded = Worker.for_envs(n + 1)
    assert (crowded.spin_wait, crowded.pin_cpus) == (0.0, False)
    explicit = Worker.for_envs(n + 1, spin_wait=0.001, pin_cpus=True)
    assert (explicit.spin_wait, explicit.pin_cpus) == (0.001, True)


def test_worker_pickles_for_spawned_processes():
    w = pickle.loads(pickle.dumps(Worker(0.001, False)))
    assert (w.spin_wait, w.pin_cpus) == (0.001, False)


def test_spinning_connection_receives_ready_late_and_closed_pipes():
    here, there = mp.Pipe()
    conn = SpinningConnection(here, 0.001)
    there.send("ready")
    assert conn.recv() == "ready"
    sender = threading.Timer(0.02, there.send, args=("late",))  # after the spin: the blocking recv gets it
    sender.start()
    t0 = time.perf_counter()
    assert conn.recv() == "late"
    assert time.perf_counter() - t0 >= 0.015
    sender.join()
    assert conn.poll() is False  # everything else is the wrapped connection's
    there.close()
    with pytest.raises(EOFError):
        conn.recv()
    here.close()


def _affinity_after_pin(index, queue):
    queue.put((pin_to_cpu(index), sorted(os.sched_getaffinity(0))))


@pytest.mark.skipif(not HAS_AFFINITY, reason="no os.sched_setaffinity on this platform")
def test_pin_to_cpu_pins_a_child_process_round_robin():
    cpus = available_cpus()
    ctx = mp.get_context("fork")
    for index in range(len(cpus) + 1):  # the last wraps around
        queue = ctx.Queue()
        p = ctx.Process(target=_affinity_after_pin, args=(index, queue))
        p.start()
        cpu, affinity = queue.get(timeout=30)
        p.join(timeout=30)
        expected = cpus[index % len(cpus)]
        assert cpu == expected and affinity == [expected]
    assert available_cpus() == cpus  # the parent is untouched


def test_worker_plugs_into_gymnasium_make_vec():
    vec = gym.make_vec("PPS-Insert-v0", 2, vectorization_mode="async", vector_kwargs={"worker": Worker()})
    try:
        obs, _ = vec.reset(seed=3)
        obs2, *_ = vec.step(np.zeros((2, 4), np.float32))
        assert obs.shape == obs2.shape == (2, *vec.single_observation_space.shape)
    finally:
        vec.close()


@pytest.mark.parametrize("spin_wait, pin_cpus", [(0.001, True), (0.0, False)])
def test_worker_wraps_the_pipe_and_pins_before_gymnasiums_loop(monkeypatch, spin_wait, pin_cpus):
    calls = []
    monkeypatch.setattr("pps_gym.envs.vector.pin_to_cpu", lambda index: calls.append(("pin", index)))
    monkeypatch.setattr("pps_gym.envs.vector._gymnasium_worker", lambda: lambda *args: calls.append(("loop", *args)))
    here, there = mp.Pipe()
    Worker(spin_wait, pin_cpus)(3, "env_fn", here, "parent", "shm")
    loop = calls[-1]
    assert calls[:-1] == ([("pin", 3)] if pin_cpus else [])
    assert loop[0] == "loop" and loop[1:3] == (3, "env_fn") and loop[4:] == ("parent", "shm")
    if spin_wait > 0:
        assert isinstance(loop[3], SpinningConnection) and loop[3]._conn is here and loop[3]._spin_wait == spin_wait
    else:
        assert loop[3] is here
    here.close()
    there.close()

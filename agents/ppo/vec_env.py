"""Training vector env: subprocess workers that each step a group of envs, poll, and are pinned.

PPO's collection is lockstep: the main process computes the actions for every env, the workers step,
the main process gathers the results, normalises them and stores them, and only then are the next
actions sent. On this project's 2-core machine, with one env per pinned worker, that main-process
share (policy inference, pipes, ``VecNormalize``, the rollout buffer) cost about 1.0 ms per vector
step against 1.9 ms for the env step itself: the workers sat idle for a third of the collection
(``python -m benchmarks.profile_train --demo-episodes 0 --set n_envs=2 --set hyperparameters.n_steps=1024``).

``PinnedSubprocVecEnv`` is an SB3 ``VecEnv`` (same commands, same autoreset and
``terminal_observation`` semantics as ``SubprocVecEnv``, whose per-env logic it repeats) with three
differences:

- each worker steps a contiguous group of envs, one after the other, so the main process's share of
  a vector step is spread over more env steps (``n_workers`` defaults to one per CPU);
- a worker waits for its next command by polling for up to ``spin_wait`` s before it blocks, and
- worker ``i`` is pinned to the ``i``-th CPU, as ``pps_gym.envs.make_vec``'s workers are (see
  :mod:`pps_gym.envs.vector` for why both matter on few cores).

``learner_threads`` is the matching choice for the learner's torch threads.
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.env_util import is_wrapped
from stable_baselines3.common.vec_env import VecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper, VecEnvIndices, VecEnvStepReturn
from stable_baselines3.common.vec_env.patch_gym import _patch_env
from stable_baselines3.common.vec_env.subproc_vec_env import _stack_obs

from pps_gym.envs.vector import SpinningConnection, Worker, available_cpus, pin_to_cpu
from pps_gym.workers import unguarded_main_call

__all__ = ["PinnedSubprocVecEnv", "default_workers", "learner_threads"]


def _step(env: gym.Env, action: Any) -> tuple[Any, ...]:
    """One env step in SB3's VecEnv convention (SB3's ``_worker``): reset on done, keep the final obs."""
    observation, reward, terminated, truncated, info = env.step(action)
    done = terminated or truncated
    info["TimeLimit.truncated"] = truncated and not terminated
    reset_info: dict[str, Any] = {}
    if done:
        info["terminal_observation"] = observation
        observation, reset_info = env.reset()
    return observation, reward, done, info, reset_info


def _reset(env: gym.Env, seed: int | None, options: dict[str, Any] | None) -> tuple[Any, dict[str, Any]]:
    return env.reset(seed=seed, **({"options": options} if options else {}))


#: command -> what a worker does with its envs and the command's data (local env indices first)
_COMMANDS: dict[str, Callable[[list[gym.Env], Any], Any]] = {
    "step": lambda envs, actions: [_step(env, a) for env, a in zip(envs, actions, strict=True)],
    "reset": lambda envs, args: [_reset(env, seed, opt) for env, (seed, opt) in zip(envs, args, strict=True)],
    "render": lambda envs, _: [env.render() for env in envs],
    "get_spaces": lambda envs, _: (envs[0].observation_space, envs[0].action_space),
    "env_method": lambda envs, d: [envs[i].get_wrapper_attr(d[1])(*d[2], **d[3]) for i in d[0]],
    "get_attr": lambda envs, d: [envs[i].get_wrapper_attr(d[1]) for i in d[0]],
    "set_attr": lambda envs, d: _set_attrs([envs[i] for i in d[0]], d[1], d[2]),
    "has_attr": lambda envs, name: all(_has_attr(env, name) for env in envs),
    "is_wrapped": lambda envs, d: [is_wrapped(envs[i], d[1]) for i in d[0]],
}


def _set_attrs(envs: list[gym.Env], name: str, value: Any) -> list[None]:
    for env in envs:
        setattr(env, name, value)
    return [None] * len(envs)


def _has_attr(env: gym.Env, name: str) -> bool:
    try:
        env.get_wrapper_attr(name)
    except AttributeError:
        return False
    return True


def _group_worker(
    index: int, options: Worker, remote: Connection, parent_remote: Connection, env_fns: CloudpickleWrapper
) -> None:
    """Worker ``index``: pin, build its envs, then serve commands until "close" or a closed pipe."""
    parent_remote.close()
    if options.pin_cpus:
        pin_to_cpu(index)
    conn: Any = SpinningConnection(remote, options.spin_wait) if options.spin_wait > 0 else remote
    envs = [_patch_env(fn()) for fn in env_fns.var]
    while True:
        try:
            cmd, data = conn.recv()
        except (EOFError, KeyboardInterrupt):
            break
        if cmd == "close":
            for env in envs:
                env.close()
            conn.close()
            break
        if cmd not in _COMMANDS:
            raise NotImplementedError(f"`{cmd}` is not implemented in the worker")
        conn.send(_COMMANDS[cmd](envs, data))


def _groups(n_envs: int, n_workers: int) -> list[list[int]]:
    """Contiguous groups of env indices, sizes differing by at most one."""
    return [part.tolist() for part in np.array_split(np.arange(n_envs), n_workers)]


class PinnedSubprocVecEnv(VecEnv):
    """SB3 ``VecEnv`` over ``n_workers`` subprocesses, each stepping a group of the envs (see the
    module docstring).

    env_fns : one env factory per env. n_workers : subprocesses, in [1, len(env_fns)] (default: one
    per available CPU, at most one per env). spin_wait : polling time before a worker blocks, s, in
    [0, 0.1], and pin_cpus : pin worker ``i`` to the ``i``-th available CPU; both default to on while
    there are no more workers than CPUs (``pps_gym.envs.vector.Worker.for_envs``). start_method :
    multiprocessing start method (default: forkserver where available, else spawn, as SB3's).
    """

    def __init__(
        self,
        env_fns: list[Callable[[], gym.Env]],
        n_workers: int | None = None,
        spin_wait: float | None = None,
        pin_cpus: bool | None = None,
        start_method: str | None = None,
    ) -> None:
        where = unguarded_main_call()
        if where is not None:  # its workers would run the script's top level again and fail while starting
            raise RuntimeError(
                f"PinnedSubprocVecEnv starts worker processes, which import the main script again, and {where} "
                'builds it at the script\'s top level: put that code under `if __name__ == "__main__":`, or step '
                "the envs in this process (stable_baselines3's DummyVecEnv)"
            )
        n_envs = len(env_fns)
        if n_workers is None:
            n_workers = default_workers(n_envs)
        if isinstance(n_workers, bool) or not isinstance(n_workers, int) or not 1 <= n_workers <= max(n_envs, 1):
            raise ValueError(f"n_workers must be an integer in [1, {n_envs}] (at most one per env), got {n_workers!r}")
        self.worker_options = Worker.for_envs(n_workers, spin_wait, pin_cpus)
        self.groups = _groups(n_envs, n_workers)
        self._owner = {env: (w, local) for w, group in enumerate(self.groups) for local, env in enumerate(group)}
        self.waiting = False
        self.closed = False
        if start_method is None:
            start_method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        ctx = mp.get_context(start_method)
        self.remotes, work_remotes = zip(*[ctx.Pipe() for _ in self.groups], strict=True)
        self.processes = []
        for w, (work_remote, remote, group) in enumerate(zip(work_remotes, self.remotes, self.groups, strict=True)):
            fns = CloudpickleWrapper([env_fns[i] for i in group])
            args = (w, self.worker_options, work_remote, remote, fns)
            process = ctx.Process(target=_group_worker, args=args, daemon=True)  # type: ignore[attr-defined]
            process.start()
            self.processes.append(process)
            work_remote.close()
        self.remotes[0].send(("get_spaces", None))
        observation_space, action_space = self.remotes[0].recv()
        super().__init__(n_envs, observation_space, action_space)

    # ------------------------------------------------------------------ stepping
    def _gather(self) -> list[Any]:
        """Every worker's reply to the command just sent to all, in env order."""
        return [item for remote in self.remotes for item in remote.recv()]

    def step_async(self, actions: np.ndarray) -> None:
        for remote, group in zip(self.remotes, self.groups, strict=True):
            remote.send(("step", actions[group]))
        self.waiting = True

    def step_wait(self) -> VecEnvStepReturn:
        results = self._gather()
        self.waiting = False
        obs, rews, dones, infos, self.reset_infos = zip(*results, strict=True)  # type: ignore[assignment]
        return _stack_obs(obs, self.observation_space), np.stack(rews), np.stack(dones), infos  # type: ignore[return-value]

    def reset(self) -> Any:
        for remote, group in zip(self.remotes, self.groups, strict=True):
            remote.send(("reset", [(self._seeds[i], self._options[i]) for i in group]))
        obs, self.reset_infos = zip(*self._gather(), strict=True)  # type: ignore[assignment]
        self._reset_seeds()  # seeds and options are used once, as in SB3's vector envs
        self._reset_options()
        return _stack_obs(obs, self.observation_space)

    def close(self) -> None:
        if self.closed:
            return
        if self.waiting:
            for remote in self.remotes:
                remote.recv()
        for remote in self.remotes:
            remote.send(("close", None))
        for process in self.processes:
            process.join()
        for remote in self.remotes:
            remote.close()
        self.closed = True

    def get_images(self) -> Sequence[np.ndarray | None]:
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        for remote in self.remotes:
            remote.send(("render", None))
        return self._gather()

    # ------------------------------------------------- per-env queries, by index
    def _per_env(self, cmd: str, indices: VecEnvIndices, *data: Any) -> list[Any]:
        """Send ``cmd`` with the local indices of ``indices`` to their workers; replies in index order."""
        wanted = list(self._get_indices(indices))
        by_worker: dict[int, list[int]] = {}
        for i in wanted:
            by_worker.setdefault(self._owner[i][0], []).append(i)
        for w, envs in by_worker.items():
            self.remotes[w].send((cmd, ([self._owner[i][1] for i in envs], *data)))
        replies: dict[int, Any] = {}
        for w, envs in by_worker.items():
            replies.update(zip(envs, self.remotes[w].recv(), strict=True))
        return [replies[i] for i in wanted]

    def has_attr(self, attr_name: str) -> bool:
        for remote in self.remotes:
            remote.send(("has_attr", attr_name))
        return all([remote.recv() for remote in self.remotes])  # read every reply: no short circuit

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return self._per_env("get_attr", indices, attr_name)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        self._per_env("set_attr", indices, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> list[Any]:
        return self._per_env("env_method", indices, method_name, method_args, method_kwargs)

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return self._per_env("is_wrapped", indices, wrapper_class)


def default_workers(n_envs: int) -> int:
    """Worker processes of a ``PinnedSubprocVecEnv`` of ``n_envs`` envs by default: one per available
    CPU, at most one per env."""
    return min(n_envs, len(available_cpus()))


def learner_threads(n_workers: int, cpus: int | None = None) -> int:
    """Torch threads for the learner beside ``n_workers`` stepping workers on ``cpus`` CPUs (default:
    the CPUs this process may use): the CPUs the workers leave free, at least 1."""
    cpus = len(available_cpus()) if cpus is None else cpus
    return max(1, cpus - n_workers)

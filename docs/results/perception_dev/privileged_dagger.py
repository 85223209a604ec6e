"""What-if, not a policy: DAgger from a privileged early_switch (true hole pose) into an MLP.

The teacher is early_switch given the true hole position and tilt (each observation's estimate entries
minus the episode's estimate errors); the student, a 256x256 tanh MLP on the env's own observation, is
fitted to the teacher's actions by least squares: first on the teacher's own episodes (150, seeds from
2100000), then DAgger rounds of 100 episodes each in which the student acts and the teacher labels every
observation the student visits (its commanded inputs kept in step with the robot's, ScriptedBase.follow).
After each fit the student is evaluated, acting alone, on development seeds 2700-2729.

Usage, from the repository root (about 6 min for 4 rounds):
    .venv/bin/python docs/results/perception_dev/privileged_dagger.py [ROUNDS] > docs/results/perception_dev/dagger.txt
"""

from __future__ import annotations

import sys
import time
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from pps_agents.scripted.insert import InsertScriptedPolicy

import pps_gym  # noqa: F401  (registers the environments)
from pps_gym.envs import OBS_LAYOUT

SLICE = {name: entry[0] for name, entry in OBS_LAYOUT.items()}
TEACHER_SEED = 2_100_000  # the teacher's and the DAgger rounds' episodes, counting up
EVAL_SEED, EVAL_EPISODES = 2700, 30


def privileged(obs: np.ndarray, scenario: Any) -> np.ndarray:
    """``obs`` with the hole's true position and tilt in place of their estimates."""
    o = np.array(obs, dtype=np.float32)
    o[SLICE["hole_position_estimate"]] -= scenario.position_error
    o[SLICE["hole_tilt_estimate"]] -= scenario.angle_error
    o[SLICE["tip_to_hole_estimate"]] -= scenario.position_error
    return o


class Student(torch.nn.Module):
    def __init__(self, mean: np.ndarray, std: np.ndarray) -> None:
        super().__init__()
        self.mean = torch.as_tensor(mean)
        self.std = torch.as_tensor(std)
        n = len(mean)
        layers = [torch.nn.Linear(n, 256), torch.nn.Tanh(), torch.nn.Linear(256, 256), torch.nn.Tanh()]
        self.net = torch.nn.Sequential(*layers, torch.nn.Linear(256, 4))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(torch.clamp((x - self.mean) / self.std, -10, 10))

    def act(self, obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return np.clip(self(torch.as_tensor(obs, dtype=torch.float32)[None])[0].numpy(), -1, 1)


def rollout(env: Any, teacher: ScriptedPolicy, student: Student | None, seed: int) -> tuple[list, list, dict]:
    """One episode acted by ``student`` (the teacher when None); the observations and the teacher's labels."""
    obs, info = env.reset(seed=seed)
    scenario, robot = info["scenario"], env.unwrapped.robot
    teacher.reset(privileged(obs, scenario))
    observations, labels = [], []
    while True:
        teacher.follow(robot.l_cmd, robot.delta_cmd)
        label = teacher(privileged(obs, scenario))
        observations.append(np.asarray(obs, np.float32))
        labels.append(label)
        obs, _, terminated, truncated, info = env.step(label if student is None else student.act(obs))
        if terminated or truncated:
            return observations, labels, info


def collect(env: Any, teacher: ScriptedPolicy, student: Student | None, seed: int, episodes: int) -> tuple:
    """The observations and the teacher's labels of ``episodes`` episodes (seeds from ``seed``) acted by
    ``student`` (the teacher when None), as float32 arrays."""
    xs, ys = [], []
    for ep in range(episodes):
        x, y, _ = rollout(env, teacher, student, seed + ep)
        xs += x
        ys += y
    return np.array(xs, np.float32), np.array(ys, np.float32)


def fit(student: Student, x: np.ndarray, y: np.ndarray, epochs: int, batch: int = 512) -> float:
    """Least-squares fit of the student's action to the labels; the last epoch's mean squared error."""
    optimiser = torch.optim.Adam(student.parameters(), lr=1e-3)
    xt, yt = torch.as_tensor(x), torch.as_tensor(y)
    gen = torch.Generator().manual_seed(0)
    for _ in range(epochs):
        perm, total = torch.randperm(len(xt), generator=gen), 0.0
        for i in range(0, len(perm), batch):
            b = perm[i : i + batch]
            loss = torch.mean((student(xt[b]) - yt[b]) ** 2)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item() * len(b)
    return total / len(xt)


def evaluate(env: Any, teacher: ScriptedPolicy, student: Student) -> str:
    success, peak = [], []
    for ep in range(EVAL_EPISODES):
        _, _, info = rollout(env, teacher, student, EVAL_SEED + ep)
        success.append(info["is_success"])
        peak.append(info["peak_contact_force"])
    p = np.array(peak)
    forces = f"mean {p.mean():.1f} N, median {np.median(p):.1f}, max {p.max():.1f}"
    return f"success {np.mean(success):.0%}, peak force {forces}"


def main(rounds: int) -> None:
    torch.manual_seed(0)
    torch.set_num_threads(1)
    env = gym.make("PPS-Insert-v0")
    teacher = ScriptedPolicy("early_switch", env)
    start, seed = time.time(), TEACHER_SEED
    x_all, y_all = collect(env, teacher, None, seed, 150)
    seed += 150
    student = Student(x_all.mean(0), x_all.std(0) + 1e-3)
    mse = fit(student, x_all, y_all, 30)
    print(f"round 0 (the teacher's episodes): {len(x_all)} labels, mse {mse:.4f}, {time.time() - start:.0f} s")
    print("  student:", evaluate(env, teacher, student), flush=True)
    for k in range(1, rounds + 1):
        x, y = collect(env, teacher, student, seed, 100)
        seed += 100
        x_all, y_all = np.concatenate([x_all, x]), np.concatenate([y_all, y])
        mse = fit(student, x_all, y_all, 15)
        print(f"round {k}: {len(x_all)} labels, mse {mse:.4f}, {time.time() - start:.0f} s")
        print("  student:", evaluate(env, teacher, student), flush=True)
    env.close()


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 4)

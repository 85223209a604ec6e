"""Where a physics step of the 3-PPS goes: the cost of each feature of the PyBullet model, measured by
taking it away (``python -m benchmarks.bench_physics``).

Two tables, each measured in interleaved rounds (every variant once per round, medians over rounds) so that
the ratios to the full model hold on a shared machine:

- **structure**, the mechanism at rest at home (delta = 60 deg, the env's tool, no fixtures): the full model,
  then one feature removed at a time: a loop-closure constraint, the constraint-compliance bodies along n,
  the shape arms (limbs 2 and 3 on the base at the design's shape), the springs, the shape motors, the
  passive sliders' dampers in PyBullet's PD plugin instead of Bullet's own joint damping, and the solver's
  iterations and residual threshold;
- **task**, the physics of whole ``PPS-Insert-v0`` episodes under the scripted ``switch`` policy (free
  space and contact), with the solver's iterations changed and with the peg's contacts off.

A variant without a body is not the mechanism (it does not hold a pose under load): it only prices the
body. The cheaper model that keeps the mechanism is in :mod:`pps_gym.sim.mechanism`.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import pybullet

import pps_gym  # noqa: F401
from pps_gym.core import Design, complete_pose, joint_coordinates, triangle_points
from pps_gym.sim import SimConfig, ToolSpec
from pps_gym.sim.client import PyBullet
from pps_gym.sim.mechanism import Link, _collision_shapes, body_parts, create_bodies, link_table
from pps_gym.sim.scenery import mechanism_visuals

DESIGN = Design.from_degrees(0.125, 0.125, 60, 60)
HOME = (0.3, 0.0, 0.0)


@dataclass(frozen=True)
class Variant:
    """One way of building the mechanism: ``drop`` removes links by name (their children hang from the
    removed link's parent), ``loops`` the limbs whose loop is closed, ``config`` the physics settings;
    ``springs`` and ``shape_motors`` say whether the PD springs and the shape motors act, ``one_tree`` whether
    limbs 2 and 3 are branches of the main body instead of multibodies of their own."""

    name: str
    drop: tuple[str, ...] = ()
    loops: tuple[int, ...] = (2, 3)
    config: SimConfig = dataclasses.field(default_factory=SimConfig)
    springs: bool = True
    shape_motors: bool = True
    one_tree: bool = False  # limbs 2 and 3 as branches of the main body (the earlier model), not bodies
    plugin_damping: bool = False  # the passive sliders' dampers in PD_CONTROL, not Bullet's joint damping


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _without(links: list[Link], drop: tuple[str, ...], delta: float) -> list[Link]:
    """``links`` without the ``drop`` links: a child of a removed link hangs from its parent, its joint
    frame moved by the removed link's offset (and, for a shape arm, turned by the arm's angle)."""
    out = list(links)
    for name in drop:
        gone = next(link for link in out if link.name == name)
        turn = _rz(-delta if name == "arm_2" else delta) if name.startswith("arm_") else np.eye(3)
        moved = []
        for link in out:
            if link.name == name:
                continue
            if link.parent == name:
                link = dataclasses.replace(
                    link, parent=gone.parent, position=gone.position + turn @ link.position, axis=turn @ link.axis
                )
            elif name.startswith("arm_") and _descends(out, link, name):
                link = dataclasses.replace(link, axis=turn @ link.axis)
            moved.append(link)
        out = moved
    return out


def _descends(links: list[Link], link: Link, ancestor: str) -> bool:
    by_name = {x.name: x for x in links}
    parent = link.parent
    while parent is not None:
        if parent == ancestor:
            return True
        parent = by_name[parent].parent
    return False


class Probe:
    """A mechanism built as ``variant`` says, at rest at home, in its own PyBullet client."""

    def __init__(self, variant: Variant) -> None:
        cfg = variant.config
        self.pb = PyBullet(
            cfg.dt, cfg.substeps, False, cfg.solver_iterations, cfg.erp, cfg.solver_residual_threshold,
            cfg.contact_breaking_threshold,
        )  # fmt: skip
        c = self.pb.client
        c.setGravity(0.0, 0.0, cfg.gravity)
        tool = ToolSpec()
        vis = mechanism_visuals(c, DESIGN, tool, False)
        table = _without(link_table(DESIGN, cfg, tool, vis, _collision_shapes(c, DESIGN, tool)), variant.drop,
                         DESIGN.delta)  # fmt: skip
        parts = [table] if variant.one_tree else body_parts(table)
        self.mech = create_bodies(c, parts, vis["base"], tool, triangle_points(DESIGN.a))
        for k, cid in self.mech.loop_constraints.items():
            if k not in variant.loops:
                c.removeConstraint(cid)
        self._pose()
        self._commands(variant)

    def _has(self, name: str) -> bool:
        return name in self.mech.links

    def _pose(self) -> None:
        c, m = self.pb.client, self.mech
        pose = np.asarray(complete_pose(DESIGN, *HOME), dtype=float)
        self.inputs, slide = joint_coordinates(DESIGN, pose)
        for k in (1, 2, 3):
            c.resetJointState(*m.ref(f"carriage_{k}"), float(self.inputs[k - 1]))
            c.resetJointState(*m.ref(f"slider_{k}"), float(slide[k - 1]))
        for k, sign in ((2, -1.0), (3, 1.0)):
            if self._has(f"arm_{k}"):
                c.resetJointState(*m.ref(f"arm_{k}"), sign * DESIGN.delta)
        quat = c.getQuaternionFromEuler([float(v) for v in pose[3:]])
        c.resetJointStateMultiDof(*m.ref("platform"), targetValue=list(quat))

    def _commands(self, variant: Variant) -> None:
        c, cfg, m = self.pb.client, variant.config, self.mech
        one_dof = m.joints(*(name for name in m.links if name not in ("platform", "peg")))
        one_dof.control(c, pybullet.VELOCITY_CONTROL, forces=[0.0] * len(one_dof))
        c.setJointMotorControlMultiDof(*m.ref("platform"), pybullet.POSITION_CONTROL, targetPosition=[0, 0, 0, 1],
                                       positionGain=0.0, velocityGain=0.0, force=[0.0] * 3)  # fmt: skip
        springs = []
        for k in (1, 2, 3):
            # the actuator spring pulls the carriage to the servo's position, as in PPSSim
            springs.append((f"carriage_{k}", float(self.inputs[k - 1]), cfg.k_actuator, cfg.actuator_damping))
            if self._has(f"constraint_{k}"):
                springs.append((f"constraint_{k}", 0.0, cfg.k_constraint, cfg.constraint_damping))
            if variant.plugin_damping:
                springs.append((f"slider_{k}", 0.0, 0.0, cfg.passive_damping))
            else:
                c.changeDynamics(*m.ref(f"slider_{k}"), jointDamping=cfg.passive_damping)
        self.pd_joints = [name for name, *_ in springs] if variant.springs else []
        if variant.springs:
            m.joints(*self.pd_joints).control(
                c, pybullet.PD_CONTROL, targetPositions=[t for _, t, _, _ in springs],
                targetVelocities=[0.0] * len(springs), positionGains=[k for *_, k, _ in springs],
                velocityGains=[d for *_, d in springs], forces=[1e7] * len(springs),
            )  # fmt: skip
        if not variant.shape_motors:
            return
        for k, sign in ((2, -1.0), (3, 1.0)):
            if self._has(f"arm_{k}"):
                c.setJointMotorControl2(*m.ref(f"arm_{k}"), pybullet.POSITION_CONTROL,
                                        targetPosition=sign * DESIGN.delta, positionGain=1.0, velocityGain=1.0,
                                        maxVelocity=cfg.shape_speed_limit, force=cfg.shape_max_torque)  # fmt: skip

    def step_time(self, steps: int) -> float:
        """Seconds per physics step over ``steps`` steps."""
        step = self.pb.client.stepSimulation
        t0 = time.perf_counter()
        for _ in range(steps):
            step()
        return (time.perf_counter() - t0) / steps

    def close(self) -> None:
        self.pb.close()


def structure_variants() -> list[Variant]:
    base = SimConfig()
    return [
        Variant("full model"),
        Variant("one tree (limbs 2, 3 as branches)", one_tree=True),
        Variant("without the loop of limb 3", loops=(2,)),
        Variant("without both loops", loops=()),
        Variant("without the 3 constraint bodies", drop=("constraint_1", "constraint_2", "constraint_3")),
        Variant("without the 2 shape arms", drop=("arm_2", "arm_3")),
        Variant("springs off (no PD forces)", springs=False),
        Variant("shape motors off", shape_motors=False),
        Variant("passive dampers in the PD plugin", plugin_damping=True),
        Variant("5 solver iterations", config=dataclasses.replace(base, solver_iterations=5)),
        Variant("30 solver iterations", config=dataclasses.replace(base, solver_iterations=30)),
        Variant("residual threshold 1e-7", config=dataclasses.replace(base, solver_residual_threshold=1e-7)),
    ]  # fmt: skip


def interleaved(makers: dict[str, Callable[[], Callable[[], float]]], rounds: int) -> dict[str, float]:
    """The median over ``rounds`` of each measurement, every measurement taken once per round."""
    measures = {name: make() for name, make in makers.items()}
    times: dict[str, list[float]] = {name: [] for name in measures}
    for _ in range(rounds):
        for name, measure in measures.items():
            times[name].append(measure())
    return {name: float(np.median(t)) for name, t in times.items()}


def structure(steps: int = 2000, rounds: int = 7) -> dict[str, float]:
    probes = {v.name: Probe(v) for v in structure_variants()}
    for probe in probes.values():
        probe.step_time(200)  # settle
    result = interleaved({name: (lambda p=p: lambda: p.step_time(steps)) for name, p in probes.items()}, rounds)
    for probe in probes.values():
        probe.close()
    return result


class StepTimer:
    """Wraps a PyBullet client so that the time spent in ``stepSimulation`` is summed (``seconds``, ``steps``)."""

    def __init__(self, client: object) -> None:
        self._client, self.seconds, self.steps = client, 0.0, 0
        # bound once, outside the timed call: BulletClient builds a partial on every attribute access
        self._step = client.stepSimulation  # type: ignore[attr-defined]

    def stepSimulation(self) -> None:
        t0 = time.perf_counter()
        self._step()
        self.seconds += time.perf_counter() - t0
        self.steps += 1

    def __getattr__(self, name: str) -> object:
        return getattr(self._client, name)


def task_physics(sim_config: dict[str, object] | None, contacts: bool, episodes: int, seed: int) -> Callable[[], float]:
    """A measurement: seconds of physics per physics step over ``episodes`` scripted ``switch`` episodes."""
    from pps_agents.evaluation.rollouts import run_episode
    from pps_agents.scripted import InsertScriptedPolicy

    env = gym.make("PPS-Insert-v0", sim_config=sim_config)
    sim = env.unwrapped.robot.sim
    if not contacts:
        sim._pb.client.setCollisionFilterGroupMask(sim.mech.body, sim.mech.links["peg"], 0, 0)
    counter = StepTimer(sim._pb.client)
    sim._pb.client = counter
    policy = InsertScriptedPolicy("switch", env.unwrapped)
    offset = [0]

    def measure() -> float:
        counter.seconds, counter.steps = 0.0, 0
        for i in range(episodes):
            run_episode(env, policy, "switch", seed + offset[0] + i, "PPS-Insert-v0")
        offset[0] += episodes
        return counter.seconds / counter.steps

    return measure


def task(episodes: int = 2, rounds: int = 5, seed: int = 9400000) -> dict[str, float]:
    makers = {
        "full model, contacts on": lambda: task_physics(None, True, episodes, seed),
        "peg contacts off": lambda: task_physics(None, False, episodes, seed),
        "5 solver iterations": lambda: task_physics({"solver_iterations": 5}, True, episodes, seed),
        "30 solver iterations": lambda: task_physics({"solver_iterations": 30}, True, episodes, seed),
    }
    return interleaved(makers, rounds)


def _table(title: str, result: dict[str, float], reference: str) -> None:
    print(title)
    ref = result[reference]
    for name, t in result.items():
        print(f"  {name:<40}: {t * 1e6:7.1f} us per physics step, {t / ref:5.2f}x the {reference}")


def run(steps: int = 2000, rounds: int = 7, episodes: int = 2) -> dict[str, dict[str, float]]:
    """Measure and print both tables."""
    cfg = SimConfig()
    print(f"physics: dt = {cfg.dt * 1e3:g} ms, {cfg.solver_iterations} solver iterations, medians of {rounds} rounds")
    s = structure(steps, rounds)
    _table(f"structure (at rest at home, {steps} steps a round)", s, "full model")
    t = task(episodes, rounds)
    _table(f"task (PPS-Insert-v0, scripted switch, {episodes} episodes a round)", t, "full model, contacts on")
    return {"structure": s, "task": t}


def workload(episodes: int, seed: int = 9400100) -> None:
    """Only ``episodes`` scripted ``switch`` episodes of PPS-Insert-v0: the run to profile, e.g.
    ``valgrind --tool=callgrind --toggle-collect=pybullet_stepSimulation python -m benchmarks.bench_physics
    --workload 2`` counts the instructions of the physics steps alone, whatever else the machine runs."""
    task_physics(None, True, episodes, seed)()


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="python -m benchmarks.bench_physics", description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--workload", type=int, default=0, help="only run this many scripted episodes (to profile)")
    a = parser.parse_args()
    if a.workload:
        workload(a.workload)
    else:
        run(a.steps, a.rounds, a.episodes)

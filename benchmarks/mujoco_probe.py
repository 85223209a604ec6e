"""The same 3-PPS in MuJoCo, written as MJCF text: the measurement the engine was decided on
(``python -m benchmarks.mujoco_probe``; needs the ``mujoco`` package, in the ``bench`` extra). The engine itself
is :mod:`pps_gym.sim.mujoco` (``engine="mujoco"``), validated by ``make validate ENGINE=mujoco``.

The model mirrors :mod:`pps_gym.sim.mechanism`: a closed chain of three limbs, each a carriage on its rail
(the actuator input l_i), a body for the constraint compliance along n_i and the passive slider along g_i;
limb 1 carries the MP on a ball joint, limbs 2 and 3 hang from the shape arms R (hinges about z at B_2, B_3,
held at -delta and +delta by joint equality constraints) and close on the MP with ``<equality><connect>``.
The series-elastic actuator is MuJoCo's position actuator on the carriage's slide joint (kp = k_a, kv its
damper: a spring to the servo's position, so no driver body is needed); the constraint compliance is
the joint stiffness k_c of the slide along n_i. The masses, springs, dampers and the 2 ms step are
:class:`~pps_gym.sim.SimConfig`'s.

It measures, at the five shapes of the simulator's compliance check:

- the static compliance at the MP centre (diagonal terms, under small forces and moments) against
  :func:`pps_gym.core.cartesian_compliance`, and the loop-closure error under those loads;
- the step cost per simulated second at rest and under moving actuators, beside PyBullet's bare
  ``stepSimulation`` of the same mechanism (:class:`~pps_gym.sim.PPSSim`), in interleaved rounds;
- the loop-closure error while the actuators move.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass

import numpy as np

from pps_gym.core import (
    Design,
    cartesian_compliance,
    complete_pose,
    joint_coordinates,
    limb_axes,
    triangle_points,
)
from pps_gym.core.rotations import euler_zyx, small_rotation
from pps_gym.sim import PPSSim, SimConfig
from pps_gym.sim.validate import compared_terms

#: (gamma, delta) in degrees: the shapes of the simulator's compliance check
SHAPES = ((90.0, 60.0), (90.0, 10.0), (60.0, 45.0), (60.0, 20.0), (60.0, 8.0))
HOME = (0.3, 0.0, 0.0)
TARGET_DISPLACEMENT = 2e-4  # m or rad: the load of each compliance term is chosen to give about this
SETTLE_STEPS = 1500
#: the equality constraints' softness: the stiffest MuJoCo allows at this step (a time constant of 2 dt,
#: critically damped) and an impedance near 1 (MuJoCo's defaults, 0.02 s and 0.9-0.95, let the loops
#: open by about 1.5 mm under the compliance loads and made the compliance 3-18 times the model's)
SOLREF = "0.004 1"
SOLIMP = "0.9999 0.9999 0.001"


def _vec(v: np.ndarray) -> str:
    return " ".join(f"{float(x):.12g}" for x in v)


def _quat_z(angle: float) -> str:
    return f"{math.cos(angle / 2):.12g} 0 0 {math.sin(angle / 2):.12g}"


def _matrix_quat(r: np.ndarray) -> np.ndarray:
    import mujoco

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(r).ravel())
    return q


@dataclass(frozen=True)
class Home:
    """The assembled home configuration the model is written in (all joints 0 there)."""

    pose: np.ndarray  # (6,) MP pose
    inputs: np.ndarray  # (3,) l_i, m
    slides: np.ndarray  # (3,) d_i, m


def home_of(design: Design) -> Home:
    pose = np.asarray(complete_pose(design, *HOME), dtype=float)
    return Home(pose, *joint_coordinates(design, pose))


def _limb_xml(k: int, origin: np.ndarray, axes: tuple[np.ndarray, ...], home: Home, cfg: SimConfig, inner: str) -> str:
    """Limb ``k`` from its rail's origin (in the parent's frame) to its slider, with ``inner`` in the slider."""
    f, g, n = axes
    l, d = home.inputs[k - 1], home.slides[k - 1]
    return f"""
      <body name="carriage_{k}" pos="{_vec(origin + l * f)}">
        <joint name="l_{k}" type="slide" axis="{_vec(f)}" damping="0"/>
        <inertial pos="0 0 0" mass="{cfg.carriage_mass}" diaginertia="1e-4 1e-4 1e-4"/>
        <body name="constraint_{k}">
          <joint name="n_{k}" type="slide" axis="{_vec(n)}" stiffness="{cfg.k_constraint}"
                 damping="{cfg.constraint_damping}"/>
          <inertial pos="0 0 0" mass="{cfg.constraint_link_mass}" diaginertia="1e-4 1e-4 1e-4"/>
          <body name="slider_{k}" pos="{_vec(d * g)}">
            <joint name="d_{k}" type="slide" axis="{_vec(g)}" damping="{cfg.passive_damping}"/>
            <inertial pos="0 0 0" mass="{cfg.slider_mass}" diaginertia="1e-5 1e-5 1e-5"/>{inner}
          </body>
        </body>
      </body>"""


def mjcf(design: Design, cfg: SimConfig) -> str:
    """The MJCF of ``design`` written at its home configuration."""
    home = home_of(design)
    a_pts, b_pts = triangle_points(design.a), triangle_points(design.b)
    axes1 = tuple(v[0] for v in limb_axes(design.delta, design.gamma))
    axes0 = [tuple(v[k] for v in limb_axes(0.0, design.gamma)) for k in range(3)]
    rot = euler_zyx(*home.pose[3:])
    platform = f"""
            <body name="platform" quat="{_vec(_matrix_quat(rot))}">
              <joint name="mp" type="ball" damping="0"/>
              <inertial pos="{_vec(-a_pts[0])}" mass="{cfg.mp_mass}" diaginertia="2e-3 2e-3 4e-3"/>
            </body>"""
    limb1 = _limb_xml(1, b_pts[0], axes1, home, cfg, platform)
    arms = ""
    for k, sign in ((2, -1.0), (3, 1.0)):
        limb = _limb_xml(k, np.zeros(3), axes0[k - 1], home, cfg, "")
        arms += f"""
    <body name="arm_{k}" pos="{_vec(b_pts[k - 1])}" quat="{_quat_z(sign * design.delta)}">
      <joint name="r_{k}" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{cfg.arm_mass}" diaginertia="1e-3 1e-3 1e-3"/>{limb}
    </body>"""
    connects = "".join(
        f'\n    <connect body1="slider_{k}" body2="platform" anchor="0 0 0" solref="{SOLREF}" solimp="{SOLIMP}"/>'
        for k in (2, 3)
    )
    shape = "".join(f'\n    <joint joint1="r_{k}" solref="{SOLREF}" solimp="{SOLIMP}"/>' for k in (2, 3))
    actuators = "".join(
        f'\n    <position joint="l_{k}" kp="{cfg.k_actuator}" kv="{cfg.actuator_damping}" ctrlrange="-1 1"/>'
        for k in (1, 2, 3)
    )
    return f"""<mujoco model="3-PPS">
  <option timestep="{cfg.dt}" gravity="0 0 0" integrator="implicitfast"/>
  <worldbody>{limb1}{arms}
  </worldbody>
  <equality>{connects}{shape}
  </equality>
  <actuator>{actuators}
  </actuator>
</mujoco>"""


class MuJoCoPPS:
    """The MuJoCo model of ``design`` with handles for loads and measurements."""

    def __init__(self, design: Design, cfg: SimConfig) -> None:
        import mujoco

        self.mujoco = mujoco
        self.design = design
        self.model = mujoco.MjModel.from_xml_string(mjcf(design, cfg))
        self.data = mujoco.MjData(self.model)
        self.platform = self.model.body("platform").id
        self.sliders = {k: self.model.body(f"slider_{k}").id for k in (2, 3)}
        self.a_pts = triangle_points(design.a)
        mujoco.mj_forward(self.model, self.data)

    def reset(self) -> None:
        self.mujoco.mj_resetData(self.model, self.data)
        self.mujoco.mj_forward(self.model, self.data)

    def step(self, n: int) -> None:
        for _ in range(n):
            self.mujoco.mj_step(self.model, self.data)

    def centre_and_rotation(self) -> tuple[np.ndarray, np.ndarray]:
        return self.data.xipos[self.platform].copy(), self.data.xmat[self.platform].reshape(3, 3).copy()

    def closure_error(self) -> float:
        """Largest distance between a limb's slider and its point A_k of the MP, m."""
        frame = self.data.xpos[self.platform]
        rot = self.data.xmat[self.platform].reshape(3, 3)
        errors = [
            np.linalg.norm(self.data.xpos[self.sliders[k]] - (frame + rot @ (self.a_pts[k - 1] - self.a_pts[0])))
            for k in (2, 3)
        ]
        return float(max(errors))

    def load(self, wrench: np.ndarray) -> None:
        """A world-frame force (N) at the MP centre and a torque (N m), held."""
        self.data.xfrc_applied[self.platform] = wrench


def _twist(centre: np.ndarray, rot: np.ndarray, centre0: np.ndarray, rot0: np.ndarray) -> np.ndarray:
    """Small twist (dp of the MP centre; dtheta) from (centre0, rot0) to (centre, rot)."""
    return np.concatenate([centre - centre0, small_rotation(rot, rot0)])


def static_compliance(gamma: float, delta: float, cfg: SimConfig) -> dict[str, object]:
    """Diagonal compliance at the MP centre, MuJoCo / model, and the closure error under the loads."""
    design = Design.from_degrees(0.125, 0.125, delta, gamma)
    sim = MuJoCoPPS(design, cfg)
    centre0, rot0 = sim.centre_and_rotation()
    pose = home_of(design).pose
    model = np.diag(cartesian_compliance(design, pose, cfg.k_actuator, cfg.k_constraint, centre0))
    measured = np.empty(6)
    closure = 0.0
    for i in range(6):
        amp = TARGET_DISPLACEMENT / model[i]
        wrench = np.zeros(6)
        wrench[i] = amp
        sim.reset()
        sim.load(wrench)
        sim.step(SETTLE_STEPS)
        measured[i] = _twist(*sim.centre_and_rotation(), centre0, rot0)[i] / amp
        closure = max(closure, sim.closure_error())
    compared = compared_terms({"model": model})  # the simulator validation's rule: the same terms compared
    ratio = np.where(compared, measured / model, np.nan)
    return {"gamma": gamma, "delta": delta, "ratio": ratio, "closure": closure}


def step_costs(cfg: SimConfig, steps: int = 2000, rounds: int = 5) -> dict[str, float]:
    """Seconds of computation per simulated second: MuJoCo at rest and with moving actuators, PyBullet's
    bare ``stepSimulation`` of the same mechanism at rest; medians of interleaved rounds. Also the largest
    closure error while MuJoCo's actuators move (m)."""
    design = Design.from_degrees(0.125, 0.125, 60.0, 60.0)
    rest, moving = MuJoCoPPS(design, cfg), MuJoCoPPS(design, cfg)
    bullet = PPSSim(design, SimConfig(gravity=0.0), scenery=False)
    stepper = bullet._pb.client.stepSimulation
    times: dict[str, list[float]] = {"mujoco_rest": [], "mujoco_moving": [], "pybullet_rest": []}
    closure = 0.0
    t = 0.0
    for _ in range(rounds):
        t0 = time.perf_counter()
        rest.step(steps)
        times["mujoco_rest"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for _ in range(steps):
            t += cfg.dt
            moving.data.ctrl[:] = 0.01 * np.sin(2 * math.pi * np.array([1.0, 1.3, 1.7]) * t)
            moving.mujoco.mj_step(moving.model, moving.data)
        times["mujoco_moving"].append(time.perf_counter() - t0)
        closure = max(closure, moving.closure_error())
        t0 = time.perf_counter()
        for _ in range(steps):
            stepper()
        times["pybullet_rest"].append(time.perf_counter() - t0)
    bullet.close()
    simulated = steps * cfg.dt
    out = {name: float(np.median(v)) / simulated for name, v in times.items()}
    out["closure_moving"] = closure
    return out


def run(rounds: int = 5) -> dict[str, object]:
    """Measure and print the figures."""
    import mujoco

    cfg = SimConfig()
    print(f"MuJoCo {mujoco.__version__} probe of the 3-PPS (dt = {cfg.dt * 1e3:g} ms, implicitfast, soft connects)")
    rows = [static_compliance(g, d, cfg) for g, d in SHAPES]
    print("  static compliance at the MP centre, MuJoCo / 6x6 model (x, y, z, rx, ry, rz; - = not compared):")
    worst = 0.0
    for r in rows:
        ratio = np.asarray(r["ratio"])
        text = ", ".join("-" if np.isnan(v) else f"{v:.4f}" for v in ratio)
        worst = max(worst, float(np.nanmax(np.abs(ratio - 1.0))))
        print(
            f"    gamma {r['gamma']:g}, delta {r['delta']:g}: {text}; closure error {float(r['closure']) * 1e3:.3g} mm"
        )
    print(f"  worst compliance error {worst:.1%} (PyBullet's target: 5 %)")
    cost = step_costs(cfg, rounds=rounds)
    print("  computation per simulated second (medians of interleaved rounds, the same mechanism, no contacts):")
    print(f"    MuJoCo at rest          : {cost['mujoco_rest'] * 1e3:.1f} ms")
    print(f"    MuJoCo, actuators moving: {cost['mujoco_moving'] * 1e3:.1f} ms (closure error up to "
          f"{cost['closure_moving'] * 1e3:.3g} mm)")  # fmt: skip
    print(f"    PyBullet at rest        : {cost['pybullet_rest'] * 1e3:.1f} ms "
          f"({cost['pybullet_rest'] / cost['mujoco_rest']:.2f}x MuJoCo's)")  # fmt: skip
    return {"compliance": rows, "worst": worst, "cost": cost}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="python -m benchmarks.mujoco_probe", description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    run(parser.parse_args().rounds)

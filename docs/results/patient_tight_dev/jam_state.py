"""How the 0.2 mm episodes end: the peg's depth, its tip's offset from the hole axis and its tilt from it.

Run from the repository root: `.venv/bin/python docs/results/patient_tight_dev/jam_state.py [--stale-contacts]
[SPEC ...]` (default: pretrained), development seeds 3300-3399 at clearance 0.2 mm; ``--stale-contacts`` runs
the physics with PyBullet's contact breaking threshold (0.02 m), the env's until 2026-12-18, instead of the
env's. For each policy, the inserted and the failed episodes are summarised apart, by medians: at the end, the
tip's depth below the hole top (mm), the tip's offset from the hole axis along x and y (mm), and the peg axis's
tilt from the hole axis about x and about y (mrad; a tilt about x moves the tip along y). Then the same at the
first touch (contact force above 0.5 N). Along x and y the sizes are shown (|.|), so the signs do not cancel;
the rigid-model tip (the tip the rigid kinematics puts at the measured actuator positions and shape, where the
springs pull the peg) is signed: positive on the true tip's side of the axis, negative past it.

Then, for the failed episodes, how the hole holds the peg at the end: from the contacts carrying more than 1 N,
whether some push the peg both ways along y (or x), a wedge, and the largest normal force on a funnel plate and on
a wall. With ``--stale-contacts`` nearly every failure is such a wedge between a funnel plate and the opposite wall,
with the peg's tip already below the rim: a contact point Bullet kept from earlier steps (see SimConfig's
``contact_breaking_threshold``).
"""

import sys

import gymnasium as gym
import numpy as np
from pps_agents.evaluation.policies import load_policy
from touch_episode import touch_and_end

import pps_gym  # noqa: F401
from pps_gym.sim.config import PYBULLET_CONTACT_BREAKING_THRESHOLD

SEEDS = range(3300, 3400)
LOADED = 1.0  # N: contacts carrying more than this count for the wedge


def _state(unwrapped):
    """(|offset x|, |offset y| (mm), |tilt about x|, |tilt about y| (mrad), depth (mm), rigid x, rigid y (mm)) of
    the peg now. Rigid: the offset of the tip the rigid model puts at the measured inputs (the commanded side of
    the springs), signed so that positive is the true tip's side of the axis and negative past the axis."""
    tip, axis = unwrapped.robot.sim.tool_tip()
    task = unwrapped.task
    lateral, depth = task.axis_offset(tip)
    rigid, _ = task.axis_offset(unwrapped.robot.tracker.tool_point())
    tilt = np.cross(task.hole_axis, axis)  # small angles: the rotation taking the hole axis to the peg's
    side = np.sign(lateral[:2])
    return np.array([*np.abs(lateral[:2]) * 1e3, *np.abs(tilt[:2]) * 1e3, depth * 1e3, *(side * rigid[:2]) * 1e3])


def _wedge(unwrapped):
    """How the hole holds the peg now, from the contacts carrying more than ``LOADED`` N: for each of x and y,
    whether contacts push the peg both ways along it (a wedge across that axis), and the largest normal force on
    a funnel plate (normal tilted more than 30 deg from the horizontal, N) and on a wall (less, N)."""
    loaded = [c for c in unwrapped.robot.sim.contacts(unwrapped.task.hole_fixture) if c.normal_force > LOADED]
    across = [any(c.normal[i] > 0.5 for c in loaded) and any(c.normal[i] < -0.5 for c in loaded) for i in (0, 1)]
    funnel = [c.normal_force for c in loaded if c.normal[2] > 0.5]
    wall = [c.normal_force for c in loaded if abs(c.normal[2]) <= 0.5]
    return across, max(funnel, default=0.0), max(wall, default=0.0)


def _episode(env, policy, seed):
    """(state at the first touch, state at the end, success, the wedge at the end)."""
    touch, end, _, info = touch_and_end(env, policy, seed, _state)
    return touch, end, bool(info["is_success"]), _wedge(env.unwrapped)


def _line(label, states):
    if not len(states):
        return f"  {label}: none"
    m = np.median(np.array(states), axis=0)
    return (
        f"  {label} ({len(states)}): |offset| x {m[0]:.2f} y {m[1]:.2f} mm, |tilt| about x {m[2]:.1f} "
        f"about y {m[3]:.1f} mrad, depth {m[4]:.1f} mm; rigid-model tip x {m[5]:+.2f} y {m[6]:+.2f} mm"
    )


def main(args):
    stale = "--stale-contacts" in args
    specs = [a for a in args if a != "--stale-contacts"] or ["pretrained"]
    sim_config = {"contact_breaking_threshold": PYBULLET_CONTACT_BREAKING_THRESHOLD} if stale else {}
    env = gym.make("PPS-Insert-v0", clearance=2e-4, sim_config=sim_config)
    print(f"contact breaking threshold {env.unwrapped.robot.sim.config.contact_breaking_threshold:g} m")
    for spec in specs:
        policy = load_policy(spec, env)
        rows = [_episode(env, policy, s) for s in SEEDS]
        print(f"{spec}: {np.mean([r[2] for r in rows]):.0%} of {len(rows)} inserted")
        for ok, name in ((True, "inserted"), (False, "failed")):
            print(_line(f"{name}, at the end", [r[1] for r in rows if r[2] == ok]))
            print(_line(f"{name}, at the first touch", [r[0] for r in rows if r[2] == ok]))
        failed = [r[3] for r in rows if not r[2]]
        if failed:
            across_x, across_y = (sum(w[0][i] for w in failed) for i in (0, 1))
            funnel, wall = (np.median([w[k] for w in failed]) for k in (1, 2))
            print(
                f"  failed, how the hole holds the peg at the end: wedged across y {across_y}, across x {across_x} "
                f"of {len(failed)}; largest normal force (median) on a funnel plate {funnel:.1f} N, on a wall "
                f"{wall:.1f} N"
            )
    env.close()


if __name__ == "__main__":
    main(sys.argv[1:])

"""The PyBullet client's direct PD-plugin command does what a PD_CONTROL command does."""

import numpy as np
import pybullet

from pps_gym.sim.client import PyBullet


def _slider(pb: PyBullet) -> int:
    """A 0.5 kg body on a prismatic joint along x, from a fixed base."""
    c = pb.client
    shape = c.createCollisionShape(pybullet.GEOM_SPHERE, radius=0.02)
    body = c.createMultiBody(
        baseMass=0.0,
        linkMasses=[0.5],
        linkCollisionShapeIndices=[shape],
        linkVisualShapeIndices=[-1],
        linkPositions=[[0.0, 0.0, 0.0]],
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]],
        linkInertialFramePositions=[[0.0, 0.0, 0.0]],
        linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]],
        linkParentIndices=[0],
        linkJointTypes=[pybullet.JOINT_PRISMATIC],
        linkJointAxis=[[1.0, 0.0, 0.0]],
    )
    c.setJointMotorControl2(body, 0, pybullet.VELOCITY_CONTROL, force=0.0)
    return int(body)


def _trajectory(move_directly: bool, target: float = 0.01) -> np.ndarray:
    """The joint's positions over 200 steps of a PD spring (k 2000 N/m, c 20 N s/m) whose target moves from
    0 to ``target`` (m) at step 50, the move sent as a PD_CONTROL command or straight to the plugin."""
    pb = PyBullet(2e-3)
    try:
        c = pb.client
        body = _slider(pb)
        c.setJointMotorControl2(body, 0, pybullet.PD_CONTROL, targetPosition=0.0, targetVelocity=0.0,
                                positionGain=2000.0, velocityGain=20.0, force=1e4)  # fmt: skip
        positions = []
        for k in range(200):
            if k == 50 and move_directly:
                pb.update_pd([(body, 0)], [target], [0.0], 2000.0, 20.0, 1e4)
            elif k == 50:
                c.setJointMotorControl2(body, 0, pybullet.PD_CONTROL, targetPosition=target, targetVelocity=0.0,
                                        positionGain=2000.0, velocityGain=20.0, force=1e4)  # fmt: skip
            c.stepSimulation()
            positions.append(c.getJointState(body, 0)[0])
        return np.array(positions)
    finally:
        pb.close()


def test_update_pd_moves_the_target_like_a_pd_control_command_of_the_target_in_32_bits():
    direct = _trajectory(True)
    assert abs(direct[-1] - 0.01) < 1e-4  # the spring pulled the joint to the new target
    # the plugin's command arguments are 32-bit floats: the same as PD_CONTROL to the target so rounded
    np.testing.assert_array_equal(direct, _trajectory(False, float(np.float32(0.01))))
    np.testing.assert_allclose(direct, _trajectory(False), rtol=0.0, atol=1e-9)

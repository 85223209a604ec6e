"""Analytic model of the 3-PPS manipulator: NumPy/SciPy only, SI units, batch-friendly.

Never imports a simulator or Gymnasium; the simulation and the environments build on it.
"""

from .design import Design, InfeasiblePoseError, sensed_shape
from .geometry import actuator_axes, constraint_normals, limb_axes, passive_axes, triangle_points
from .indices import GlobalIndices, IndexMaps, LocalIndices, Workspace, global_indices, index_maps, local_indices
from .kinematics import (
    complete_pose,
    forward_position,
    inverse_position,
    jacobian,
    joint_coordinates,
    limb_points,
    passive_displacement,
    pose_feasibility,
    tool_inverse,
    tool_point,
    twist_jacobian,
)
from .screws import ScrewAxis, free_twists, screw_axis, wrench_matrix, wrench_rank
from .singular_shape import inverse_position_delta0, jacobian_delta0, pose_delta0
from .stiffness import (
    SingularStiffnessError,
    cartesian_compliance,
    compliance_centre,
    stiffness_matrix,
    wrench_transform,
)

__all__ = [
    "Design",
    "InfeasiblePoseError",
    "SingularStiffnessError",
    "sensed_shape",
    "GlobalIndices",
    "IndexMaps",
    "LocalIndices",
    "ScrewAxis",
    "Workspace",
    "actuator_axes",
    "cartesian_compliance",
    "compliance_centre",
    "complete_pose",
    "constraint_normals",
    "forward_position",
    "free_twists",
    "global_indices",
    "index_maps",
    "inverse_position",
    "inverse_position_delta0",
    "jacobian",
    "joint_coordinates",
    "jacobian_delta0",
    "limb_axes",
    "limb_points",
    "local_indices",
    "passive_axes",
    "passive_displacement",
    "pose_delta0",
    "pose_feasibility",
    "screw_axis",
    "stiffness_matrix",
    "tool_inverse",
    "tool_point",
    "triangle_points",
    "twist_jacobian",
    "wrench_matrix",
    "wrench_rank",
    "wrench_transform",
]

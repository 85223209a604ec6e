"""PyBullet model of the 3-PPS: the only package that imports pybullet."""

from .cell import CellSim, Contact, FixtureSpec, HoleSpec
from .config import LEGACY_SIM_CONFIG, Camera, SimConfig, ToolSpec
from .pps_sim import PhysicsHealth, PPSSim, StartState

__all__ = [
    "LEGACY_SIM_CONFIG",
    "Camera",
    "Contact",
    "FixtureSpec",
    "HoleSpec",
    "CellSim",
    "PPSSim",
    "PhysicsHealth",
    "ToolSpec",
    "SimConfig",
    "StartState",
]

"""PyBullet model of the 3-PPS: the only package that imports pybullet."""

from .config import LEGACY_SIM_CONFIG, Camera, PegSpec, SimConfig
from .insertion import Contact, FixtureSpec, HoleSpec, InsertionSim
from .pps_sim import PPSSim, StartState

__all__ = [
    "LEGACY_SIM_CONFIG",
    "Camera",
    "Contact",
    "FixtureSpec",
    "HoleSpec",
    "InsertionSim",
    "PPSSim",
    "PegSpec",
    "SimConfig",
    "StartState",
]

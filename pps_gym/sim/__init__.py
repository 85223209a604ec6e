"""PyBullet model of the 3-PPS: the only package that imports pybullet."""

from .config import PegSpec, SimConfig
from .insertion import HoleSpec, InsertionSim
from .pps_sim import PPSSim

__all__ = ["HoleSpec", "InsertionSim", "PPSSim", "PegSpec", "SimConfig"]

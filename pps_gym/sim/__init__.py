"""PyBullet model of the 3-PPS: the only package that imports pybullet."""

from .config import SimConfig
from .pps_sim import PPSSim

__all__ = ["PPSSim", "SimConfig"]

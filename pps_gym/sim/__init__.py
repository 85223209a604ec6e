"""The simulated 3-PPS work cell: the engine interface (:class:`WorkCell`, :func:`make_cell`) and its engines, each in a
module of its own, the only code that imports that engine (PyBullet: :class:`CellSim`, the default)."""

from .cell import CellSim
from .config import LEGACY_SIM_CONFIG, Camera, SimConfig, ToolSpec
from .engine import ENGINES, WorkCell, make_cell
from .fixtures import Contact, FixtureSpec, HoleSpec
from .pps_sim import PhysicsHealth, PPSSim, StartState

__all__ = [
    "ENGINES",
    "LEGACY_SIM_CONFIG",
    "WorkCell",
    "make_cell",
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

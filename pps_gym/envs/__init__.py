"""Gymnasium environments of the 3-PPS (task logic separate from the robot)."""

from .config import Randomisation, RewardWeights
from .config_io import load_env_config
from .insert_env import DEFAULT_DESIGN, OBS_LAYOUT, PPSInsertEnv
from .task import InsertTask, Scenario
from .vector import make_vec

__all__ = [
    "DEFAULT_DESIGN",
    "OBS_LAYOUT",
    "InsertTask",
    "PPSInsertEnv",
    "Randomisation",
    "RewardWeights",
    "Scenario",
    "load_env_config",
    "make_vec",
]

"""Gymnasium environments of the 3-PPS (task logic separate from the robot)."""

from .config import Randomisation, RewardWeights
from .config_io import load_env_config
from .core import RobotTaskEnv
from .insert_env import DEFAULT_DESIGN, OBS_LAYOUT, PPSInsertEnv
from .robot import Health, Measurement, PPSRobot
from .task import InsertRules, InsertTask, Scenario
from .vector import make_vec

__all__ = [
    "DEFAULT_DESIGN",
    "OBS_LAYOUT",
    "Health",
    "InsertRules",
    "InsertTask",
    "Measurement",
    "PPSRobot",
    "RobotTaskEnv",
    "PPSInsertEnv",
    "Randomisation",
    "RewardWeights",
    "Scenario",
    "load_env_config",
    "make_vec",
]

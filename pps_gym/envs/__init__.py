"""Gymnasium environments of the 3-PPS: a robot and a task on one shared cell (task logic separate from the robot)."""

from typing import Any

from .config_io import load_env_config
from .core import EpisodeMetric, RobotTaskEnv, StepResult, Task
from .layout import ObsEntry, ObsLayout
from .pps_env import DEFAULT_DESIGN, PPSTaskEnv
from .registry import env_class
from .robot import Health, Measurement, PPSRobot
from .tasks import insert as _insert
from .tasks.flush import FLUSH_OBS_LAYOUT, FlushRandomisation, FlushRewardWeights, FlushTask, PPSFlushEnv
from .tasks.insert import (
    CRITIC_OBS_LAYOUT,
    OBS_LAYOUT,
    InsertRandomisation,
    InsertRewardWeights,
    InsertRules,
    InsertScenario,
    InsertTask,
    PPSInsertEnv,
)
from .tasks.track import TRACK_OBS_LAYOUT, PPSTrackEnv, TrackRandomisation, TrackRewardWeights, TrackTask
from .vector import make_vec

__all__ = [
    "CRITIC_OBS_LAYOUT",
    "DEFAULT_DESIGN",
    "FLUSH_OBS_LAYOUT",
    "OBS_LAYOUT",
    "TRACK_OBS_LAYOUT",
    "EpisodeMetric",
    "FlushRandomisation",
    "FlushRewardWeights",
    "FlushTask",
    "Health",
    "InsertRandomisation",
    "InsertRewardWeights",
    "InsertRules",
    "InsertScenario",
    "InsertTask",
    "Measurement",
    "ObsEntry",
    "ObsLayout",
    "PPSFlushEnv",
    "PPSInsertEnv",
    "PPSRobot",
    "PPSTaskEnv",
    "PPSTrackEnv",
    "RobotTaskEnv",
    "StepResult",
    "Task",
    "TrackRandomisation",
    "TrackRewardWeights",
    "TrackTask",
    "env_class",
    "load_env_config",
    "make_vec",
]


def __getattr__(name: str) -> Any:
    if name in _insert.DEPRECATED_NAMES:  # Insert's settings by their names before the prefix, for one release
        return getattr(_insert, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

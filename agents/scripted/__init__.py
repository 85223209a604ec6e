"""Scripted shape policies, one module per task, on the analytic core; ``base`` holds what they share."""

from .base import ScriptedBase
from .flush import FLUSH_POLICIES, FlushScriptedPolicy
from .insert import POLICIES, InsertScriptedPolicy
from .track import TRACK_POLICIES, TrackScriptedPolicy

__all__ = [
    "FLUSH_POLICIES",
    "POLICIES",
    "TRACK_POLICIES",
    "FlushScriptedPolicy",
    "InsertScriptedPolicy",
    "ScriptedBase",
    "TrackScriptedPolicy",
]

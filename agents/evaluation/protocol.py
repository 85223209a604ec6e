"""The benchmark protocol of a trained policy: the targets it is checked against on the same episodes as the
task's scripted policies (``pps-eval ... --targets FILE``; ``configs/benchmark_insert.yaml`` is
PPS-Insert-v0's, and the default there)."""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import yaml

from pps_gym.core.checks import check_range

from ..resources import package_path
from ..tasks import TASKS, task

__all__ = ["INSERT_PROTOCOL", "INSERT_PROTOCOL_FILE", "BenchmarkProtocol", "default_protocol"]

#: PPS-Insert-v0's benchmark protocol, the one the shipped policy is held to
INSERT_PROTOCOL_FILE = package_path("configs", "benchmark_insert.yaml")


@dataclass(frozen=True)
class BenchmarkProtocol:
    """Targets of a trained policy of task ``env_id``, evaluated beside the scripted ``reference``:

    - success rate at least ``min_success`` (in [0, 1]) and at least the best evaluated scripted policy's;
    - mean peak contact force at most ``max_force_ratio`` (in (0, 10]) times the reference's, and at most the
      best evaluated scripted policy's;
    - mean shape delta at least ``min_delta_free`` deg in free space and at most ``max_delta_contact`` deg in
      contact (both in [0, 90]);
    - at most ``max_env_steps`` (at least 1) env steps of training in all.
    """

    env_id: str
    reference: str
    min_success: float
    max_force_ratio: float
    min_delta_free: float
    max_delta_contact: float
    max_env_steps: int

    def __post_init__(self) -> None:
        scripted = task(self.env_id).policies  # an unknown env id raises, naming the registered ones
        if task(self.env_id).contact_report is None:
            reported = sorted(e for e, spec in TASKS.items() if spec.contact_report is not None)
            raise ValueError(
                f"env_id must be a task whose evaluation reports the contact phase (shape in free space and in "
                f"contact): one of {reported}, got {self.env_id!r}"
            )
        if self.reference not in scripted:
            raise ValueError(
                f"reference must be one of {self.env_id}'s scripted policies {scripted}, got {self.reference!r}"
            )
        check_range("min_success", self.min_success, 0.0, 1.0)
        check_range("max_force_ratio", self.max_force_ratio, 0.0, 10.0, low_open=True)
        check_range("min_delta_free", self.min_delta_free, 0.0, 90.0)
        check_range("max_delta_contact", self.max_delta_contact, 0.0, 90.0)
        if isinstance(self.max_env_steps, bool) or not isinstance(self.max_env_steps, int) or self.max_env_steps < 1:
            raise ValueError(f"max_env_steps must be an integer >= 1 (env steps), got {self.max_env_steps!r}")

    @classmethod
    def load(cls, path: str | Path) -> BenchmarkProtocol:
        """The protocol of a YAML file with exactly this class's keys; errors name the file and the key."""
        if not Path(path).is_file():
            raise ValueError(f"a benchmark protocol file must exist, got {path}")
        data = yaml.safe_load(Path(path).read_text())
        keys = [f.name for f in fields(cls)]
        if not isinstance(data, dict) or set(data) != set(keys):
            got = sorted(data) if isinstance(data, dict) else data
            raise ValueError(f"{path}: a benchmark protocol must have the keys {keys}, got {got}")
        try:
            return cls(**data)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{path}: {exc}") from None


#: PPS-Insert-v0's benchmark protocol (``protocols/insert.yaml``): its seed blocks, budgets and conditions
INSERT_PROTOCOL = BenchmarkProtocol.load(INSERT_PROTOCOL_FILE)


def default_protocol(env_id: str) -> BenchmarkProtocol | None:
    """The protocol a trained policy of ``env_id`` is checked against without ``--targets``: PPS-Insert-v0's
    (the shipped policy's task); None for another task."""
    return INSERT_PROTOCOL if env_id == INSERT_PROTOCOL.env_id else None

"""The project's own sections of a training config, each a frozen dataclass whose fields are its keys
(:mod:`pps_agents.schema`): ``pretrain`` (:class:`PretrainSpec`), ``curriculum`` (:class:`Curriculum`),
``residual`` (:class:`ResidualSpec`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any, ClassVar

from ..datasets import check_dataset_name
from ..schema import check_fields, key, parse_section

__all__ = ["Curriculum", "PretrainSpec", "ResidualSpec", "Section"]


class Section:
    """A config section: a frozen dataclass whose fields are its keys, named ``KEY`` in a training config."""

    KEY: ClassVar[str]

    def __post_init__(self) -> None:
        check_fields(self, f"{self.KEY}.")

    @classmethod
    def from_config(cls, section: Any) -> Any:
        """The section of a training config's mapping ``section``."""
        return parse_section(cls, section, cls.KEY)

    def as_dict(self) -> dict[str, Any]:
        """The section as the config file has it (its keys that are set)."""
        return {k: v for k, v in asdict(self).items() if v is not None}  # type: ignore[call-overload]


@dataclass(frozen=True)
class ResidualSpec(Section):
    """What a residual policy corrects and by how much (``pps_agents.ppo.residual``)."""

    KEY: ClassVar[str] = "residual"
    policy: str = key("the scripted base: one of the task's scripted policies")
    scale: float = key(
        "the correction's weight: the env's action is ``clip(base + scale * correction, -1, 1)``",
        low=0.0,
        high=1.0,
        low_open=True,
    )


@dataclass(frozen=True)
class PretrainSpec(Section):
    """The behaviour-cloning warm start (``pps_agents.ppo.pretrain``), fitted for ``epochs`` at
    ``learning_rate``: on ``episodes`` of the task's scripted policy ``policy``, collected, or on the
    episodes of the Minari dataset ``dataset`` (``pps-collect``)."""

    KEY: ClassVar[str] = "pretrain"
    #: the key sets of the section: demonstrations collected from a scripted policy, or read from a dataset
    FORMS: ClassVar[tuple[frozenset[str], ...]] = (
        frozenset({"policy", "episodes", "epochs", "learning_rate"}),
        frozenset({"dataset", "epochs", "learning_rate"}),
    )
    epochs: int = key("passes of the fit over the demonstrations", low=1, high=10**4)
    learning_rate: float = key("the fit's Adam learning rate", low=0.0, high=1.0, low_open=True)
    policy: str | None = key("the task's scripted policy whose episodes are collected", default=None)
    episodes: int | None = key("episodes collected from ``policy``", default=None, low=1, high=10**5)
    dataset: str | None = key("a Minari dataset id whose episodes are read instead", default=None)

    def __post_init__(self) -> None:
        given = frozenset(self.as_dict())
        if given not in self.FORMS:
            forms = " or ".join(str(sorted(form)) for form in self.FORMS)
            raise ValueError(f"pretrain must have exactly the keys {forms}, got {sorted(given)}")
        super().__post_init__()
        if self.dataset is not None:
            check_dataset_name(self.dataset)

    @classmethod
    def from_config(cls, section: Any) -> PretrainSpec:
        if not isinstance(section, Mapping) or set(section) - {f.name for f in fields(cls)}:
            forms = " or ".join(str(sorted(form)) for form in cls.FORMS)
            raise ValueError(f"pretrain must be null or a mapping with exactly the keys {forms}, got {section!r}")
        return cls(**section)


@dataclass(frozen=True)
class Curriculum(Section):
    """A success-driven curriculum over the task's uncertainties (as in Factory and IndustReal): training
    starts at difficulty ``start`` and moves up by ``step`` whenever the success rate of the last
    ``window`` training episodes reaches ``success_threshold``; evaluations always run the full task."""

    KEY: ClassVar[str] = "curriculum"
    start: float = key("the difficulty training starts at", low=0.0, high=1.0)
    step: float = key("how much the difficulty rises each time", low=0.0, high=1.0, low_open=True)
    success_threshold: float = key("the success rate that raises it", low=0.0, high=1.0, low_open=True)
    window: int = key("the training episodes the success rate is over", low=1, high=10**5)

"""Observation layouts: named entries with their sizes, bounds and units, and a reader by name."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["ObsEntry", "ObsLayout"]


@dataclass(frozen=True)
class ObsEntry:
    """One named entry of an observation: ``size`` values, each clipped to [``low``, ``high``] in ``unit``,
    starting at index ``start`` of the observation (a layout sets it)."""

    name: str
    size: int
    low: float
    high: float
    unit: str
    start: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.size, int) or self.size < 1:
            raise ValueError(f"observation entry {self.name!r}: size must be a positive integer, got {self.size!r}")
        if not self.low < self.high:
            raise ValueError(f"observation entry {self.name!r}: low must be below high, got [{self.low}, {self.high}]")

    @property
    def slice(self) -> slice:
        """The entry's indices in the observation."""
        return slice(self.start, self.start + self.size)


class ObsLayout(Mapping[str, ObsEntry]):
    """The observation as the concatenation of named entries, in order; a mapping name -> :class:`ObsEntry`.

    ``ObsLayout(entries)`` lays the entries out one after the other (their ``start`` is recomputed);
    :meth:`then` appends more; :meth:`read` reads one entry of an observation by name.
    """

    def __init__(self, entries: Iterable[ObsEntry]) -> None:
        laid: dict[str, ObsEntry] = {}
        start = 0
        for entry in entries:
            if entry.name in laid:
                raise ValueError(f"observation entry {entry.name!r} appears twice in the layout")
            laid[entry.name] = replace(entry, start=start)
            start += entry.size
        self._entries = laid
        self.size = start
        self.low = np.concatenate([np.full(e.size, e.low) for e in laid.values()]).astype(np.float32)
        self.high = np.concatenate([np.full(e.size, e.high) for e in laid.values()]).astype(np.float32)

    def __getitem__(self, name: str) -> ObsEntry:
        if name not in self._entries:
            raise KeyError(f"name must be one of the observation's entries {list(self._entries)}, got {name!r}")
        return self._entries[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __repr__(self) -> str:
        return f"ObsLayout({', '.join(f'{e.name}[{e.size}]' for e in self._entries.values())})"

    def then(self, entries: Iterable[ObsEntry]) -> ObsLayout:
        """This layout followed by ``entries``: its own entries keep their indices."""
        return ObsLayout([*self._entries.values(), *entries])

    def read(self, obs: ArrayLike, name: str) -> NDArray[np.float64]:
        """The values of entry ``name`` in the observation ``obs``, in the entry's unit, as float64; a name
        the layout lacks is a KeyError that lists the names it has."""
        return np.asarray(np.asarray(obs)[self[name].slice], dtype=float)

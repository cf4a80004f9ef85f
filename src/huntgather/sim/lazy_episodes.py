"""The episodes of a batch, each made the first time it is looked at.

A fused batch of thousands of robots runs in a few microseconds per robot, about what building
one Episode object (its metrics, events and time axis) costs in Python. So run_batch returns
this list-like sequence: it holds the batch's arrays and builds episode i on first access (and
keeps it), and it can give every robot's metrics without building any Episode
(`metrics_list`), which is all an evaluation needs.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, MutableSequence
from typing import Any, overload

from huntgather.sim.episode import Episode


class LazyEpisodes(MutableSequence[Episode]):
    """A mutable sequence of episodes, built on demand by index from a batch's arrays.

    Behaves as a list of Episode objects (indexing, slices, iteration, assignment, unpacking,
    equality with lists); only the building is deferred.
    """

    def __init__(
        self, n: int, build: Callable[[int], Episode], metrics: Callable[[int], dict[str, Any]]
    ) -> None:
        """A batch of n episodes: build(i) makes episode i of it, metrics(i) its metrics alone.

        Once every episode is built, build and metrics (and the batch arrays they hold) are let
        go.
        """
        self._slots: list[Episode | int] = list(range(n))
        self._build: Callable[[int], Episode] | None = build
        self._metrics: Callable[[int], dict[str, Any]] | None = metrics
        self._unbuilt = n
        self._release()

    def _release(self) -> None:
        if self._unbuilt == 0:
            self._build = self._metrics = None

    def _recount(self) -> None:
        self._unbuilt = sum(isinstance(s, int) for s in self._slots)
        self._release()

    def _get(self, i: int) -> Episode:
        slot = self._slots[i]
        if isinstance(slot, int):
            assert self._build is not None
            slot = self._build(slot)
            self._slots[i] = slot
            self._unbuilt -= 1
            self._release()
        return slot

    def __len__(self) -> int:
        return len(self._slots)

    @overload
    def __getitem__(self, i: int) -> Episode: ...

    @overload
    def __getitem__(self, i: slice) -> list[Episode]: ...

    def __getitem__(self, i: int | slice) -> Episode | list[Episode]:
        if isinstance(i, slice):
            return [self._get(j) for j in range(*i.indices(len(self)))]
        return self._get(i)

    def __setitem__(self, i: Any, value: Any) -> None:
        self._slots[i] = list(value) if isinstance(i, slice) else value
        self._recount()

    def __delitem__(self, i: int | slice) -> None:
        del self._slots[i]
        self._recount()

    def insert(self, index: int, value: Episode) -> None:
        """Insert an episode before index."""
        self._slots.insert(index, value)

    def __iter__(self) -> Iterator[Episode]:
        return (self._get(i) for i in range(len(self)))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, LazyEpisodes | list):
            return list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]  # mutable, like a list

    def __repr__(self) -> str:
        built = sum(not isinstance(s, int) for s in self._slots)
        return f"<{len(self)} episodes, {built} built>"

    def metrics_list(self) -> list[dict[str, Any]]:
        """Every episode's metrics, in order, without building the episodes not yet built."""
        metrics = self._metrics
        if metrics is None:  # every episode is built
            return [self._get(i).metrics for i in range(len(self))]
        return [metrics(s) if isinstance(s, int) else s.metrics for s in self._slots]

    def extend(self, values: Iterable[Episode]) -> None:
        """Append episodes."""
        self._slots.extend(values)

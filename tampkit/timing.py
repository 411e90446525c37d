"""Wall-clock budgets and per-stage stopwatches."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass


@dataclass(frozen=True)
class Deadline:
    """A point in (monotonic) time after which a run must stop.

    Components receive it in every request and bound their own work with
    :meth:`remaining`; ``Deadline.never()`` is an unbounded one.
    """

    expires_at: float

    @classmethod
    def after(cls, seconds: float) -> Deadline:
        """The deadline ``seconds`` from now."""
        return cls(time.monotonic() + seconds)

    @classmethod
    def never(cls) -> Deadline:
        """A deadline that never expires."""
        return cls(float("inf"))

    def remaining(self) -> float:
        """Seconds left, never negative."""
        return max(0.0, self.expires_at - time.monotonic())

    @property
    def expired(self) -> bool:
        """Whether the time is up."""
        return time.monotonic() >= self.expires_at

    def bounded(self, seconds: float) -> float:
        """The smaller of ``seconds`` and the time left."""
        return min(seconds, self.remaining())


class StageClock:
    """Accumulates the seconds spent in each named stage over a run."""

    def __init__(self) -> None:
        self._seconds: dict[str, float] = {}

    @contextmanager
    def measure(self, stage: str) -> Iterator[None]:
        """Add the time spent inside the ``with`` block to ``stage``."""
        start = time.perf_counter()
        try:
            yield
        finally:
            self._seconds[stage] = self._seconds.get(stage, 0.0) + time.perf_counter() - start

    def seconds(self, stage: str) -> float:
        """The seconds spent in ``stage`` so far (0 if never measured)."""
        return self._seconds.get(stage, 0.0)

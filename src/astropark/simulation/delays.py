"""Loop delays in whole control ticks: the sensing delay (the controller acts on old readings)
and the actuation delay (its commands reach the drives late)."""

from __future__ import annotations

import math
from collections import deque
from typing import Generic, TypeVar

T = TypeVar("T")


def whole_ticks(delay_s: float, period_s: float) -> int:
    """``delay_s`` in whole control periods of ``period_s``, rounded down."""
    return int(math.floor(delay_s / period_s + 1e-9))


class DelayLine(Generic[T]):
    """A delay of ``ticks`` calls: each call takes this tick's value and returns the one given
    ``ticks`` calls before. Until then it returns ``fill`` or, without one, the first value
    given (a sensor that had been reading the start state)."""

    def __init__(self, ticks: int, fill: T | None = None) -> None:
        if ticks < 0:
            raise ValueError(f"ticks must be >= 0, got {ticks}")
        self.ticks = ticks
        self._fill = fill
        self._line: deque[T] = deque([fill] * ticks) if fill is not None else deque()

    def __call__(self, value: T) -> T:
        if self.ticks == 0:
            return value
        self._line.append(value)
        if self._fill is None:
            # not pre-filled: hold the oldest value until the line is full
            return self._line.popleft() if len(self._line) > self.ticks else self._line[0]
        return self._line.popleft()

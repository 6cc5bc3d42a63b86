"""Progress of a long job by stages: a bar in a terminal, plain lines when piped or logged.

A job calls :meth:`Stages.stage` when a stage starts (its name, its count of work items and how
many of them are reused from a cache; it ends the stage before), :meth:`Stages.advance` as items
finish, and :meth:`Stages.close` when the job is done. :class:`PlainStages` prints a line at each stage's start,
at every tenth of it with the rate and an estimate of the time left, and at its end with its
time; :class:`RichStages` draws the same as a rich progress bar; :class:`SilentStages` says
nothing. :func:`stages_for` picks the bar for a terminal and the lines otherwise.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import IO, TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from rich.progress import TaskID


class Stages(Protocol):
    """What a staged job reports (see the module docstring)."""

    def stage(self, name: str, total: int, *, reused: int = 0, unit: str = "runs") -> None: ...

    def advance(self, n: int = 1) -> None: ...

    def close(self) -> None: ...


class SilentStages:
    """No output."""

    def stage(self, name: str, total: int, *, reused: int = 0, unit: str = "runs") -> None:
        pass

    def advance(self, n: int = 1) -> None:
        pass

    def close(self) -> None:
        pass


class PlainStages:
    """Plain lines on ``stream`` (default stderr): fit for a pipe or a log file."""

    def __init__(self, stream: IO[str] | None = None, *, clock: Callable[[], float] = time.perf_counter) -> None:
        self._stream = stream
        self._clock = clock
        self._name = ""
        self._total = self._done = self._reused = 0
        self._unit = "runs"
        self._t0 = clock()
        self._next_mark = 0
        self._count = 0

    def _print(self, text: str) -> None:
        print(f"astropark: {text}", file=self._stream or sys.stderr, flush=True)

    def stage(self, name: str, total: int, *, reused: int = 0, unit: str = "runs") -> None:
        self._end_stage()
        self._count += 1
        self._name, self._total, self._reused, self._unit = name, total, reused, unit
        self._done, self._t0 = reused, self._clock()
        self._next_mark = reused + max(1, total // 10)
        reuse = f", {reused} reused from the cache" if reused else ""
        self._print(f"[{self._count}] {name}: {total} {unit}{reuse}")

    def advance(self, n: int = 1) -> None:
        if not self._name:
            return
        self._done += n
        if self._done >= self._next_mark and self._done < self._total:
            self._next_mark = self._done + max(1, self._total // 10)
            ran = self._done - self._reused
            elapsed = self._clock() - self._t0
            left = (self._total - self._done) * elapsed / ran if ran > 0 else float("nan")
            self._print(f"    {self._name}: {self._done}/{self._total} {self._unit}, about {left:.0f} s left")

    def _end_stage(self) -> None:
        if self._name:
            self._print(f"    {self._name}: done in {self._clock() - self._t0:.1f} s")
            self._name = ""

    def close(self) -> None:
        self._end_stage()


class RichStages:
    """A rich progress bar per stage on stderr (for a terminal)."""

    def __init__(self) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

        self._progress = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[unit]}{task.fields[reused]}"),
            TimeRemainingColumn(),
            console=Console(stderr=True),
        )
        self._task: TaskID | None = None
        self._progress.start()

    def stage(self, name: str, total: int, *, reused: int = 0, unit: str = "runs") -> None:
        self._finish_task()
        note = f" ({reused} reused)" if reused else ""
        self._task = self._progress.add_task(name, total=max(total, 1), completed=reused, unit=unit, reused=note)

    def advance(self, n: int = 1) -> None:
        if self._task is not None:
            self._progress.advance(self._task, n)

    def _finish_task(self) -> None:
        if self._task is not None:
            task = self._progress.tasks[-1]
            self._progress.update(self._task, completed=task.total)
            self._task = None

    def close(self) -> None:
        self._finish_task()
        self._progress.stop()


def stages_for(stream: IO[str] | None = None) -> Stages:
    """A bar when ``stream`` (default stderr) is a terminal, else plain lines."""
    out = stream or sys.stderr
    return RichStages() if out.isatty() else PlainStages(out)

"""Progress on stderr for long work: a live bar on a terminal, plain lines in logs, or nothing."""

from __future__ import annotations

import sys
import time
from collections import Counter
from types import TracebackType

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

MODES = ("auto", "always", "never")


class Reporter:
    """Counts finished items by verdict and shows done/total, rate, ETA and the counts.

    ``mode`` is ``auto`` (a bar when stderr is a terminal and there is more
    than one item), ``always`` (a bar on a terminal, one line per item
    otherwise) or ``never``.
    """

    def __init__(self, total: int, description: str, mode: str = "auto") -> None:
        self.total = total
        self.description = description
        self.counts: Counter[str] = Counter()
        self.done = 0
        self._start = time.perf_counter()
        terminal = sys.stderr.isatty()
        self._bar: Progress | None = None
        self._lines = False
        if mode == "always" or (mode == "auto" and total > 1):
            if terminal:
                self._bar = Progress(
                    TextColumn("[bold]{task.description}"),
                    BarColumn(),
                    MofNCompleteColumn(),
                    TextColumn("{task.fields[rate]}"),
                    TimeElapsedColumn(),
                    TextColumn("eta"),
                    TimeRemainingColumn(),
                    TextColumn("{task.fields[counts]}"),
                    console=Console(stderr=True),
                    transient=True,
                )
            elif mode == "always":
                self._lines = True
        self._task: TaskID | None = None

    def __enter__(self) -> Reporter:
        if self._bar is not None:
            self._bar.start()
            self._task = self._bar.add_task(self.description, total=self.total, rate="", counts="")
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self._bar is not None:
            self._bar.stop()

    def counts_text(self) -> str:
        """The counts per verdict so far, e.g. ``certified 12 refuted 1``."""
        return " ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))

    def finished(self, item: object, verdict: str) -> None:
        """Record one finished item and its verdict."""
        self.done += 1
        self.counts[verdict] += 1
        elapsed = time.perf_counter() - self._start
        rate = f"{self.done / elapsed:.1f}/s" if elapsed > 0 else ""
        if self._bar is not None and self._task is not None:
            self._bar.update(self._task, advance=1, rate=rate, counts=self.counts_text())
        elif self._lines:
            left = self.total - self.done
            eta = f", eta {_clock(left * elapsed / self.done)}" if left and elapsed > 0 else ""
            print(
                f"[{self.done}/{self.total}] {self.description} {item}: {verdict} ({rate}{eta}; {self.counts_text()})",
                file=sys.stderr,
                flush=True,
            )


def _clock(seconds: float) -> str:
    """h:mm:ss, as the bar shows it."""
    whole = round(seconds)
    return f"{whole // 3600}:{whole // 60 % 60:02d}:{whole % 60:02d}"

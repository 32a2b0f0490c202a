"""Progress on stderr for long work: a live bar on a terminal, periodic plain lines in logs, or nothing; the time
left weighted by each remaining item's expected cost (a valence costs more the larger it is)."""

from __future__ import annotations

import sys
import time
from collections import Counter
from collections.abc import Callable, Sequence
from types import TracebackType
from typing import TYPE_CHECKING, Any

from rigsub.ui.output import console, escapes_allowed, is_terminal, quiet

if TYPE_CHECKING:
    from rich.progress import Progress, TaskID

MODES = ("auto", "always", "never")
INTERVAL = 10.0
"""Seconds between two plain progress lines of ``--progress auto`` when stderr is not a terminal."""


class CostModel:
    """The expected cost of an item of size n (a valence) as a + b·n, fitted by least squares to the (size,
    seconds) of the items done; by n alone until two sizes are known, uniform when cost does not grow with n.
    Only an estimate for the time left: it decides nothing."""

    def __init__(self) -> None:
        self.samples: list[tuple[int, float]] = []

    def add(self, size: int, seconds: float) -> None:
        """Record one finished item's size and seconds."""
        self.samples.append((size, max(seconds, 0.0)))

    def coefficients(self) -> tuple[float, float]:
        """(a, b) of cost(n) = a + b·n, with a >= 0 and b >= 0 (not both 0)."""
        sizes = [n for n, _ in self.samples]
        if len(set(sizes)) < 2:
            return 0.0, 1.0
        mean_n = sum(sizes) / len(sizes)
        mean_t = sum(t for _, t in self.samples) / len(sizes)
        spread = sum((n - mean_n) ** 2 for n in sizes)
        slope = sum((n - mean_n) * (t - mean_t) for n, t in self.samples) / spread
        if slope <= 0:
            return 1.0, 0.0
        return max(mean_t - slope * mean_n, 0.0), slope

    def cost(self, sizes: Sequence[int]) -> float:
        """The expected total cost of items of these sizes, in the model's units."""
        a, b = self.coefficients()
        return sum(a + b * n for n in sizes)


class Reporter:
    """Counts finished items by verdict and shows done/total, elapsed time, the time left and the counts.

    ``sizes`` are the expected-cost sizes of the items (their valences; an int: that many items of one size).
    ``mode`` is ``auto`` (more than one item: a bar when stderr is a terminal, unless ``--color never``, else a
    plain line every ``INTERVAL`` seconds), ``always`` (a bar on a terminal, one line per item otherwise) or
    ``never``; ``--quiet`` silences it. The time left is elapsed × cost(remaining) / cost(done) under the fitted
    CostModel, so that a sweep that does its largest valences first does not overestimate the small ones left.
    """

    def __init__(
        self,
        sizes: Sequence[int] | int,
        description: str,
        mode: str = "auto",
        unit: str = "valences",
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        self.left: Counter[int] = Counter([1] * sizes if isinstance(sizes, int) else sizes)
        self.total = sum(self.left.values())
        self.description = description
        self.unit = unit
        self.counts: Counter[str] = Counter()
        self.done = 0
        self.model = CostModel()
        self._done_sizes: list[int] = []
        self._clock = clock
        self._start = self._last_finish = self._last_line = clock()
        self._bar: Progress | None = None
        self._task: TaskID | None = None
        self._each = self._periodic = False
        self._printed = False
        shown = mode == "always" or (mode == "auto" and self.total > 1)
        if shown and not quiet():
            if is_terminal(sys.stderr) and escapes_allowed():
                self._bar = _bar()
            elif mode == "always":
                self._each = True
            else:
                self._periodic = True

    def __enter__(self) -> Reporter:
        if self._bar is not None:
            self._bar.start()
            self._task = self._bar.add_task(self.description, total=self.total, eta="", counts="")
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self._bar is not None:
            self._bar.stop()
        elif self._periodic and self._printed and exc_type is None:
            self._line()

    def counts_text(self) -> str:
        """The counts per verdict so far, e.g. ``certified 12 refuted 1``."""
        return " ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))

    def seconds_left(self) -> float | None:
        """The expected seconds left (None before the first item is done, 0 when none is left)."""
        if not self.done:
            return None
        left = list(self.left.elements())
        if not left:
            return 0.0
        done = self.model.cost(self._done_sizes)
        return (self._clock() - self._start) * self.model.cost(left) / done if done > 0 else None

    def finished(self, item: object, verdict: str, size: int | None = None, seconds: float | None = None) -> None:
        """Record one finished item, its verdict, its size (default: one of the sizes left, the smallest) and the
        seconds it took (default: the time since the previous item finished, right for one item at a time)."""
        now = self._clock()
        if size is None or self.left[size] <= 0:
            size = min(self.left) if self.left else 1
        self.left[size] -= 1
        if self.left[size] <= 0:
            del self.left[size]
        self.model.add(size, now - self._last_finish if seconds is None else seconds)
        self._done_sizes.append(size)
        self._last_finish = now
        self.done += 1
        self.counts[verdict] += 1
        if self._bar is not None and self._task is not None:
            remaining = self.seconds_left()
            shown = f"~{_clock(remaining)} left" if remaining else ""
            self._bar.update(self._task, advance=1, eta=shown, counts=self.counts_text())
        elif self._each:
            left = self.seconds_left()
            elapsed = now - self._start
            rate = f"{self.done / elapsed:.1f}/s" if elapsed > 0 else ""
            eta = f", eta {_clock(left)}" if left else ""
            print(
                f"[{self.done}/{self.total}] {self.description} {item}: {verdict} ({rate}{eta}; {self.counts_text()})",
                file=sys.stderr,
                flush=True,
            )
        elif self._periodic and now - self._last_line >= INTERVAL and self.done < self.total:
            self._line()

    def _line(self) -> None:
        """One plain line: 'sweep loop: 120/598 valences, 40 s elapsed, ~150 s left (certified 120)'."""
        now = self._clock()
        left = self.seconds_left()
        eta = f", ~{_seconds(left)} left" if left else ""
        print(
            f"{self.description}: {self.done}/{self.total} {self.unit}, {_seconds(now - self._start)} elapsed{eta} "
            f"({self.counts_text()})",
            file=sys.stderr,
            flush=True,
        )
        self._last_line, self._printed = now, True


def _bar() -> Progress:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    columns: list[Any] = [
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("{task.fields[eta]}"),
        TextColumn("{task.fields[counts]}"),
    ]
    return Progress(*columns, console=console(stderr=True), transient=True)


def _clock(seconds: float) -> str:
    """h:mm:ss, as the bar shows it."""
    whole = round(seconds)
    return f"{whole // 3600}:{whole // 60 % 60:02d}:{whole % 60:02d}"


def _seconds(seconds: float) -> str:
    """'40 s', '12 min 5 s', '2 h 3 min': for a log line."""
    whole = round(seconds)
    if whole < 60:
        return f"{whole} s"
    if whole < 3600:
        return f"{whole // 60} min {whole % 60} s"
    return f"{whole // 3600} h {whole // 60 % 60} min"

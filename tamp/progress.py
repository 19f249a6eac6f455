"""Progress of a long solve on stderr: one updating line on a terminal, plain lines otherwise."""
from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Throttled reports of iteration, facts, stream calls, best cost and elapsed time."""

    def __init__(self, enabled: bool, stream: TextIO | None = None, every: float | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.every = every if every is not None else (0.1 if self.tty else 2.0)
        self.start = time.perf_counter()
        self.last = self.start
        self.shown = False

    def update(self, iteration: int, facts: int, calls: int, best: float | None = None,
               force: bool = False) -> None:
        """A solve's progress: iteration, facts, stream calls, best cost, elapsed time."""
        cost = "-" if best is None else f"{best:g}"
        self.show(f"tamp: iteration {iteration}, {facts} facts, {calls} stream calls, best cost {cost}, "
                  f"{time.perf_counter() - self.start:.1f}s", force)

    def show(self, line: str, force: bool = False) -> None:
        """Report ``line`` (throttled unless ``force``)."""
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self.last < self.every:
            return
        self.last = now
        self.write(line)

    def write(self, line: str) -> None:
        if self.tty:
            self.stream.write("\r" + line + "\x1b[K")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """End the updating line (a terminal gets its newline back)."""
        if self.enabled and self.tty and self.shown:
            self.stream.write("\n")
            self.stream.flush()

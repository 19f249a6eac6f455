"""Where a solve's time goes: one clock per phase, nested phases paused while an inner one runs.

A :class:`Timers` belongs to one solve (its :class:`~tamp.algorithms.runtime.StreamRuntime`);
``stats`` report each phase's seconds, and ``other_time`` is what no phase claimed, so the
parts add up to ``total_time``.
"""
from __future__ import annotations

import time
from contextlib import contextmanager
from typing import Iterator

#: the phases, in the order the statistics list them
PHASES = ("ground", "search", "closure", "sample", "validate")


class Timers:
    """Seconds per phase; time inside a nested phase counts for the inner phase only."""

    def __init__(self) -> None:
        self.start = time.perf_counter()
        self.totals = {p: 0.0 for p in PHASES}
        self._stack: list[list] = []  # [phase, started]

    @contextmanager
    def phase(self, name: str) -> Iterator[None]:
        now = time.perf_counter()
        if self._stack:
            outer = self._stack[-1]
            self.totals[outer[0]] += now - outer[1]
        self._stack.append([name, now])
        try:
            yield
        finally:
            now = time.perf_counter()
            self.totals[name] += now - self._stack.pop()[1]
            if self._stack:
                self._stack[-1][1] = now

    def stats(self) -> dict[str, float]:
        """``PHASE_time`` for each phase, ``other_time`` and ``total_time`` (seconds)."""
        total = time.perf_counter() - self.start
        out = {f"{p}_time": round(t, 6) for p, t in self.totals.items()}
        out["other_time"] = round(max(0.0, total - sum(self.totals.values())), 6)
        out["total_time"] = round(total, 6)
        return out

"""Search budgets: time and expansions, checked by the search loops."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Budget:
    """Limits for one search. ``max_time`` in seconds (wall clock), ``max_expansions`` in states."""

    max_time: float = math.inf
    max_expansions: int | float = math.inf
    start: float = field(default_factory=time.perf_counter)
    max_evaluations: int | float = math.inf  # heuristic evaluations

    @property
    def deadline(self) -> float:
        return self.start + self.max_time

    def remaining(self) -> float:
        return self.deadline - time.perf_counter()

    def exhausted(self, expansions: int = 0, evaluations: int = 0) -> bool:
        return (expansions >= self.max_expansions or evaluations >= self.max_evaluations
                or time.perf_counter() >= self.deadline)

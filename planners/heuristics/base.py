"""The heuristic interface and the simple heuristics (blind, goal count)."""
from __future__ import annotations

import math
from typing import Protocol

from tamp.planners.task import GroundTask

INF = math.inf


class Heuristic(Protocol):
    """Estimates the cost to the goal; ``math.inf`` marks a dead end.

    ``evaluate`` returns the estimate and the preferred operators (indices into
    ``task.operators``; empty for heuristics that have none).
    """

    name: str

    def evaluate(self, state: int, preferred: bool = False) -> tuple[float, tuple[int, ...]]: ...


class Blind:
    """0 in goal states, else the cheapest action cost."""

    name = "blind"

    def __init__(self, task: GroundTask) -> None:
        self.task = task
        self.min_cost = min((o.cost for o in task.operators), default=0.0)

    def evaluate(self, state: int, preferred: bool = False) -> tuple[float, tuple[int, ...]]:
        return (0.0 if self.task.is_goal(state) else self.min_cost), ()


class GoalCount:
    """The number of goal literals not yet satisfied."""

    name = "goalcount"

    def __init__(self, task: GroundTask) -> None:
        self.task = task

    def evaluate(self, state: int, preferred: bool = False) -> tuple[float, tuple[int, ...]]:
        t = self.task
        missing = (t.goal_pos_mask & ~state).bit_count() + (t.goal_neg_mask & state).bit_count()
        return float(missing), ()

"""Searches and heuristics, chosen by name."""
from __future__ import annotations

import math
from typing import Callable

from tamp.planners.budget import Budget
from tamp.planners.heuristics.base import Blind, GoalCount, Heuristic
from tamp.planners.heuristics.relaxed import HAdd, HFF, HMax
from tamp.planners.result import SearchResult
from tamp.planners.search.eager import eager_search
from tamp.planners.search.lazy import lazy_search
from tamp.planners.successors import StateVectors, SuccessorGenerator
from tamp.planners.task import GroundTask

HEURISTICS: dict[str, Callable[..., Heuristic]] = {
    "blind": Blind,
    "goalcount": GoalCount,
    "hmax": HMax,
    "hadd": HAdd,
    "hff": HFF,
}

#: name -> (search kind, default weight, description)
SEARCHES: dict[str, tuple[str, float, str]] = {
    "lazy": ("lazy", math.inf, "lazy greedy best-first search with preferred operators (default)"),
    "eager": ("eager", 2.0, "eager weighted A* (set --weight; default 2)"),
    "astar": ("eager", 1.0, "A* (eager, weight 1)"),
    "gbfs": ("eager", math.inf, "greedy best-first search (eager, weight inf)"),
    "ucs": ("eager", 0.0, "uniform-cost search (weight 0, no heuristic)"),
    "lazy-wastar": ("lazy", 2.0, "lazy weighted A* with preferred operators (set --weight)"),
}

DEFAULT_SEARCH = "lazy"
DEFAULT_HEURISTIC = "hff"


def make_heuristic(name: str, task: GroundTask, cost_type: str = "normal",
                   vectors: StateVectors | None = None) -> Heuristic:
    """The heuristic called ``name`` for ``task``; raises KeyError on an unknown name."""
    factory = HEURISTICS[name]
    if name in ("hmax", "hadd", "hff"):
        return factory(task, cost_type=cost_type, vectors=vectors)
    return factory(task)


def search_weight(search: str, weight: float | None = None) -> float:
    """The heuristic weight the named search runs with: ``weight``, or the search's default."""
    return SEARCHES[search][1] if weight is None else weight


def run_search(task: GroundTask, search: str = DEFAULT_SEARCH, heuristic: str = DEFAULT_HEURISTIC,
               weight: float | None = None, budget: Budget | None = None) -> SearchResult:
    """Search ``task`` with the named search and heuristic within ``budget``."""
    kind = SEARCHES[search][0]
    w = search_weight(search, weight)
    budget = budget or Budget()
    vectors = StateVectors(len(task.facts))
    succ = SuccessorGenerator(task, vectors)
    # greedy searches ignore g: a unit-cost-plus-one heuristic guides them best on costed tasks
    cost_type = "normal" if not math.isinf(w) or task.unit_cost else "plusone"
    h = make_heuristic(heuristic, task, cost_type, vectors)
    if kind == "lazy":
        return lazy_search(task, h, budget, weight=w, preferred=True, successors=succ)
    return eager_search(task, h, budget, weight=w, successors=succ)

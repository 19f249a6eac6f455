"""Eager weighted A*: f = g + w * h, evaluating states when they are generated.

``weight=1`` is A*, ``weight=0`` uniform-cost search, ``weight=inf`` greedy
best-first search. Ties on f are broken by lower h, then first in, first out.
(Preferred operators are used by the lazy search, ``lazy.py``.)
"""
from __future__ import annotations

import heapq
import math
import time
from itertools import count

from tamp.planners.budget import Budget
from tamp.planners.heuristics.base import Heuristic
from tamp.planners.result import SearchResult, SearchStats, SearchStatus
from tamp.planners.search.space import SearchSpace, plan_cost
from tamp.planners.successors import SuccessorGenerator
from tamp.planners.task import GroundTask


def eager_search(task: GroundTask, heuristic: Heuristic, budget: Budget, weight: float = 1.0,
                 successors: SuccessorGenerator | None = None) -> SearchResult:
    """Weighted A* over ``task``; returns a solved, unsolvable or timeout result."""
    start = time.perf_counter()
    stats = SearchStats()
    succ = successors or SuccessorGenerator(task)
    ops = task.operators
    greedy = math.isinf(weight)
    uniform = weight == 0
    space = SearchSpace()
    tie = count()

    def key(g: float, h: float) -> tuple[float, float, int]:
        if greedy:
            return (h, g, next(tie))
        return (g + weight * h, h, next(tie))

    init = task.initial_state()
    h0 = 0.0 if uniform else heuristic.evaluate(init)[0]
    stats.evaluated += 1
    space.add(init, 0.0, None, -1)
    if h0 == math.inf:
        stats.dead_ends += 1
        stats.time = time.perf_counter() - start
        return SearchResult(SearchStatus.UNSOLVABLE, None, None, stats)
    open_list = [(key(0.0, h0), init)]
    closed: set[int] = set()
    while open_list:
        if budget.exhausted(stats.expanded, stats.evaluated):
            stats.time = time.perf_counter() - start
            return SearchResult(SearchStatus.TIMEOUT, None, None, stats)
        (_, h, _), state = heapq.heappop(open_list)
        if state in closed:
            continue
        g = space.g(state)
        if task.is_goal(state):
            plan = space.plan_to(state)
            stats.time = time.perf_counter() - start
            return SearchResult(SearchStatus.SOLVED, plan, plan_cost(task, plan), stats)
        closed.add(state)
        stats.expanded += 1
        for i in succ.applicable(state):
            op = ops[i]
            child = task.successor(state, op)
            stats.generated += 1
            cg = g + op.cost
            if child in space:
                if cg >= space.g(child) or greedy:
                    continue
                if child in closed:
                    closed.discard(child)
                    stats.reopened += 1
                space.add(child, cg, state, i)
                ch = 0.0 if uniform else heuristic.evaluate(child)[0]
            else:
                space.add(child, cg, state, i)
                ch = 0.0 if uniform else heuristic.evaluate(child)[0]
            stats.evaluated += 1
            if ch == math.inf:
                stats.dead_ends += 1
                continue
            heapq.heappush(open_list, (key(cg, ch), child))
    stats.time = time.perf_counter() - start
    return SearchResult(SearchStatus.UNSOLVABLE, None, None, stats)

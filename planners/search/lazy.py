"""Lazy best-first search with preferred operators (deferred evaluation).

Successors are queued with their parent's heuristic value and evaluated only
when taken from the queue. Successors reached by a preferred operator also go
to a preferred queue, which is taken from in alternation with the other one
and boosted whenever the search makes progress (a new best h), as in Fast
Downward's lazy greedy search. With a finite ``weight`` the key is g + w*h.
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

BOOST = 1000


def lazy_search(task: GroundTask, heuristic: Heuristic, budget: Budget, weight: float = math.inf,
                preferred: bool = True, successors: SuccessorGenerator | None = None) -> SearchResult:
    """Lazy best-first search; complete on finite tasks (every state is eventually expanded)."""
    start = time.perf_counter()
    stats = SearchStats()
    succ = successors or SuccessorGenerator(task)
    ops = task.operators
    greedy = math.isinf(weight)
    space = SearchSpace()
    tie = count()
    queues: list[list] = [[], []]  # 0: all successors, 1: preferred successors
    priority = [0, 0]
    best_h = math.inf

    def key(g: float, h: float) -> tuple[float, int]:
        return (h if greedy else g + weight * h, next(tie))

    init = task.initial_state()
    space.add(init, 0.0, None, -1)
    state: int | None = init
    while True:
        if state is not None:
            if budget.exhausted(stats.expanded, stats.evaluated):
                stats.time = time.perf_counter() - start
                return SearchResult(SearchStatus.TIMEOUT, None, None, stats)
            h, pref = heuristic.evaluate(state, preferred)
            stats.evaluated += 1
            if h != math.inf:
                if task.is_goal(state):
                    plan = space.plan_to(state)
                    stats.time = time.perf_counter() - start
                    return SearchResult(SearchStatus.SOLVED, plan, plan_cost(task, plan), stats)
                if h < best_h:
                    best_h = h
                    priority[1] -= BOOST
                stats.expanded += 1
                g = space.g(state)
                prefs = set(pref) if preferred else ()
                for i in succ.applicable(state):
                    k = key(g + ops[i].cost, h)
                    heapq.heappush(queues[0], (k, state, i))
                    if i in prefs:
                        heapq.heappush(queues[1], (k, state, i))
            else:
                stats.dead_ends += 1
        state = None
        # take the next unseen successor
        while state is None:
            candidates = [q for q in (0, 1) if queues[q]]
            if not candidates:
                stats.time = time.perf_counter() - start
                return SearchResult(SearchStatus.UNSOLVABLE, None, None, stats)
            q = min(candidates, key=lambda c: (priority[c], -c))
            priority[q] += 1
            _, parent, i = heapq.heappop(queues[q])
            op = ops[i]
            child = task.successor(parent, op)
            stats.generated += 1
            cg = space.g(parent) + op.cost
            if child in space:
                if greedy or cg >= space.g(child):
                    continue
                stats.reopened += 1
            space.add(child, cg, parent, i)
            state = child

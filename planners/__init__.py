"""Task-planning search and heuristics over a grounded task (installed as ``tamp.planners``).

This package depends on nothing else in tamp: it takes a :class:`GroundTask`
over integer fact ids and returns a :class:`SearchResult`.
"""
from tamp.planners.budget import Budget
from tamp.planners.registry import (DEFAULT_HEURISTIC, DEFAULT_SEARCH, HEURISTICS, SEARCHES, make_heuristic, run_search,
                                    search_weight)
from tamp.planners.result import SearchResult, SearchStats, SearchStatus
from tamp.planners.task import AxiomRule, CondEffect, GroundTask, Operator

__all__ = [
    "AxiomRule", "Budget", "CondEffect", "DEFAULT_HEURISTIC", "DEFAULT_SEARCH", "GroundTask", "HEURISTICS",
    "Operator", "SEARCHES", "SearchResult", "SearchStats", "SearchStatus", "make_heuristic", "run_search",
    "search_weight",
]

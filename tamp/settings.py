"""One settings object for every solve, TAMP or classical: algorithm, task planner and budgets."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

from tamp.errors import TampError
from tamp.planners import DEFAULT_HEURISTIC, DEFAULT_SEARCH, HEURISTICS, SEARCHES

ALGORITHMS = ("adaptive", "focused", "incremental")
ISOLATION_MODES = ("auto", "process", "none")
TIMEOUT_SLACK = 0.5  # seconds past max_time a stream call may run before it is stopped


@dataclass(frozen=True)
class Settings:
    """How to solve, for :func:`tamp.solve` and :func:`tamp.planning.plan_pddl` alike.

    Budgets: ``max_time`` (s, wall clock), ``max_expansions`` (search states expanded, summed
    over every search of a solve), ``max_iterations`` and ``max_stream_calls`` (TAMP only),
    ``max_facts`` and ``max_instances`` (TAMP only). ``validate`` checks a plan with the
    independent validator (classical) or problem.py's replay hook (TAMP, in the CLI).
    """

    algorithm: str = "adaptive"
    search: str = DEFAULT_SEARCH
    heuristic: str = DEFAULT_HEURISTIC
    weight: float | None = None
    max_time: float = math.inf
    max_expansions: float = math.inf
    max_iterations: float = math.inf
    max_stream_calls: float = math.inf
    strict: bool = False
    seed: int | None = None
    stream_timeout: float = math.inf
    """Seconds one stream call may take before it is stopped (and counted as a failed sample).
    Every call is also stopped at the end of ``max_time`` (plus :data:`TIMEOUT_SLACK`)."""
    max_facts: float = math.inf
    max_instances: float = math.inf
    progress: bool = False
    """Report progress on stderr (one updating line on a terminal, plain lines otherwise)."""
    validate: bool = True
    improve: float = 20000
    """TAMP only: once a plan over real values is found, a weighted A* (w = 2) may expand this
    many states of the same real task for a cheaper one, and at most max(2000, 20 x the first
    search's expansions) (0: return the first plan found). The first search is greedy; this one
    weighs what the plan costs. Counted, not timed."""
    isolation: str = "auto"
    """Where stream calls run: ``auto`` (in this process; a stream that ignored an interruption runs
    in a worker process from then on), ``process`` (all in a worker process, killed when a call
    runs past its limit: a budget that holds against any stream, at the cost of pickling every
    call's inputs and outputs) or ``none`` (always in this process). See isolation.py."""

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise TampError(f"unknown algorithm '{self.algorithm}'", expected="one of " + ", ".join(ALGORITHMS))
        if self.search not in SEARCHES:
            raise TampError(f"unknown search '{self.search}'", expected="one of " + ", ".join(SEARCHES))
        if self.heuristic not in HEURISTICS:
            raise TampError(f"unknown heuristic '{self.heuristic}'", expected="one of " + ", ".join(HEURISTICS))
        if self.isolation not in ISOLATION_MODES:
            raise TampError(f"unknown isolation '{self.isolation}'", expected="one of " + ", ".join(ISOLATION_MODES))
        for name in ("improve", "max_time", "max_expansions", "max_iterations", "max_stream_calls", "stream_timeout", "max_facts",
                     "max_instances"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or math.isnan(value) or value < 0:
                raise TampError(f"{name} must be a number >= 0, got {value!r}")
        if self.weight is not None and (math.isnan(self.weight) or self.weight < 0):
            raise TampError(f"weight must be >= 0 (or inf), got {self.weight}")

    def with_(self, **changes: Any) -> "Settings":
        """A copy with ``changes`` applied (validated again); an unknown name is a TampError."""
        unknown = sorted(set(changes) - {f.name for f in fields(self)})
        if unknown:
            raise TampError(f"unknown option(s): {', '.join(unknown)}",
                            expected="one of " + ", ".join(f.name for f in fields(self)))
        return replace(self, **changes)

    @classmethod
    def of(cls, settings: "Settings | None", **changes: Any) -> "Settings":
        """``settings`` (default: the defaults) with ``changes`` applied."""
        base = settings or cls()
        return base.with_(**changes) if changes else base

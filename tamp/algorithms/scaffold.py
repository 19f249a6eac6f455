"""What every stream algorithm shares: the solve's budget, its statistics and the guarded run.

One :class:`SolveBudget` per solve holds the deadline and the work done (iterations, search
expansions); every algorithm asks it what is left and why it ran out, so a budget in
:class:`~tamp.settings.Settings` means the same in each. :func:`guarded` runs an algorithm's
loop under the whole-solve time limit and turns every way of stopping early into a
:class:`~tamp.solution.Solution` with an honest status.
"""
from __future__ import annotations

import math
import time
from typing import Any, Callable

from tamp.algorithms.interrupt import SolveTimeout, StreamTimeout, ctrl_c_escalates, time_limit
from tamp.algorithms.runtime import BrokenStreams, StreamRuntime, broken_streams
from tamp.algorithms.task import plan_certificate
from tamp.planners import Budget
from tamp.settings import TIMEOUT_SLACK, Settings
from tamp.solution import Solution
from tamp.status import Status
from tamp.watchdog import hard_stop


class OutOfBudget(Exception):
    """The budget ran out while new values were being evaluated: the solve ends with 'timeout'."""


class SolveBudget:
    """The budget of one solve: time from its start, iterations, stream calls, search
    expansions (summed over all searches), facts and stream instances."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.start = time.perf_counter()
        self.deadline = self.start + settings.max_time
        self.iterations = 0
        self.expanded = 0

    def time_left(self) -> bool:
        return time.perf_counter() < self.deadline

    def calls_left(self, runtime: StreamRuntime) -> bool:
        """Time and stream calls both left: another stream call may be made."""
        return self.time_left() and runtime.total_calls < self.settings.max_stream_calls

    def search_budget(self, cap: float = math.inf) -> Budget:
        """What one search may use: the time and the expansions left (at most ``cap`` of them)."""
        return Budget(max_time=max(0.0, self.deadline - time.perf_counter()),
                      max_expansions=min(cap, max(0, self.settings.max_expansions - self.expanded)))

    def searched(self, expanded: int) -> None:
        self.expanded += expanded

    def exceeded(self, runtime: StreamRuntime) -> str | None:
        """Which budget has run out ('iterations', 'time', ...), or None. Raises
        :class:`BrokenStreams` if a stream failed on every one of its first calls."""
        broken = broken_streams(runtime)
        if broken:
            raise BrokenStreams(broken)
        s = self.settings
        checks = (("iterations", self.iterations >= s.max_iterations),
                  ("expansions", self.expanded >= s.max_expansions),
                  ("time", not self.time_left()),
                  ("stream calls", runtime.total_calls >= s.max_stream_calls),
                  ("facts", len(runtime.facts) >= s.max_facts),
                  ("stream instances", len(runtime.instances) >= s.max_instances))
        return next((name for name, out in checks if out), None)

    def search_stopped(self) -> str:
        """Why a search that ran out of budget stopped: its expansions or the time."""
        return "expansions" if self.expanded >= self.settings.max_expansions else "time"


def common_stats(settings: Settings, budget: SolveBudget, runtime: StreamRuntime, search_calls: int) -> dict[str, Any]:
    """The statistics every algorithm reports (its own counts are added to these)."""
    return {"algorithm": settings.algorithm, "search": settings.search, "heuristic": settings.heuristic,
            "weight": settings.weight, "iterations": budget.iterations, "facts": len(runtime.facts),
            "objects": len(runtime.table), "instances": len(runtime.instances),
            "stream_calls": runtime.total_calls, "streams": runtime.stream_stats(),
            "search_calls": search_calls, "expanded": budget.expanded, "isolation": runtime.isolation.stats(),
            **runtime.timers.stats()}


def late_allowance(max_time: float) -> float:
    """Seconds a solve whose time is up may still spend to hand in a plan it found: at most
    :data:`TIMEOUT_SLACK`, and what is left between the solve's own limit (``max_time`` plus
    twice that slack) and the watchdog's hard stop, less 0.2 s to report (0.05 s at least)."""
    left = hard_stop(max_time) - (max_time + 2 * TIMEOUT_SLACK) - 0.2
    return min(TIMEOUT_SLACK, max(0.05, left))


def certificate_of(ops: tuple, runtime: StreamRuntime, problem: Any) -> tuple:
    """The certificate of the plan ``ops`` found over ``problem`` (:func:`plan_certificate`),
    timed as validation."""
    with runtime.timers.phase("validate"):
        return plan_certificate(ops, runtime, problem)


def certify_late(ops: tuple, runtime: StreamRuntime, problem: Any, max_time: float) -> tuple[tuple, str]:
    """:func:`certificate_of` for a plan found before the solve stopped, computed within
    :func:`late_allowance`, and a note for the message: ``((), "; its certificate was not
    computed (out of time)")`` if that is not enough. A plan found is never lost to its
    certificate: on PDDLStream's ``continuous_tamp/strips_domain.pddl`` the lifted validator once
    took longer to certify a plan than the budget, and the incremental algorithm, computing it
    again with no limit, held the process until the watchdog killed it, the plan lost; the
    optimistic algorithms, stopped while certifying their first plan, reported a timeout."""
    try:
        with time_limit(late_allowance(max_time), SolveTimeout):
            return certificate_of(ops, runtime, problem), ""
    except SolveTimeout:
        return (), "; its certificate was not computed (out of time)"


def cut_short(why: str) -> str:
    """The message of a plan found and returned because the solve stopped (``why``: the reason the
    solve gives, of which only the first clause, why it stopped, is kept) while a cheaper plan was
    looked for: a plan found is never lost."""
    return f"the search for a cheaper plan than this one was cut short: {why.split('; ')[0]}"


def guarded(settings: Settings, body: Callable[[], Solution], no_plan: Callable[[Status, str], Solution],
            why_not: Callable[[], str], exceeded: Callable[[], str | None]) -> Solution:
    """Run ``body`` under the whole-solve time limit; a timeout, a budget run out mid-step, broken
    streams or Ctrl-C become ``no_plan(status, message)``; ``why_not()`` adds what is known of
    why no plan was found, ``exceeded()`` which budget ran out."""
    def tail() -> str:
        text = why_not()
        return f"; {text}" if text else ""

    try:
        with ctrl_c_escalates(), time_limit(settings.max_time + 2 * TIMEOUT_SLACK, SolveTimeout):
            return body()
    except SolveTimeout:
        return no_plan(Status.TIMEOUT, "out of budget (time, stopped mid-step)" + tail())
    except OutOfBudget:
        return no_plan(Status.TIMEOUT, f"out of budget ({exceeded() or 'time'})" + tail())
    except BrokenStreams as broken:
        return no_plan(Status.FAILED, f"stopped: {broken}" + tail())
    except StreamTimeout:  # a stream call's limit that fired after the call returned: ours to fix
        return no_plan(Status.FAILED, "stopped: a stream call's time limit fired after the call had "
                       "returned, in tamp's own code (a tamp bug: please report it)" + tail())
    except KeyboardInterrupt:
        return no_plan(Status.INTERRUPTED, "interrupted (Ctrl-C); no plan was found before")

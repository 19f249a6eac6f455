"""The incremental algorithm: evaluate every stream, level by level, and search after each level.

Each iteration (1) creates the stream instances whose domain facts hold and
calls every live sampler once (so each round deepens the values available),
then evaluates tests, external predicates and cost functions to a fixpoint,
and (2) grounds and searches the task of the facts known so far. It stops
with a plan, with ``unsolvable`` when every instance is exhausted and the
search fails, or when a budget runs out.
"""
from __future__ import annotations

import logging
import time
from typing import Any

from tamp.algorithms.runtime import Instance, SolveTimeout, StreamRuntime, decl_kind, time_limit
from tamp.algorithms.task import plan_certificate, build_problem, plan_steps, search_task
from tamp.planners import Budget, SearchStatus
from tamp.errors import TampError
from tamp.problem import TampProblem
from tamp.progress import Progress
from tamp.settings import TIMEOUT_SLACK, Settings
from tamp.solution import Solution
from tamp.status import Status

log = logging.getLogger("tamp.incremental")

SINGLE_CALL = ("test", "predicate", "function")


def evaluate_single_calls(runtime: StreamRuntime, budget_ok, eager=None) -> bool:  # type: ignore[no-untyped-def]
    """Tests, predicates and functions on every instance, until no new instance appears.

    ``eager``, if given, keeps only the instances it accepts (the others stay lazy). Returns False
    if the budget ran out first: then a search could meet a cost with no value, so do not search.
    """
    def wanted(decl) -> bool:  # type: ignore[no-untyped-def]
        if decl_kind(decl) not in SINGLE_CALL:
            return False
        return eager is None or eager(Instance(decl, ()))

    while True:
        runtime.instantiate(wanted)
        todo = [i for i in runtime.pending(SINGLE_CALL) if eager is None or eager(i)]
        if not todo:
            return True
        for inst in todo:
            if not budget_ok():
                return False
            runtime.call(inst)


def solve_incremental(problem: TampProblem, settings: Settings, runtime: StreamRuntime | None = None) -> Solution:
    """Solve ``problem`` with the incremental algorithm."""
    fluent = [s.name for s in problem.streams.streams if s.fluents]
    if fluent:
        raise TampError(f"the incremental algorithm cannot evaluate fluent streams ({', '.join(fluent)}): a "
                        "fluent stream is called for a state of a candidate plan",
                        expected="--algorithm adaptive (the default) or focused")
    start = time.perf_counter()
    deadline = start + settings.max_time
    runtime = runtime or StreamRuntime(problem, strict=settings.strict, deadline=deadline,
                                       stream_timeout=settings.stream_timeout)
    progress = Progress(settings.progress)
    search_calls, expanded = 0, 0
    iteration = 0
    last_unreachable: tuple[str, ...] = ()

    def budget_ok() -> bool:
        return time.perf_counter() < deadline and runtime.total_calls < settings.max_stream_calls

    def stats() -> dict[str, Any]:
        return {"algorithm": "incremental", "search": settings.search, "heuristic": settings.heuristic,
                "weight": settings.weight, "iterations": iteration, "facts": len(runtime.facts),
                "objects": len(runtime.table), "instances": len(runtime.instances),
                "stream_calls": runtime.total_calls, "streams": runtime.stream_stats(),
                "search_calls": search_calls, "expanded": expanded, **runtime.timers.stats()}

    def out_of_budget(what: str) -> Solution:
        return Solution(Status.TIMEOUT, None, None, stats(), f"out of budget ({what}) after {iteration} iteration(s)")

    def _levels() -> Solution:
        nonlocal iteration, search_calls, expanded, last_unreachable
        if not evaluate_single_calls(runtime, budget_ok):
            return out_of_budget("time" if time.perf_counter() >= deadline else "stream calls")
        while True:
            broken = runtime.broken()
            if broken:
                return Solution(Status.FAILED, None, None, stats(), f"stopped: {broken}")
            if iteration >= settings.max_iterations:
                return out_of_budget("iterations")
            if time.perf_counter() >= deadline:
                return out_of_budget("time")
            if runtime.total_calls >= settings.max_stream_calls:
                return out_of_budget("stream calls")
            if len(runtime.facts) >= settings.max_facts:
                return out_of_budget("facts")
            if len(runtime.instances) >= settings.max_instances:
                return out_of_budget("stream instances")
            progress.update(iteration, len(runtime.facts), runtime.total_calls)
            iteration += 1
            # (1) one level of samples
            runtime.instantiate()
            for inst in runtime.pending(("stream",)):
                if not budget_ok():
                    break
                runtime.call(inst)
            if not evaluate_single_calls(runtime, budget_ok):
                return out_of_budget("time" if time.perf_counter() >= deadline else "stream calls")
            # (2) search what is known
            budget = Budget(max_time=max(0.0, deadline - time.perf_counter()))
            with runtime.timers.phase("ground"):
                problem_now = build_problem(runtime)
            outcome = search_task(problem_now, runtime, settings, budget)
            search_calls += 1
            expanded += outcome.expanded
            last_unreachable = outcome.unreachable_goals
            log.info("iteration %d: %d facts, %d stream calls, search %.3fs: %s", iteration, len(runtime.facts),
                     runtime.total_calls, outcome.time, outcome.status.value)
            if outcome.status is SearchStatus.SOLVED:
                assert outcome.operators is not None
                steps = plan_steps(outcome.operators, runtime)
                with runtime.timers.phase("validate"):
                    certificate = plan_certificate(outcome.operators, runtime, problem_now)
                return Solution(Status.SOLVED, steps, outcome.cost, stats(), certificate=certificate)
            if outcome.status is SearchStatus.TIMEOUT:
                return out_of_budget("time")
            runtime.instantiate()
            if not runtime.pending(("stream",)) and not runtime.pending(SINGLE_CALL):
                why = "every stream is exhausted and no plan exists over the facts they produced"
                if last_unreachable:
                    why += "; unreachable goal facts: " + ", ".join(last_unreachable[:10])
                errors = runtime.errors()
                if errors:  # what the failed calls would have produced is unknown: no proof
                    return Solution(Status.FAILED, None, None, stats(),
                                    "no plan found, and none can be proven impossible because streams failed "
                                    "with errors: " + "; ".join(errors) + "; " + why)
                return Solution(Status.UNSOLVABLE, None, None, stats(), why)

    try:
        with time_limit(settings.max_time + 2 * TIMEOUT_SLACK, SolveTimeout):
            return _levels()
    except SolveTimeout:
        return out_of_budget("time, stopped mid-step")
    except KeyboardInterrupt:
        return Solution(Status.INTERRUPTED, None, None, stats(), "interrupted (Ctrl-C); no plan was found before")
    finally:
        progress.close()

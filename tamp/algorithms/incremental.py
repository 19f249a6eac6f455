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
from typing import Any, Callable

from tamp.algorithms.polarity import predicate_polarity
from tamp.algorithms.proof import RelaxedProof
from tamp.algorithms.runtime import Decl, Instance, StreamRuntime, decl_kind, stream_errors
from tamp.algorithms.scaffold import (OutOfBudget, SolveBudget, certificate_of, certify_late, common_stats, cut_short,
                                      guarded)
from tamp.algorithms.task import build_problem, improvement, plan_steps, search_task
from tamp.planners import SearchStatus
from tamp.errors import TampError
from tamp.problem import TampProblem
from tamp.progress import Progress
from tamp.settings import Settings
from tamp.solution import Solution
from tamp.status import Status

log = logging.getLogger("tamp.incremental")

SINGLE_CALL = ("test", "predicate", "function")


class SingleCalls:
    """Evaluates tests, predicates and functions on every instance, until no new one appears.

    ``eager``, if given, keeps only the instances it accepts (the others stay lazy). Each
    instance is looked at once, when it is new: one the filter passes over stays lazy (the
    filters here never change their answer from no to yes), so an evaluation costs what is new,
    not every instance made so far (a roadmap's configuration pairs: 100,000 and more).
    ``complete`` names streams with outputs that are called once on every instance too, for
    their first output: those whose facts a negated condition's truth rests on
    (:func:`tamp.algorithms.polarity.negated_derived_needs`). Of those, the ones named in
    ``again`` (marked :func:`tamp.eager`) are called a second time after a first output, so
    that a stream giving one output (PDDLStream's ``from_fn``) is known to be done and no
    search assumes another output of it.
    """

    def __init__(self, runtime: StreamRuntime, eager: Callable[[Instance], bool] | None = None,
                 complete: frozenset[str] = frozenset(), again: frozenset[str] = frozenset()) -> None:
        self.runtime = runtime
        self.eager = eager
        self.complete = complete | again
        self.again = again
        self.seen = 0  # how many of runtime.created have been looked at
        self.waiting: list[Instance] = []  # accepted, not called yet (the budget ran out)

    def wanted(self, decl: Decl) -> bool:
        if decl.name in self.complete:
            return True
        if decl_kind(decl) not in SINGLE_CALL:
            return False
        return self.eager is None or self.eager(Instance(decl, ()))

    def _takes(self, inst: Instance) -> bool:
        if inst.exhausted:
            return False
        if inst.decl.name in self.complete:
            return not inst.started and inst.context is None
        return inst.kind in SINGLE_CALL and (self.eager is None or self.eager(inst))

    def run(self, budget_ok: Callable[[], bool]) -> bool:
        """Call every accepted instance; False if the budget ran out first: then a search could
        meet a cost with no value, so do not search."""
        runtime = self.runtime
        while True:
            runtime.instantiate(self.wanted)
            created = runtime.created
            new = created[self.seen:]
            self.seen = len(created)
            todo = [i for i in self.waiting if not i.exhausted]
            todo += [i for i in new if self._takes(i)]
            self.waiting = []
            if not todo:
                return True
            for k, inst in enumerate(todo):
                if not budget_ok():
                    self.waiting = todo[k:]
                    return False
                runtime.call(inst)
                if inst.decl.name in self.again and inst.outputs and not inst.exhausted and budget_ok():
                    runtime.call(inst)


def solve_incremental(problem: TampProblem, settings: Settings, runtime: StreamRuntime | None = None) -> Solution:
    """Solve ``problem`` with the incremental algorithm."""
    fluent = [s.name for s in problem.streams.streams if s.fluents]
    if fluent:
        raise TampError(f"the incremental algorithm cannot evaluate fluent streams ({', '.join(fluent)}): a "
                        "fluent stream is called for a state of a candidate plan",
                        expected="--algorithm adaptive (the default) or focused")
    run = Levels(problem, settings, runtime)
    try:
        return guarded(settings, run.loop, run.no_plan, lambda: "", lambda: run.budget.exceeded(run.runtime))
    finally:
        run.progress.close()
        if runtime is None:  # a runtime passed in is its owner's to close
            run.runtime.close()


class Levels:
    """One incremental solve: sample a level, evaluate to a fixpoint, search; repeat."""

    def __init__(self, problem: TampProblem, settings: Settings, runtime: StreamRuntime | None) -> None:
        self.settings = settings
        self.budget = SolveBudget(settings)
        self.runtime = runtime or StreamRuntime(problem, strict=settings.strict, deadline=self.budget.deadline,
                                                stream_timeout=settings.stream_timeout, isolation=settings.isolation)
        self.progress = Progress(settings.progress)
        self.single_calls = SingleCalls(self.runtime)
        self.search_calls = 0
        self.improved = 0  # plans replaced by a cheaper one over the same values
        self.found: tuple[Any, Any] | None = None  # (outcome, problem) of a plan found, while a cheaper one is looked for
        self.proof = RelaxedProof(self.runtime, predicate_polarity(problem.domain, self.runtime.goal()))

    def budget_ok(self) -> bool:
        return self.budget.calls_left(self.runtime)

    def stats(self) -> dict[str, Any]:
        return {**common_stats(self.settings, self.budget, self.runtime, self.search_calls),
                "improved_plans": self.improved, "relaxed_proofs": self.proof.tries}

    def no_plan(self, status: Status, why: str) -> Solution:
        """No plan, saying ``why``; but the plan found if the solve stopped while a cheaper one
        was looked for (as the optimistic algorithms do: a plan found is never lost)."""
        if self.found is not None:
            return self.solution(*self.found, cut_short(why), late=True)
        return Solution(status, None, None, self.stats(), why)

    def solution(self, outcome: Any, problem_now: Any, message: str = "", late: bool = False) -> Solution:
        """The solved result of a search ``outcome`` over ``problem_now``. ``late``: the solve has
        stopped (its budget ran out, or a stop came, after the plan was found, perhaps while this
        very certificate was computed): the certificate gets what :func:`certify_late` allows,
        and the plan is returned without it, saying so, if that is not enough."""
        steps = plan_steps(outcome.operators, self.runtime)
        if late:
            certificate, note = certify_late(outcome.operators, self.runtime, problem_now, self.settings.max_time)
            message += note
        else:
            certificate = certificate_of(outcome.operators, self.runtime, problem_now)
        return Solution(Status.SOLVED, steps, outcome.cost, self.stats(), message, certificate=certificate)

    def out_of_budget(self, what: str) -> Solution:
        return self.no_plan(Status.TIMEOUT, f"out of budget ({what}) after {self.budget.iterations} iteration(s)")

    def evaluate(self) -> None:
        if not self.single_calls.run(self.budget_ok):
            raise OutOfBudget()

    def loop(self) -> Solution:
        runtime = self.runtime
        self.evaluate()
        while True:
            why = self.budget.exceeded(runtime)
            if why:
                return self.out_of_budget(why)
            self.progress.update(self.budget.iterations, len(runtime.facts), runtime.total_calls)
            self.budget.iterations += 1
            runtime.instantiate()  # (1) one level of samples
            for inst in runtime.pending(("stream",)):
                if not self.budget_ok():
                    break
                runtime.call(inst)
            self.evaluate()
            result = self.search()  # (2) search what is known
            if result is not None:
                return result

    def search(self) -> Solution | None:
        """Search the facts known so far: a plan, a proof that none exists, or None (go on)."""
        runtime = self.runtime
        with runtime.timers.phase("ground"):
            problem_now = build_problem(runtime)
        outcome = search_task(problem_now, runtime, self.settings, self.budget.search_budget())
        self.search_calls += 1
        self.budget.searched(outcome.expanded)
        log.info("iteration %d: %d facts, %d stream calls, search %.3fs: %s", self.budget.iterations,
                 len(runtime.facts), runtime.total_calls, outcome.time, outcome.status.value)
        if outcome.status is SearchStatus.SOLVED:
            assert outcome.operators is not None and outcome.task is not None
            search = improvement(self.settings, outcome.expanded)
            if search is not None:  # every test is evaluated here: a cheaper plan is valid as found
                self.found = (outcome, problem_now)
                settings, cap = search
                better = search_task(problem_now, runtime, settings, self.budget.search_budget(cap), outcome.task)
                self.budget.searched(better.expanded)
                if better.status is SearchStatus.SOLVED and better.cost is not None and better.cost < outcome.cost - 1e-9:
                    log.info("  a cheaper plan over the same values: cost %.4g instead of %.4g", better.cost, outcome.cost)
                    self.improved += 1
                    outcome = better
            assert outcome.operators is not None
            self.found = (outcome, problem_now)
            return self.solution(outcome, problem_now)
        if outcome.status is SearchStatus.TIMEOUT:
            return self.out_of_budget(self.budget.search_stopped())
        runtime.instantiate()
        if runtime.pending(("stream",)) or runtime.pending(SINGLE_CALL):
            unreachable = self.proof.unreachable()
            if unreachable:
                return self.no_plan(Status.UNSOLVABLE, self.proof.message(unreachable))
            return None
        why = "every stream is exhausted and no plan exists over the facts they produced"
        if outcome.unreachable_goals:
            why += "; unreachable goal facts: " + ", ".join(outcome.unreachable_goals[:10])
        errors = stream_errors(runtime)
        if errors:  # what the failed calls would have produced is unknown: no proof
            return self.no_plan(Status.FAILED, "no plan found, and none can be proven impossible because streams "
                                "failed with errors: " + "; ".join(errors) + "; " + why)
        return self.no_plan(Status.UNSOLVABLE, why)

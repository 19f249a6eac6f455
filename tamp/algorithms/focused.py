"""The optimistic algorithms: focused and adaptive.

Both plan first over optimistic stand-ins and then sample only what the
candidate plan needs. The plan implies a stream plan: the instances that
create its stand-ins, in dependency order. Binding it calls each instance
once on real inputs; when every stand-in has a real value, the tests on the
new values are evaluated and the real task is searched, so that a returned
plan only ever rests on real, evaluated facts. A failed instance is set aside
by a backoff (its complexity grows with its failures) and is tried again once
the complexity limit has grown: probabilistic completeness.

``focused`` binds one stream plan per optimistic search. ``adaptive`` keeps a
queue of stream plans (skeletons) and alternates between searching for new
skeletons and binding queued ones, always the one visited least, so one
hard skeleton cannot starve the others. The split is counted (one binding
attempt per skeleton per search round), not timed, so runs are reproducible.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from typing import Any

from tamp.algorithms.explain import explain_failure
from tamp.algorithms.incremental import evaluate_single_calls
from tamp.algorithms.optimistic import StandIns, optimistic_closure
from tamp.algorithms.polarity import predicate_polarity
from tamp.algorithms.runtime import SolveTimeout, StreamRuntime, substitute, time_limit
from tamp.algorithms.task import plan_certificate, relied_atoms, TaskOutcome, build_problem, plan_steps, search_task
from tamp.planners import Budget, SearchStatus
from tamp.pddl.formulas import NEGATED_TEST_PREFIX
from tamp.pddl.stream_parser import StreamDecl
from tamp.planners.task import Operator
from tamp.problem import TampProblem
from tamp.progress import Progress
from tamp.settings import TIMEOUT_SLACK, Settings
from tamp.solution import Solution
from tamp.status import Status

log = logging.getLogger("tamp.focused")

#: optimistic searches in a row without a plan before one incremental level is sampled
FRUITLESS_LIMITS = 4
#: binding attempts a skeleton gets per optimistic search (adaptive)
ATTEMPTS_PER_ROUND = 1  # binding attempts each queued skeleton gets per optimistic search, at least
WORK_PER_ATTEMPT = 1000  # ...plus one per this many units of search work (ground operators + expansions)
MAX_ATTEMPTS_PER_ROUND = 16
#: after this many of an instance's outputs failed a test the plan needs, its inputs are resampled too
RESAMPLE_INPUTS_AFTER = 3


@dataclass
class Skeleton:
    """A candidate plan's stream plan and how far it is bound to real values."""

    key: tuple
    steps: list[tuple[str, tuple[str, ...]]]   # (declaration, inputs with stand-ins), dependency order
    tests: list[tuple[str, tuple[str, ...]]] = field(default_factory=list)  # tests the plan assumed true
    binding: dict[str, str] = field(default_factory=dict)
    attempts: int = 0
    allowance: int = 0  # binding attempts granted so far (grows with every optimistic search)
    created: int = 0
    round: int = 0  # the optimistic search that found it


class Optimistic:
    """State shared by focused and adaptive: the runtime, stand-ins, limits and statistics."""

    def __init__(self, problem: TampProblem, settings: Settings) -> None:
        self.settings = settings
        self.start = time.perf_counter()
        self.deadline = self.start + settings.max_time
        self.runtime = StreamRuntime(problem, strict=settings.strict, deadline=self.deadline,
                                     stream_timeout=settings.stream_timeout)
        self.progress = Progress(settings.progress)
        self.problem = problem = self.runtime.problem  # with negated-only tests compiled (see negated.py)
        self.stand_ins = StandIns()
        self.polarity = predicate_polarity(problem.domain, self.runtime.goal())
        self.decls = {d.name: d for d in self.runtime.decls}
        # "~P" -> the tests certifying P, with where each of their inputs sits in P's arguments
        self.negated_tests: dict[str, list[tuple[str, tuple[int, ...]]]] = {}
        for d in self.runtime.decls:
            if isinstance(d, StreamDecl) and d.is_test:
                for a in d.certified:
                    if a.predicate in self.runtime.negated and all(x in a.args for x in d.inputs):
                        self.negated_tests.setdefault(NEGATED_TEST_PREFIX + a.predicate, []).append(
                            (d.name, tuple(a.args.index(x) for x in d.inputs)))
        self.limit = 1
        # tests used only negated are not here: they are evaluated lazily, for the plans that need them
        negative = {p for p, signs in self.polarity.items() if False in signs}
        self.eager_kinds = negative

        self.iterations = 0
        self.counts = {"optimistic_searches": 0, "real_searches": 0, "skeletons": 0, "bindings": 0,
                       "incremental_levels": 0}
        self.fruitless = 0
        self.search_time = 0.0
        self.sample_time = 0.0
        self.expanded = 0
        self.last_optimistic: TaskOutcome | None = None
        self.last_problem: Any = None
        self.last_real: Any = None

    def eager(self, inst: Any) -> bool:
        """Evaluate functions and tests used under a negation on every value (closed world stays sound);
        tests used only positively stay lazy: a plan needs them true, so they are checked per skeleton."""
        if inst.kind == "function":
            return True
        decl = inst.decl
        certified = [decl.name] if inst.kind == "predicate" else [a.predicate for a in decl.certified]
        return any(p in self.eager_kinds for p in certified)

    # -- budget -------------------------------------------------------------
    def budget_ok(self) -> bool:
        return (time.perf_counter() < self.deadline
                and self.runtime.total_calls < self.settings.max_stream_calls)

    def out_of_budget(self) -> str | None:
        if self.iterations >= self.settings.max_iterations:
            return "iterations"
        if time.perf_counter() >= self.deadline:
            return "time"
        if self.runtime.total_calls >= self.settings.max_stream_calls:
            return "stream calls"
        if len(self.runtime.facts) >= self.settings.max_facts:
            return "facts"
        if len(self.runtime.instances) >= self.settings.max_instances:
            return "stream instances"
        self.progress.update(self.iterations, len(self.runtime.facts), self.runtime.total_calls)
        return None

    def stats(self) -> dict[str, Any]:
        rt = self.runtime
        return {"algorithm": self.settings.algorithm, "search": self.settings.search,
                "heuristic": self.settings.heuristic, "weight": self.settings.weight, "iterations": self.iterations, "facts": len(rt.facts),
                "objects": len(rt.table), "instances": len(rt.instances), "stream_calls": rt.total_calls,
                "streams": rt.stream_stats(), "search_calls": self.counts["optimistic_searches"]
                + self.counts["real_searches"], **self.counts, "complexity_limit": self.limit,
                "search_time": round(self.search_time, 6), "sample_time": round(self.sample_time, 6),
                "expanded": self.expanded, "total_time": round(time.perf_counter() - self.start, 6)}

    # -- searches -----------------------------------------------------------
    def search(self, optimistic: bool) -> tuple[TaskOutcome, Any]:
        budget = Budget(max_time=max(0.0, self.deadline - time.perf_counter()))
        closure = None
        if optimistic:
            closure = optimistic_closure(self.runtime, self.stand_ins, self.limit, self.polarity)
            problem = build_problem(self.runtime, frozenset(closure.facts), closure.values, self.stand_ins.origin)
            self.counts["optimistic_searches"] += 1
            self.last_problem = problem
        else:
            problem = build_problem(self.runtime)
            self.counts["real_searches"] += 1
            self.last_real = problem
        outcome = search_task(problem, self.runtime, self.settings, budget)
        if optimistic:
            self.search_time += outcome.time
        else:
            self.sample_time += outcome.time  # checking bound values is part of sampling a skeleton
        self.expanded += outcome.expanded
        if optimistic:
            self.last_optimistic = outcome
        return outcome, closure

    def evaluate(self) -> None:
        evaluate_single_calls(self.runtime, self.budget_ok, self.eager)

    def real_plan(self) -> Solution | None:
        """A plan over real values only, or None.

        Tests used only negated are evaluated lazily: the plan found is checked for the ones it
        relies on; if one of them comes back false (a collision, say), search again knowing it.
        Each round evaluates at least one new test, so this ends; the plan returned relies on
        no unevaluated test.
        """
        while True:
            outcome, _ = self.search(optimistic=False)
            if outcome.status is not SearchStatus.SOLVED:
                return None
            assert outcome.operators is not None
            if self.negated_tests_hold(outcome.operators, self.last_real):
                return Solution(Status.SOLVED, plan_steps(outcome.operators, self.runtime), outcome.cost,
                                self.stats(),
                                certificate=plan_certificate(outcome.operators, self.runtime, self.last_real))

    def negated_tests_hold(self, ops: tuple[Operator, ...], problem: Any) -> bool:
        """Evaluate the negated-only tests ``ops`` relies on; False if one came back false."""
        if not self.negated_tests:
            return True
        ok = True
        for atom, value in relied_atoms(self.problem.domain, problem, ops).items():
            if value:
                continue
            for decl_name, inputs in self.negated_origins(atom):
                inst = self.runtime.get_instance(self.decls[decl_name], inputs)
                if inst is not None and not inst.exhausted:
                    self.runtime.call(inst)
                    ok = ok and inst.truth
        return ok

    def negated_origins(self, atom: tuple[str, ...]) -> list[tuple[str, tuple[str, ...]]]:
        """The test instances (declaration, inputs) whose false answer would make ``~P`` ``atom``."""
        return [(decl_name, tuple(atom[1 + i] for i in positions))
                for decl_name, positions in self.negated_tests.get(atom[0], ())]

    # -- stream plans ---------------------------------------------------------
    def skeleton_of(self, ops: tuple[Operator, ...], closure: Any, problem: Any) -> Skeleton | None:
        """The stream plan of an optimistic plan: the creators of the stand-ins it uses (inputs before
        outputs) and the unevaluated tests it assumed true; None if it relies on real facts only."""
        relied = relied_atoms(self.problem.domain, problem, ops)
        needed: list[str] = []
        for o in ops:
            needed += [a for a in o.args if self.stand_ins.is_stand_in(a)]
        used = self.ancestors(needed)
        tests: list[tuple[str, tuple[str, ...]]] = []
        for atom, value in relied.items():
            if value and atom in closure.facts:
                # stand-ins that only an existential's failed candidates mention (another object's
                # hypothetical pose, say) are not part of the plan: do not sample them
                extra = [a for a in atom[1:] if self.stand_ins.is_stand_in(a) and a not in used]
                if extra and used:
                    continue
                needed += extra
                origin = closure.test_origin.get(atom)
                if origin is not None and origin not in tests:
                    tests.append(origin)
            elif not value and atom[0] in self.negated_tests:
                # the plan relies on a compiled negated test not having come back false
                if any(self.stand_ins.is_stand_in(a) and a not in used for a in atom[1:]):
                    continue
                for origin in self.negated_origins(atom):
                    if origin not in tests:
                        tests.append(origin)
        if not needed and not tests:
            return None
        steps: list[tuple[str, tuple[str, ...]]] = []
        seen: set[tuple[str, tuple[str, ...]]] = set()

        def visit(name: str) -> None:
            decl, inputs, _ = self.stand_ins.origin[name]
            if (decl, inputs) in seen:
                return
            for x in inputs:
                if self.stand_ins.is_stand_in(x):
                    visit(x)
            seen.add((decl, inputs))
            steps.append((decl, inputs))
            require_domain(self.decls[decl], inputs)

        def require_domain(decl: Any, inputs: tuple[str, ...]) -> None:
            """Plan for the instance's :domain facts that only an assumed test gives (a test whose
            fact no action uses but another stream's domain does): evaluate it in the binding."""
            for fact in substitute(decl.domain, dict(zip(decl.params, inputs))):
                origin = closure.test_origin.get(fact)
                if origin is None or origin in tests or fact in self.runtime.facts:
                    continue
                tests.append(origin)
                for x in origin[1]:
                    if self.stand_ins.is_stand_in(x):
                        visit(x)
                require_domain(self.decls[origin[0]], origin[1])

        for name in needed:
            visit(name)
        for decl_name, inputs in list(tests):
            require_domain(self.decls[decl_name], inputs)
        key = (tuple(steps), tuple(tests))
        self.counts["skeletons"] += 1
        return Skeleton(key, steps, tests, created=self.counts["skeletons"])

    def ancestors(self, names: list[str]) -> set[str]:
        """The stand-ins ``names`` and every stand-in their creating streams take as input."""
        seen: set[str] = set()
        todo = list(names)
        while todo:
            name = todo.pop()
            if name in seen:
                continue
            seen.add(name)
            todo += [x for x in self.stand_ins.origin[name][1] if self.stand_ins.is_stand_in(x)]
        return seen

    def tests_hold(self, sk: Skeleton) -> tuple[str, set[str]]:
        """Evaluate the skeleton's assumed tests whose inputs are all bound.

        ('ok', {}) if none fails; ('failed', stand-ins) if one on values bound here fails (those
        values must be sampled afresh); ('dead', {}) if one on the problem's own objects fails.
        """
        # every evaluable test is evaluated (not just up to the first false one): the next search
        # then knows all the wrong assumptions this plan made, not one at a time
        verdict, failed_roots = "ok", set()
        for decl_name, inputs in sk.tests:
            real_inputs = tuple(sk.binding.get(x, x) for x in inputs)
            if any(self.stand_ins.is_stand_in(x) for x in real_inputs):
                continue
            inst = self.runtime.get_instance(self.decls[decl_name], real_inputs)
            if inst is not None and not inst.exhausted:
                if not self.budget_ok():
                    return "failed", set()
                self.runtime.call(inst)
            if inst is None or not inst.truth:
                roots = {x for x in inputs if x in sk.binding}
                if not roots:
                    verdict = "dead"
                elif verdict == "ok":
                    verdict = "failed"
                failed_roots |= roots
        return verdict, (set() if verdict == "dead" else failed_roots)

    def bind(self, sk: Skeleton) -> str:
        """Call the skeleton's next unbound instances: 'bound', 'failed' (retry later) or 'dead'.

        When an instance on values bound earlier in the skeleton is out of outputs, or values
        fail a test the plan needs, those values (and what was computed from them) are unbound
        so that the next attempt samples them afresh; the rest of the binding is kept. Only
        instances and tests on the problem's own objects can make the skeleton dead.
        """
        start = time.perf_counter()
        try:
            verdict, roots = self.tests_hold(sk)
            if verdict != "ok":
                return self._unbind(sk, roots, verdict)
            for decl_name, inputs in sk.steps:
                decl = self.decls[decl_name]
                outs = [self.stand_ins.names[(decl_name, inputs, i)] for i in range(len(decl.outputs))]
                if all(o in sk.binding for o in outs):
                    continue
                real_inputs = tuple(sk.binding.get(x, x) for x in inputs)
                if any(self.stand_ins.is_stand_in(x) for x in real_inputs):
                    return "failed"
                bound_inputs = {x for x in inputs if x in sk.binding}
                inst = self.runtime.get_instance(decl, real_inputs)
                if inst is None or inst.exhausted:
                    return self._unbind(sk, bound_inputs, "failed" if bound_inputs else "dead")
                if not self.budget_ok():
                    return "failed"
                before = len(inst.outputs)
                self.runtime.call(inst)
                self.counts["bindings"] += 1
                if len(inst.outputs) == before:
                    log.debug("binding: %s%s gave no output", decl_name, list(real_inputs))
                    if inst.exhausted:
                        return self._unbind(sk, bound_inputs, "failed" if bound_inputs else "dead")
                    return "failed"
                for o, real in zip(outs, inst.outputs[-1]):
                    sk.binding[o] = real
                verdict, roots = self.tests_hold(sk)
                if verdict != "ok":
                    log.debug("binding: the outputs of %s%s fail a test", decl_name, list(real_inputs))
                    inst.penalty += 1
                    if inst.penalty % RESAMPLE_INPUTS_AFTER == 0:
                        roots = roots | bound_inputs  # its inputs may be the trouble: sample them afresh too
                    return self._unbind(sk, roots, verdict)
            return "bound"
        finally:
            # functions and negated tests on every new value, so that searches see their real answers
            self.evaluate()
            self.sample_time += time.perf_counter() - start

    def _unbind(self, sk: Skeleton, roots: set[str], verdict: str) -> str:
        """Forget the values of ``roots`` and of every stand-in computed from them."""
        gone = set(roots)
        for decl_name, inputs in sk.steps:
            if any(x in gone for x in inputs):
                decl = self.decls[decl_name]
                gone |= {self.stand_ins.names[(decl_name, inputs, i)] for i in range(len(decl.outputs))}
        for name in gone:
            sk.binding.pop(name, None)
        return verdict

    def no_plan(self, status: Status, why: str) -> Solution:
        return Solution(status, None, None, self.stats(), why)

    def unsolvable_or_grow(self, closure: Any) -> Solution | None:
        """After an optimistic search found nothing: prove unsolvable, or raise the complexity limit.

        Every few fruitless limits, one incremental level is sampled as well (each live sampler
        called once): optimistic stand-ins can never equal a specific value that a goal names,
        so this keeps the optimistic algorithms as complete as the incremental one.
        """
        if closure is not None and not closure.pruned and not closure.incomplete:
            errors = self.runtime.errors()
            if errors:  # the streams that raised might have produced what is missing: no proof
                return self.no_plan(Status.FAILED, "no plan found, and none can be proven impossible because "
                                    "streams failed with errors: " + "; ".join(errors) + "; "
                                    + explain_failure(self, proven=True))
            return self.no_plan(Status.UNSOLVABLE, explain_failure(self, proven=True))
        self.limit += 1
        self.fruitless += 1
        if self.fruitless >= FRUITLESS_LIMITS:
            self.fruitless = 0
            start = time.perf_counter()
            self.runtime.instantiate()
            for inst in self.runtime.pending(("stream",)):
                if not self.budget_ok():
                    break
                self.runtime.call(inst)
            self.evaluate()
            self.counts["incremental_levels"] += 1
            self.sample_time += time.perf_counter() - start
        return None


def solve_focused(problem: TampProblem, settings: Settings) -> Solution:
    """Solve with ``settings.algorithm`` = 'focused' or 'adaptive'."""
    state = Optimistic(problem, settings)
    try:
        with time_limit(settings.max_time + 2 * TIMEOUT_SLACK, SolveTimeout):
            state.evaluate()
            if settings.algorithm == "focused":
                return _focused(state)
            return _adaptive(state)
    except SolveTimeout:
        return state.no_plan(Status.TIMEOUT, "out of budget (time, stopped mid-step); " + explain_failure(state))
    except KeyboardInterrupt:
        return state.no_plan(Status.INTERRUPTED, "interrupted (Ctrl-C); no plan was found before")
    finally:
        state.progress.close()


def _focused(state: Optimistic) -> Solution:
    while True:
        why = state.out_of_budget()
        if why:
            return state.no_plan(Status.TIMEOUT, f"out of budget ({why}); " + explain_failure(state))
        state.iterations += 1
        outcome, closure = state.search(optimistic=True)
        if outcome.status is SearchStatus.TIMEOUT:
            return state.no_plan(Status.TIMEOUT, "out of budget (time); " + explain_failure(state))
        if outcome.status is not SearchStatus.SOLVED:
            result = state.unsolvable_or_grow(closure)
            if result is not None:
                return result
            continue
        assert outcome.operators is not None
        state.fruitless = 0
        log.debug("optimistic plan: %s", " ".join(str(o) for o in outcome.operators))
        sk = state.skeleton_of(outcome.operators, closure, state.last_problem)
        if sk is None or state.bind(sk) == "bound":
            found = state.real_plan()
            if found is not None:
                return found
        log.info("focused iteration %d: limit %d, %d stream calls", state.iterations, state.limit,
                 state.runtime.total_calls)


def _adaptive(state: Optimistic) -> Solution:
    queue: list[Skeleton] = []
    known: set[tuple] = set()
    searched_version: tuple[int, int] | None = None
    while True:
        why = state.out_of_budget()
        if why:
            return state.no_plan(Status.TIMEOUT, f"out of budget ({why}); " + explain_failure(state))
        state.iterations += 1
        version = (state.runtime.total_calls, state.limit)
        # each optimistic search grants every queued skeleton binding attempts in proportion to
        # the work the search did (an expensive search buys more sampling before the next one);
        # the split is counted, not timed, so that the same seed gives the same plan
        eligible = [q for q in queue if q.attempts < q.allowance]
        want_search = version != searched_version and not eligible
        if want_search or not eligible:
            if version == searched_version:
                state.limit += 1  # nothing new to search with and nothing queued: look deeper
                continue
            searched_version = version
            outcome, closure = state.search(optimistic=True)
            work = outcome.expanded + (len(outcome.task.operators) if outcome.task is not None else 0)
            grant = min(MAX_ATTEMPTS_PER_ROUND, ATTEMPTS_PER_ROUND + work // WORK_PER_ATTEMPT)
            for q in queue:
                q.allowance += grant
            if outcome.status is SearchStatus.TIMEOUT:
                return state.no_plan(Status.TIMEOUT, "out of budget (time); " + explain_failure(state))
            if outcome.status is not SearchStatus.SOLVED:
                if not queue:
                    result = state.unsolvable_or_grow(closure)
                    if result is not None:
                        return result
                else:
                    state.limit += 1  # the queued skeletons may all be hard: look deeper meanwhile
                continue
            assert outcome.operators is not None
            state.fruitless = 0
            log.debug("optimistic plan: %s", " ".join(str(o) for o in outcome.operators))
            sk = state.skeleton_of(outcome.operators, closure, state.last_problem)
            if sk is None:
                found = state.real_plan()
                if found is not None:
                    return found
                continue
            if sk.key not in known:
                known.add(sk.key)
                sk.round = state.counts["optimistic_searches"]
                sk.allowance = grant
                queue.append(sk)
            continue
        # sample: the least-visited skeleton first
        sk = min(eligible, key=lambda s: (s.attempts, s.created))
        result = state.bind(sk)
        if log.isEnabledFor(logging.DEBUG):
            log.debug("bind %s -> %s", " ".join(f"{d}{list(i)}" for d, i in sk.steps), result)
        if result == "bound":
            found = state.real_plan()
            if found is not None:
                return found
            sk.binding.clear()  # the values did not work together: sample afresh next time
            sk.attempts += 1
        elif result == "dead":
            queue.remove(sk)
        else:
            sk.attempts += 1
        log.info("adaptive iteration %d: %d skeletons, limit %d, %d stream calls, search %.3fs, sample %.3fs",
                 state.iterations, len(queue), state.limit, state.runtime.total_calls, state.search_time,
                 state.sample_time)

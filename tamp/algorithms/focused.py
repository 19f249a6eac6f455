"""The optimistic algorithms: focused and adaptive.

Both plan first over optimistic stand-ins and then sample only what the
candidate plan needs. The plan implies a stream plan: the instances that
create its stand-ins, in dependency order. Binding it calls each instance
once on real inputs; when every stand-in has a real value, the tests on the
new values are evaluated and the real task is searched, so that a returned
plan only ever rests on real, evaluated facts. A failed instance is set aside
by a backoff (its complexity grows with its failures) and is tried again once
the complexity limit has grown: probabilistic completeness.

``focused`` binds the stream plan of each optimistic search (again while its draws are refused,
as often as adaptive would grant it), then searches again. ``adaptive`` keeps a
queue of stream plans (skeletons) and alternates between searching for new
skeletons and binding queued ones, always the one visited least, so one
hard skeleton cannot starve the others. The split is counted (one binding
attempt per skeleton per search round), not timed, so runs are reproducible.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace
from typing import Any

from tamp.algorithms.binding import Binder, BindStatus
from tamp.algorithms.calls import ground_atoms
from tamp.algorithms.explain import explain_failure
from tamp.algorithms.contexts import block_failed_contexts
from tamp.algorithms.incremental import SingleCalls
from tamp.algorithms.matching import bindings
from tamp.algorithms.optimistic import StandIns, optimistic_closure
from tamp.algorithms.polarity import negated_derived_needs, predicate_polarity
from tamp.algorithms.proof import RelaxedProof, goal_values
from tamp.algorithms.runtime import Instance, StreamRuntime, decl_kind, stream_errors
from tamp.algorithms.scaffold import (OutOfBudget, SolveBudget, certificate_of, certify_late, common_stats, cut_short,
                                      guarded)
from tamp.algorithms.skeletons import Skeleton, SkeletonQueue, skeleton_of
from tamp.algorithms.task import (TaskOutcome, build_problem, improvement, plan_steps,
                                  relied_atoms, search_task)
from tamp.planners import SearchStatus
from tamp.pddl.formulas import NEGATED_TEST_PREFIX
from tamp.pddl.stream_parser import StreamDecl, effect_predicates
from tamp.planners.task import Operator
from tamp.problem import TampProblem, is_costly, is_eager
from tamp.progress import Progress
from tamp.settings import Settings
from tamp.solution import PlanStep, Solution
from tamp.validate import first_double_move, first_return, first_revisit, first_undo, states_along, validate_plan
from tamp.status import Status

log = logging.getLogger("tamp.focused")


@dataclass(frozen=True)
class PlanRef:
    """An action over PDDL names (what the validator and the certificate read of an operator)."""

    name: str
    args: tuple[str, ...]


#: optimistic searches in a row without a plan before one incremental level is sampled
PROOF_LIMIT = 3  # the relaxed proof is tried from this complexity limit on: the first empty closures are often too shallow
FRUITLESS_LIMITS = 4
ATTEMPTS_PER_ROUND = 1  # binding attempts each queued skeleton gets per optimistic search, at least
WORK_PER_ATTEMPT = 1000  # ...plus one per this many units of search work (ground operators + expansions)
MAX_ATTEMPTS_PER_ROUND = 16
#: a sweep (see ``Optimistic.sweep``) makes every instance of its stream on known values while
#: the stream has at most this many; past it, only those that differ from the culprit in one
#: input (``tests/corpus/refuel``'s ``pour`` pairs every amount with every tank level and every
#: pump stock: on ``small`` seed 3, 2.5 million instances, 27 of a solve's 31 s)
SWEEP_ALL_UP_TO = 10_000
#: a leaf sampler's sweep doubles after each of its deaths, at most this many times (see sweep)
SWEEP_DOUBLINGS = 16
#: an optimistic search (not a shallow one) stops after this many expansions, which doubles
#: each time one does: the task at this complexity limit is taken to have no plan (not proven:
#: no "unsolvable" follows) and the limit grows. A greedy search finds a plan the closure has in
#: a few thousand expansions on every bundled and corpus domain; one that has none is searched
#: to the end, over every state: PDDLStream's rovers with two rovers (tests/corpus/rovers,
#: survey, focused) spent 37 s in one such search, 111,578 expansions, and timed out. 2,000, not
#: 10,000: on PDDLStream's continuous_tamp with eight blocks (tight-8), six of them in nobody's
#: way, the task at limit 4 has no plan and its states are every placement of every block: 10,000
#: expansions, 2.3 s of a 2.4 s solve. No optimistic search of the reference runs (panda_kitchen
#: 100, blocked2d 40, continuous_tamp 50, random layouts 40, kuka 30, ... adaptive and focused)
#: reached 2,000: the same plans and calls; rovers survey seeds 0-4 took 9.2 s instead of 11.8
#: (adaptive) and 22.4 s instead of 58.6 (focused), with plans 6-8% cheaper
OPTIMISTIC_EXPANSIONS = 2_000
LOOP_ATTEMPTS = 8  # bindings of the cheaper plan looked for when a plan found has a loop
#: the search work (heuristic evaluations times operators) a loop's refinement may spend: at
#: most the solve's own so far, and at least this much. Each of its searches covers every real
#: value and one call of each sampler on them; PDDLStream's rovers with two rovers
#: (tests/corpus/rovers, survey) found its plan in 1 s and spent 15 s more in 9 such searches of
#: 1,930 operators (seed 1: 55 s in one search of 16,116)
LOOP_WORK_FLOOR = 200_000


class Optimistic:
    """State shared by focused and adaptive: the runtime, stand-ins, limits and statistics."""

    def __init__(self, problem: TampProblem, settings: Settings) -> None:
        self.settings = settings
        self.budget = SolveBudget(settings)
        self.runtime = StreamRuntime(problem, strict=settings.strict, deadline=self.budget.deadline,
                                     stream_timeout=settings.stream_timeout, isolation=settings.isolation)
        self.progress = Progress(settings.progress)
        self.problem = problem = self.runtime.problem  # with negated-only tests compiled (see negated.py)
        self.stand_ins = StandIns()
        self.polarity = predicate_polarity(problem.domain, self.runtime.goal())
        # a stream's :domain needs its facts true: a test's or rule's fact that a domain uses is
        # assumed true on stand-ins even if actions use it only negated (discrete_tamp/push:
        # (Pose ?p) of a pushed-to cell, in not-Unsafe only, is what push-direction needs next;
        # left out, the closure had no second push and the problem was called unsolvable)
        for d in self.runtime.decls:
            for atom in d.domain:
                self.polarity.setdefault(atom.predicate, set()).add(True)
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
        # test -> the samplers certifying one of its predicates: such a test on a value one of them
        # made is evaluated at once (see eager)
        self.placing: dict[str, frozenset[str]] = {}
        for d in self.runtime.decls:
            if isinstance(d, StreamDecl) and d.is_test and not d.rule:
                preds = {a.predicate for a in d.certified}
                makers = frozenset(s.name for s in self.runtime.decls if isinstance(s, StreamDecl) and s.outputs
                                   and preds & {a.predicate for a in s.certified})
                if makers:
                    self.placing[d.name] = makers

        self.counts = {"optimistic_searches": 0, "real_searches": 0, "skeletons": 0, "bindings": 0,
                       "incremental_levels": 0, "improved_plans": 0, "loops_refined": 0,
                       "skeleton_plans": 0, "swept": 0, "cut_searches": 0, "relaxed_proofs": 0}
        self.optimistic_cap = OPTIMISTIC_EXPANSIONS  # see search()
        self.work = 0  # search work so far: heuristic evaluations times the task's operators, summed
        self.fruitless = 0
        self.goal_values: frozenset[str] | None = None  # values the goal names (see may_meet_goal)
        self.proof = RelaxedProof(self.runtime, self.polarity)
        self.blocked_states = False  # the last optimistic task kept an action from a failed state
        needs = negated_derived_needs(problem.domain, problem.streams.streams, self.polarity)
        for need in needs:
            log.info("%s called on every real input: 'not %s' rests on the '%s' facts it makes (through '%s')",
                     " and ".join(need.streams) + (" are" if len(need.streams) > 1 else " is"), need.outer,
                     need.predicate, need.inner)
        impls = self.runtime.problem.implementations
        #: streams marked :func:`tamp.eager`: called on every instance of real values, once
        self.marked_eager = frozenset(d.name for d in self.runtime.decls if is_eager(impls.get(d.name)))
        again = frozenset(n for n in self.marked_eager if isinstance(self.decls[n], StreamDecl) and self.decls[n].outputs)
        self.single_calls = SingleCalls(self.runtime, self.eager, frozenset(s for n in needs for s in n.streams), again)
        #: (sampler, inputs) -> the indices of its outputs that a sweep made (see :meth:`sweep`)
        self.swept: dict[tuple[str, tuple[str, ...]], list[int]] = {}
        #: samplers whose outputs only actions and lazily evaluated tests take (no sampler, no
        #: function, no external predicate or test evaluated on every value): a sweep of one makes
        #: no new chains and no evaluations, and each sweep after a death of one calls twice as
        #: many. PDDLStream's pybullet/turtlebots in the fleet corpus domain has its motions' Traj
        #: under an external collision predicate evaluated against every conf: swept so, `three`
        #: seed 0 made 2,388 motions and 32,880 collision calls and timed out (6.5 s without)
        feeds = {a.predicate for d in self.runtime.decls
                 if (isinstance(d, StreamDecl) and d.outputs) or self.eager(Instance(d, ())) for a in d.domain}
        grew = True
        while grew:  # a test whose facts feed one feeds it too (rooms: Conf -> t-inroom -> InRoom -> s-motion)
            grew = False
            for d in self.runtime.decls:
                certified = [d.name] if decl_kind(d) == "predicate" else [a.predicate for a in getattr(d, "certified", ())]
                if feeds.intersection(certified) and not feeds.issuperset(a.predicate for a in d.domain):
                    feeds.update(a.predicate for a in d.domain)
                    grew = True
        self.leaves = frozenset(d.name for d in self.runtime.decls if isinstance(d, StreamDecl) and d.outputs
                                and not feeds & {a.predicate for a in d.certified})
        self.sweeps_of: dict[str, int] = {}  # sampler -> the sweeps after its deaths so far
        #: the valid plan found, while a cheaper one is looked for (returned if the budget ends first)
        self.best: Solution | None = None
        #: a valid plan whose certificate is being computed, with its operators and problem
        self.uncertified: tuple[Solution, tuple, Any] | None = None
        self.last_optimistic: TaskOutcome | None = None
        self.last_problem: Any = None
        self.last_real: Any = None
        self.last_real_task: Any = None  # the grounding of last_real

    def eager(self, inst: Any) -> bool:
        """Evaluate functions and tests used under a negation on every value (closed world stays sound);
        tests used only positively stay lazy: a plan needs them true, so they are checked per skeleton.

        Except a test of a predicate that a sampler certifies of its outputs, on a value such a
        sampler made (``test-supported`` of a pose that ``sample-pose`` drew in another region): it
        would hold only by luck, as for a stand-in of that sampler, which the closure does not
        assume it of, but the value is real, so it is evaluated rather than assumed. Assumed, it
        made searches plan to place a box at a pose drawn for the other bay, one skeleton and one
        search per such pose (examples/bays both seeds 4, 5 and 8: 15, 20 and 15 of 67-81 searches).
        A test or predicate marked :func:`tamp.eager` is evaluated on every value too. An
        instance without inputs asks about the declaration (may any of its instances be eager?)."""
        if inst.kind == "function" or getattr(inst.decl, "rule", False):  # rules cost nothing
            return True
        decl = inst.decl
        if decl.name in self.marked_eager:
            return True
        certified = [decl.name] if inst.kind == "predicate" else [a.predicate for a in decl.certified]
        if any(p in self.eager_kinds for p in certified):
            return True
        makers = self.placing.get(decl.name)
        if makers is None:
            return False
        if not inst.inputs:
            return True
        made_by = self.runtime.made_by
        if not any(made_by.get(x) in makers for x in inst.inputs):
            return False
        facts = ground_atoms(decl.certified, dict(zip(decl.inputs, inst.inputs)))
        return not all(f in self.runtime.facts for f in facts)  # what its maker certified already

    # -- budget -------------------------------------------------------------
    @property
    def iterations(self) -> int:
        return self.budget.iterations

    @iterations.setter
    def iterations(self, value: int) -> None:
        self.budget.iterations = value

    def budget_ok(self) -> bool:
        return self.budget.calls_left(self.runtime)

    def out_of_budget(self) -> str | None:
        """Which budget ran out, or None (and the progress line is updated)."""
        why = self.budget.exceeded(self.runtime)
        if why is None:
            self.progress.update(self.iterations, len(self.runtime.facts), self.runtime.total_calls)
        return why

    def stats(self) -> dict[str, Any]:
        searches = self.counts["optimistic_searches"] + self.counts["real_searches"]
        return {**common_stats(self.settings, self.budget, self.runtime, searches), **self.counts,
                "complexity_limit": self.limit}

    # -- searches -----------------------------------------------------------
    def search(self, optimistic: bool, settings: Settings | None = None,
               max_expansions: float = math.inf, again: bool = False,
               shallow: bool = False, work: float = math.inf) -> tuple[TaskOutcome, Any]:
        """Ground and search the optimistic task (real facts plus the closure at the current
        limit) or the real one; returns the outcome and the closure (None for a real search).
        ``settings`` and ``max_expansions`` override the solve's search and its expansions left;
        ``again`` searches the last real task once more, as it was grounded; ``work`` caps its
        heuristic evaluations times the grounded task's operators (added to :attr:`work`)."""
        cap = self.optimistic_cap if optimistic and not shallow else math.inf
        budget = self.budget.search_budget(min(max_expansions, cap))
        closure = None
        self.blocked_states = False
        timers = self.runtime.timers
        if optimistic:
            with timers.phase("closure"):
                closure = optimistic_closure(self.runtime, self.stand_ins, self.limit, self.polarity, shallow)
            with timers.phase("ground"):
                problem = build_problem(self.runtime, frozenset(closure.facts), closure.values, self.stand_ins.origin)
            self.counts["optimistic_searches"] += 1
            self.last_problem = problem
        elif again:
            problem = self.last_real
            self.counts["real_searches"] += 1
        else:
            with timers.phase("ground"):
                problem = build_problem(self.runtime)
            self.counts["real_searches"] += 1
            self.last_real = problem
        outcome = search_task(problem, self.runtime, settings or self.settings, budget,
                              self.last_real_task if again else None,
                              self.block_failed_states if optimistic and self.runtime.fluent_dead else None,
                              work)
        if optimistic and self.blocked_states:
            assert closure is not None
            closure.incomplete = True  # an action kept from a state may have been needed in another one
        if (optimistic and outcome.status is SearchStatus.TIMEOUT and outcome.expanded >= cap
                and self.out_of_budget() is None):
            assert closure is not None
            log.info("  the optimistic search stopped after %d expansions: no plan at this limit, "
                     "and none proven impossible", outcome.expanded)
            closure.incomplete = True  # not a proof
            self.optimistic_cap *= 2
            self.counts["cut_searches"] += 1
            outcome = replace(outcome, status=SearchStatus.UNSOLVABLE)
        if not optimistic:
            self.last_real_task = outcome.task
        self.budget.searched(outcome.expanded)
        self.work += outcome.evaluated * max(1, len(outcome.task.operators) if outcome.task is not None else 1)
        if optimistic:
            self.last_optimistic = outcome
        return outcome, closure

    def block_failed_states(self, task: Any) -> Any:
        """The optimistic ``task`` without the uses of a fluent stream's stand-ins in the states
        that stream ended in without giving anything (see :mod:`tamp.algorithms.contexts`)."""
        names, decls = self.stand_ins.names, self.decls

        def outputs_of(name: str, inputs: tuple[str, ...]) -> set[str]:
            return {names[key] for key in ((name, inputs, i) for i in range(len(decls[name].outputs))) if key in names}

        task, self.blocked_states = block_failed_contexts(task, self.runtime.fluent_dead, outputs_of,
                                                          lambda name: decls[name].fluents,
                                                          self.runtime.grounder.fact_id)
        return task

    def evaluate(self) -> None:
        """Functions, rules and tests used under a negation on every new value; raises
        :class:`OutOfBudget` if the budget runs out first (a search could then meet a cost with no value)."""
        if not self.single_calls.run(self.budget_ok):
            raise OutOfBudget()

    def real_plan(self, sk: Skeleton | None = None) -> Solution | None:
        """A plan over real values only, or None.

        Tests used only negated are evaluated lazily: the plan found is checked for the ones it
        relies on; if one of them comes back false (a collision, say), search again knowing it.
        Each round evaluates at least one new test, so this ends; the plan returned relies on
        no unevaluated test. A skeleton with fluent streams gives its own bound plan, if valid:
        the facts of its fluent streams hold only in the states they were made for, which a
        search over all facts would not respect. The first search is the solve's own (greedy by default: it follows
        its heuristic and does not weigh the cost of the plan so far). The plan of the skeleton
        ``sk`` just bound, if valid over its values, competes with it: the greedy search over
        every value found so far may take a detour that the skeleton does not (on a mirrored
        boxed layout, it set a box down at its start and picked it up again, 19 steps against
        the skeleton's 16). A weighted A* then looks for a cheaper plan than the better of the
        two over the same values, within ``settings.improve`` expansions.
        """
        if sk is not None and sk.fluent_steps:  # its facts hold in its plan's states only: no search
            return self.bound_plan(sk)
        bound = self.bound_plan(sk) if sk is not None else None  # first: it may evaluate tests
        before = self.budget.expanded
        found = self._valid_real_plan(None, math.inf)
        if bound is not None and (found is None or found.cost is None
                                  or (bound.cost is not None and bound.cost < found.cost - 1e-9)):
            log.info("  the bound skeleton's plan is cheaper than the search's: cost %.4g", bound.cost)
            self.counts["skeleton_plans"] += 1
            found = replace(bound, stats=self.stats())
        search = improvement(self.settings, self.budget.expanded - before)
        if found is None or found.cost is None or search is None:
            return found
        self.best = found
        better = self._valid_real_plan(*search, below=found.cost, again=True)
        if better is not None:
            log.info("  a cheaper plan over the same values: cost %.4g instead of %.4g", better.cost, found.cost)
            self.counts["improved_plans"] += 1
            return replace(better, stats=self.stats())
        return found

    def without_loop(self, found: Solution, binder: Binder) -> Solution:
        """``found``, or a cheaper plan with no loop if ``found`` has one (:meth:`has_loop`).

        The greedy optimistic search commits to its first choices; when one turns out wrong it
        undoes it and plans on, and the plan bound from it repeats the detour: on
        panda_kitchen's platform, seed 0, the tall box went up onto the platform, where the can
        had to go, came back to its start, and went up again (15 steps). A weighted A* (capped
        as for real plans: :func:`improvement`) searches the real values plus one optimistic
        call of each sampler on them (:meth:`shallow_plan`) for a plan cheaper than ``found``,
        and its stream plan is bound; a plan over those values replaces ``found`` if it is
        cheaper, and if it still has a loop the search goes on from it. (Refusing a cheaper plan
        with a loop kept the 13-step plan of a cabbage taken to the stove, the sink and the stove
        again on PDDLStream's kuka domain: in the 10-step one the cabbage is picked with the same
        grasp twice, around its cleaning, and "held with the same grasp again" is a return.) A stream plan that dies (a collision test on values found
        said no) is searched for again, knowing it: :data:`LOOP_ATTEMPTS` bindings in all. The
        search runs only for a plan with a loop: a cheaper optimistic plan is most often just a
        more optimistic one (its stand-ins cost 0), and binding those on blocks2d cost calls and
        made worse plans. Counted, not timed: the same seed gives the same plan."""
        search = improvement(self.settings, self.last_optimistic.expanded if self.last_optimistic else 0)
        if search is None or found.cost is None or not self.has_loop(found):
            return found
        self.best = found
        allowed = max(LOOP_WORK_FLOOR, self.work)  # the refinement costs at most the solve so far
        start = self.work

        def cheaper(than: Solution) -> Skeleton | None:  # within the work left, or None
            left = allowed - (self.work - start)
            return self.shallow_plan(search, than, left) if left > 0 else None

        sk = cheaper(found)
        for _ in range(LOOP_ATTEMPTS):
            if sk is None:
                break
            why = self.out_of_budget()
            if why:
                return self.no_plan(Status.TIMEOUT, f"out of budget ({why})")  # found, saying so
            result = binder.bind(sk)
            self.report_bind(sk, result.status, result.reason)
            if result.status in (BindStatus.DEAD, BindStatus.GIVEN_UP):
                sk = cheaper(found)
                continue
            if result.status is not BindStatus.BOUND:
                continue
            other = self.real_plan(sk)
            if other is not None and other.cost is not None and other.cost < found.cost - 1e-9:
                looped = self.has_loop(other)
                log.info("  a cheaper plan%s: cost %.4g instead of %.4g", " (a loop still)" if looped else " with no loop",
                         other.cost, found.cost)
                self.counts["loops_refined"] += 1
                found = self.best = replace(other, stats=self.stats())
                if not looped:
                    return found
                sk = cheaper(found)  # a cheaper one yet
                continue
            sk.reset()
        return replace(found, stats=self.stats())

    def shallow_plan(self, search: tuple[Settings, int], found: Solution, work: float = math.inf) -> Skeleton | None:
        """The stream plan of an optimistic plan cheaper than ``found`` over the real values and
        one call of each sampler on real inputs, however often it failed (``search``: the
        search's settings and expansion cap; ``work``: its cap on heuristic evaluations times
        operators), or None."""
        assert found.cost is not None
        limit, self.limit = self.limit, math.inf
        try:
            outcome, closure = self.search(optimistic=True, settings=search[0], max_expansions=search[1], shallow=True,
                                           work=work)
        finally:
            self.limit = limit
        if outcome.status is not SearchStatus.SOLVED or outcome.cost is None or not outcome.cost < found.cost - 1e-9:
            return None
        assert outcome.operators is not None
        log.info("  the plan has a loop: binding a cheaper optimistic plan (%.4g against %.4g): %s",
                 outcome.cost, found.cost, self.describe_plan(outcome.operators))
        return skeleton_of(self, outcome.operators, closure, self.last_problem)

    def has_loop(self, found: Solution) -> bool:
        """Whether the plan of ``found`` comes back to a state it was in, or takes one of the
        problem's objects back to a value it had (:func:`tamp.validate.first_return` over the
        fluents that hold a stream's value: a box set down at a pose where it stood, after other
        boxes moved; not a gripper that is empty again, which is no detour), or has a step that
        undoes the object's step before (:func:`tamp.validate.first_undo`: a can set down and
        picked up again with the same grasp, to be set down elsewhere: shelf store seeds 12 and
        13, where the second pick's ``PickedFrom`` hid the return), or moves one object twice in
        a row with nothing else changing between (:func:`tamp.validate.first_double_move`: the
        second pick with another grasp)."""
        assert found.plan is not None
        steps = [(s.action, tuple(self.runtime.name_of(a, "plan") for a in s.args)) for s in found.plan]
        table = self.runtime.table
        fluents = effect_predicates(self.problem.domain)

        def valued(fact: tuple[str, ...]) -> bool:
            return fact[0] in fluents and not all(table.is_symbol(a) for a in fact[1:])

        with self.runtime.timers.phase("validate"):
            states, _ = states_along(self.problem.domain, build_problem(self.runtime), steps)
            symbols = sorted({a for _, args in steps for a in args if table.is_symbol(a)})
            return (first_revisit(states) is not None or first_return(states, symbols, valued) is not None
                    or first_undo(states, symbols, valued) is not None
                    or first_double_move(states, symbols, valued) is not None)

    def _valid_real_plan(self, settings: Settings | None, max_expansions: float,
                         below: float = math.inf, again: bool = False) -> Solution | None:
        """A plan over real values whose lazily evaluated tests hold (see :meth:`real_plan`),
        costing less than ``below``, or None; ``again``: the first search is of the last real
        task as grounded (no test has been evaluated since)."""
        left = max_expansions  # for every round together
        while left > 0:
            outcome, _ = self.search(optimistic=False, settings=settings, max_expansions=left, again=again)
            again = False
            left -= outcome.expanded
            if outcome.status is not SearchStatus.SOLVED or not outcome.cost < below - 1e-9:
                return None
            assert outcome.operators is not None
            if self.negated_tests_hold(outcome.operators, self.last_real):
                return self.certified(Solution(Status.SOLVED, plan_steps(outcome.operators, self.runtime),
                                               outcome.cost, self.stats()), outcome.operators, self.last_real)
        return None

    def fluent_context(self, sk: Skeleton, step: tuple[str, tuple[str, ...]]) -> tuple | None:
        """The facts over a fluent stream's ``:fluents`` predicates in the state where the plan
        first uses the step's outputs; None while a stand-in in those facts is not bound."""
        decl = self.decls[step[0]]
        k = self.first_use(sk, step)
        plan = [(o.name, tuple(sk.binding.get(a, a) for a in o.args)) for o in sk.ops[:k]]
        with self.runtime.timers.phase("validate"):
            states, _ = states_along(self.problem.domain, build_problem(self.runtime), plan)
        facts = tuple(sorted(f for f in states[k] if f[0] in decl.fluents))
        if any(self.stand_ins.is_stand_in(a) for f in facts for a in f[1:]):
            return None
        return facts

    def context_roots(self, sk: Skeleton, step: tuple[str, tuple[str, ...]], context: tuple) -> set[str]:
        """The bound stand-ins of the plan steps before a fluent step's state whose values are
        in that state's facts ``context`` (a block's pose where it stands): sampled afresh when
        the fluent stream runs out in that state. Not every value bound before: an earlier
        move's trajectory stays unless its own state changes (the binder then makes it again),
        which PDDLStream's idtmp needs: its one straight motion per pair of configurations,
        resampled, gave no second path."""
        values = {a for fact in context for a in fact[1:]}
        return {a for o in sk.ops[:self.first_use(sk, step)] for a in o.args
                if a in sk.binding and sk.binding[a] in values}

    def first_use(self, sk: Skeleton, step: tuple[str, tuple[str, ...]]) -> int:
        """The index of the first action of the skeleton's plan that takes one of ``step``'s
        outputs (0 if none does): the state a fluent stream is called for is the one before it."""
        outs = {self.stand_ins.names[(step[0], step[1], i)] for i in range(len(self.decls[step[0]].outputs))}
        return next((i for i, o in enumerate(sk.ops) if outs & set(o.args)), 0)

    def bound_plan(self, sk: Skeleton) -> Solution | None:
        """The skeleton's optimistic plan over its bound values, if it is valid there: the plan
        of a problem with fluent streams, whose facts hold only in the states they were made for."""
        local = sk.local_facts()
        steps = [PlanRef(o.name, tuple(sk.binding.get(a, a) for a in o.args)) for o in sk.ops]
        if not self.fluent_uses_hold(sk, steps, local):
            return None
        self.runtime.evaluate_functions(local)
        with self.runtime.timers.phase("validate"):
            problem = build_problem(self.runtime, frozenset(local))
            result = validate_plan(self.problem.domain, problem, [(s.name, s.args) for s in steps])
        if not result.valid:
            log.info("  the bound plan is not valid: %s", result.message)
            return None
        if not self.negated_tests_hold(tuple(steps), problem):  # type: ignore[arg-type]
            log.info("  the bound plan relies on a test that came back false")
            return None
        with self.runtime.timers.phase("validate"):
            _, costs = states_along(self.problem.domain, problem, [(s.name, s.args) for s in steps])
        table = self.runtime.table
        plan = tuple(PlanStep(s.name, tuple(table.value(a) for a in s.args), c) for s, c in zip(steps, costs))
        return self.certified(Solution(Status.SOLVED, plan, result.cost, self.stats()), tuple(steps), problem)

    def certified(self, found: Solution, ops: tuple, problem: Any) -> Solution:
        """``found`` (a valid plan over real values) with its certificate. It is kept as
        :attr:`uncertified` while the certificate is computed: a solve stopped then returns it
        (:meth:`no_plan`), certified within what :func:`certify_late` allows or without."""
        self.uncertified = (found, ops, problem)
        certificate = certificate_of(ops, self.runtime, problem)
        self.uncertified = None
        return replace(found, certificate=certificate)

    def fluent_uses_hold(self, sk: Skeleton, steps: list, local: set) -> bool:
        """Make every use of a fluent step's outputs valid in the state it is used in: the plan
        may use one step twice (the same motion between the same configurations, before and
        after a block was moved), and its outputs were made for the first of those states only.
        A later use in another state takes the stream's output for that state (called if
        needed), in ``steps`` and ``local``; False if the stream has none there, or if another
        step is computed from those outputs (it cannot be given two values). PDDLStream's
        idtmp, focused, seed 3, carried a block down onto another with a motion made before that
        block stood there."""
        if not sk.fluent_instances:
            return True
        names = self.stand_ins.names
        outs = {step: [names[(step[0], step[1], i)] for i in range(len(self.decls[step[0]].outputs))]
                for step in sk.fluent_instances}
        states = None
        for k, op in enumerate(sk.ops):
            for step, inst in sk.fluent_instances.items():
                if not set(outs[step]) & set(op.args):
                    continue
                if states is None:
                    with self.runtime.timers.phase("validate"):
                        states, _ = states_along(self.problem.domain, build_problem(self.runtime),
                                                 [(s.name, s.args) for s in steps])
                decl = self.decls[step[0]]
                context = tuple(sorted(f for f in states[k] if f[0] in decl.fluents))
                if context == inst.context:
                    continue
                if any(set(outs[step]) & set(other[1]) for other in sk.steps):
                    log.info("  the bound plan uses %s in two states, and a value is computed from it", step[0])
                    return False
                again = self.runtime.get_instance(decl, inst.inputs, local, context)
                if again is not None and not again.outputs and not again.exhausted and self.budget_ok():
                    self.runtime.call(again)
                if again is None or not again.outputs:
                    log.info("  the bound plan uses %s again in a state where it has no output: %s",
                             self.runtime.call_text(step[0], inst.inputs), "no call" if again is None else "none")
                    return False
                value = dict(zip(outs[step], again.outputs[0]))
                steps[k] = PlanRef(op.name, tuple(value.get(a, b) for a, b in zip(op.args, steps[k].args)))
                local |= set(again.local)
                states = None  # its outputs may change the states after it
        return True

    def negated_tests_hold(self, ops: tuple[Operator, ...], problem: Any) -> bool:
        """Evaluate the negated-only tests ``ops`` relies on; False if one came back false."""
        if not self.negated_tests:
            return True
        ok = True
        with self.runtime.timers.phase("validate"):
            relied = relied_atoms(self.problem.domain, problem, ops)
        for atom, value in relied.items():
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

    def no_plan(self, status: Status, why: str) -> Solution:
        """No plan, saying ``why``; but once a valid plan was found (the budget ran out, or a
        stop came, while a cheaper one was looked for), that plan, saying that the search for a
        cheaper one was cut short and why: a plan found is never lost."""
        if self.uncertified is not None:  # stopped while a plan's certificate was computed
            found, ops, problem = self.uncertified
            self.uncertified = None
            if self.best is None or (found.cost is not None and self.best.cost is not None
                                     and found.cost < self.best.cost - 1e-9):  # the better of the two
                certificate, note = certify_late(ops, self.runtime, problem, self.settings.max_time)
                return replace(found, stats=self.stats(), certificate=certificate, message=cut_short(why) + note)
        if self.best is not None:  # why the search stopped; not what is known of why no plan was found
            return replace(self.best, stats=self.stats(), message=cut_short(why))
        return Solution(status, None, None, self.stats(), why)

    def unsolvable_or_grow(self, closure: Any) -> Solution | None:
        """After an optimistic search found nothing: prove unsolvable, or raise the complexity limit.

        Every few fruitless limits, one incremental level is sampled as well (each live sampler
        called once): optimistic stand-ins can never equal a specific value that a goal names,
        so this keeps the optimistic algorithms as complete as the incremental one.
        """
        if closure is not None and not closure.pruned and not closure.incomplete and not self.may_meet_goal(closure):
            errors = stream_errors(self.runtime)
            if errors:  # the streams that raised might have produced what is missing: no proof
                return self.no_plan(Status.FAILED, "no plan found, and none can be proven impossible because "
                                    "streams failed with errors: " + "; ".join(errors) + "; "
                                    + explain_failure(self, proven=True))
            wild = sorted(name for name, st in self.runtime.stats.items() if st.wild_facts)
            if wild:  # the closure foresees only declared facts; these streams give others
                return self.no_plan(Status.FAILED, "no plan found, and none can be proven impossible because "
                                    f"streams gave wild facts ({', '.join(wild)}), which the optimistic closure "
                                    "cannot foresee from calls not made (the incremental algorithm makes them all); "
                                    + explain_failure(self, proven=True))
            return self.no_plan(Status.UNSOLVABLE, explain_failure(self, proven=True))
        proven = self.relaxed_proof(closure)
        if proven is not None:
            return proven
        self.limit += 1
        self.fruitless += 1
        if self.fruitless >= FRUITLESS_LIMITS:
            self.fruitless = 0
            self.runtime.instantiate()
            for inst in self.runtime.pending(("stream",)):
                if not self.budget_ok():
                    break
                self.runtime.call(inst)
            self.evaluate()
            self.counts["incremental_levels"] += 1
        return None

    def relaxed_proof(self, closure: Any) -> Solution | None:
        """Unsolvable, if the goal is out of reach whatever the samplers still give (see
        :mod:`tamp.algorithms.proof`)."""
        if closure is None or self.limit < PROOF_LIMIT:
            return None
        unreachable = self.proof.unreachable()
        self.counts["relaxed_proofs"] = self.proof.tries
        if not unreachable:
            return None
        return self.no_plan(Status.UNSOLVABLE, self.proof.message(unreachable) + "; " + explain_failure(self))

    def may_meet_goal(self, closure: Any) -> bool:
        """The goal names a value (a pose, a conf) and the closure has stand-ins: a sampler's
        real output may equal that value, which a stand-in never does, so no optimistic plan is
        no proof (discrete_tamp/push: b0 must reach the cell (2, 0), which only pushes reach;
        called unsolvable while the closure lacked the second push)."""
        if self.goal_values is None:
            self.goal_values = goal_values(self.runtime)
        if not self.goal_values:
            return False
        is_stand_in = self.stand_ins.is_stand_in
        return any(is_stand_in(x) for f in closure.facts for x in f[1:])

    def sweep(self, culprit: Any, calls: int) -> None:
        """After a skeleton died on ``culprit``, an instance of a sampler on values already known,
        call up to ``calls`` instances of the same sampler on known values that were never called
        (those sharing the most inputs with ``culprit`` first).

        A leaf sampler (:attr:`leaves`: no sampler, function or eager external takes its
        outputs) is swept at least once per death and twice as far after each
        (``SWEEP_DOUBLINGS``), and an instance of it that gave
        an output is called once more: such a sweep makes no new chains, and on a roadmap whose
        tracks are computed between any two configurations most pairs fail, one skeleton each
        otherwise (``tests/corpus/doorway`` with ``edge`` left lazy, adaptive, seeds 0-2 at 60 s:
        3 of 9 runs solved before, 910 searches on ``doorway``; 9 of 9 since, 35 searches and
        2.3 s; PDDLStream's ``namo`` with 60 confs: 3 of 5 in a median 58 s before, 5 of 5 in
        2.4 s)."""
        decl = culprit.decl
        impl = self.runtime.problem.implementations.get(decl.name)
        if is_costly(impl) or getattr(decl, "fluents", ()):
            return
        if decl.name in self.leaves:
            k = self.sweeps_of[decl.name] = self.sweeps_of.get(decl.name, 0) + 1
            calls = max(calls, 1) << min(k - 1, SWEEP_DOUBLINGS)
        if calls <= 0:
            return
        mine = set(culprit.inputs)
        todo = self._neighbours(culprit) if self.runtime.made.get(decl.name, 0) > SWEEP_ALL_UP_TO else []
        if len(todo) < calls:  # every instance on known values
            self.runtime.instantiate(lambda d: d.name == decl.name)
            todo = [i for i in self.runtime.instances.values()
                    if i.decl.name == decl.name and i.calls == 0 and not i.exhausted]
        todo.sort(key=lambda i: -len(mine & set(i.inputs)))
        called = 0
        for inst in todo[:calls]:
            if not self.budget_ok():
                break
            before = len(inst.outputs)
            self.runtime.call(inst)
            called += 1
            if decl.name in self.leaves and inst.outputs and not inst.exhausted and self.budget_ok():
                self.runtime.call(inst)  # as for an eager stream: a one-output instance is then done
                called += 1
            if len(inst.outputs) > before:
                self.swept.setdefault((decl.name, inst.inputs), []).extend(range(before, len(inst.outputs)))
        if called:
            log.info("  called %d more instance(s) of %s on known values", called, decl.name)
            self.counts["swept"] += called
            self.evaluate()

    def _neighbours(self, culprit: Any) -> list[Any]:
        """The instances of ``culprit``'s stream never called that differ from it in one input
        (the domain holding over the known facts), in the order of the instances: those
        :meth:`sweep` calls first, found without making every instance on known values (a
        stream whose domain pairs every level with every stock has millions)."""
        decl, runtime = culprit.decl, self.runtime
        params, inputs = decl.params, culprit.inputs
        bound = {x for a in decl.domain for x in a.args}
        found: dict[tuple[str, ...], Any] = {}
        for i, p in enumerate(params):
            if p not in bound:
                continue
            partial = {q: v for q, v in zip(params, inputs) if q != p}
            for b in bindings(decl.domain, runtime.facts, partial):
                other = inputs[:i] + (b[p],) + inputs[i + 1:]
                if other == inputs or other in found:
                    continue
                inst = runtime.get_instance(decl, other)
                if inst is not None and inst.calls == 0 and not inst.exhausted:
                    found[other] = inst
        return sorted(found.values(), key=lambda inst: inst.serial)

    def describe_plan(self, ops: tuple[Operator, ...]) -> str:
        """An optimistic plan for ``-v``: real objects with their values, stand-ins by name."""
        table = self.runtime.table
        if not ops:
            return "(empty: the goal holds if assumed tests hold)"
        return " ".join("(" + " ".join([o.name] + [table.describe(a, 24) for a in o.args]) + ")" for o in ops)

    def report_bind(self, sk: Skeleton, status: BindStatus, reason: str) -> None:
        log.info("  stream plan: %s", sk.describe())
        log.info("  binding: %s%s", status.value, f" ({reason})" if reason else "")


def solve_focused(problem: TampProblem, settings: Settings) -> Solution:
    """Solve with ``settings.algorithm`` = 'focused' or 'adaptive'."""
    state = Optimistic(problem, settings)

    def body() -> Solution:
        state.evaluate()
        return _focused(state) if settings.algorithm == "focused" else _adaptive(state)

    try:
        return guarded(settings, body, state.no_plan, lambda: explain_failure(state),
                       lambda: state.budget.exceeded(state.runtime))
    finally:
        state.progress.close()
        state.runtime.close()


def _focused(state: Optimistic) -> Solution:
    """One optimistic search, then its stream plan bound (tried again while a draw is refused, up
    to the adaptive grant for that search's work), then the real search."""
    binder = Binder(state)
    while True:
        why = state.out_of_budget()
        if why:
            return state.no_plan(Status.TIMEOUT, f"out of budget ({why}); " + explain_failure(state))
        state.iterations += 1
        outcome, closure = state.search(optimistic=True)
        if outcome.status is SearchStatus.TIMEOUT:
            return state.no_plan(Status.TIMEOUT, f"out of budget ({state.budget.search_stopped()}); "
                                 + explain_failure(state))
        if outcome.status is not SearchStatus.SOLVED:
            log.info("iteration %d: no optimistic plan at complexity limit %d", state.iterations, state.limit)
            result = state.unsolvable_or_grow(closure)
            if result is not None:
                return result
            continue
        assert outcome.operators is not None
        state.fruitless = 0
        log.info("iteration %d: optimistic plan: %s", state.iterations, state.describe_plan(outcome.operators))
        sk = skeleton_of(state, outcome.operators, closure, state.last_problem)
        bound = sk is None
        # a binding that failed (a draw refused, no instance dead) is tried again before the next
        # search, as often as the adaptive algorithm grants a skeleton for a search of this work
        work = outcome.expanded + (len(outcome.task.operators) if outcome.task is not None else 0)
        attempts = min(MAX_ATTEMPTS_PER_ROUND, ATTEMPTS_PER_ROUND + work // WORK_PER_ATTEMPT)
        while sk is not None and attempts > 0 and not state.out_of_budget():
            attempts -= 1
            result = binder.bind(sk)
            state.report_bind(sk, result.status, result.reason)
            bound = result.status is BindStatus.BOUND
            if result.status is BindStatus.DEAD and result.culprit is not None \
                    and result.culprit.decl.name in state.leaves:
                state.sweep(result.culprit, work // WORK_PER_ATTEMPT)
            if result.status is not BindStatus.FAILED:
                break
            sk.attempts += 1
        if bound:
            found = state.real_plan(sk)
            if found is not None:
                return state.without_loop(found, binder)
            log.info("  no real plan over the bound values yet")


#: a skeleton bound this many times with no real plan over its values (its plan is not valid
#: there and no search over every value found one) is given up; a later search may propose it
#: again, its samplers' stand-ins deeper by the calls made. In the ``fleet`` corpus domain a
#: plan that parks a robot in the corridor while another passes it was bound again and again,
#: each time with a new corridor conf that the passing motion hit, until the time ran out
#: (``swap``: 0 of 5 seeds at 30 s; 5 of 5, median 4.6 s, with it)
INVALID_GIVE_UP_AFTER = 8


def _adaptive(state: Optimistic) -> Solution:
    """Alternate between optimistic searches, which queue new skeletons, and binding queued ones
    (the least visited first); each search grants every skeleton attempts in proportion to the
    search's work, counted rather than timed, so that the same seed gives the same plan."""
    queue = SkeletonQueue()
    binder = Binder(state)
    searched_version: tuple[int, int] | None = None
    work = 0
    while True:
        why = state.out_of_budget()
        if why:
            return state.no_plan(Status.TIMEOUT, f"out of budget ({why}); " + explain_failure(state))
        state.iterations += 1
        version = (state.runtime.total_calls, state.limit)
        sk = queue.next()
        if sk is None:
            if version == searched_version:
                state.limit += 1  # nothing new to search with and nothing queued: look deeper
                continue
            searched_version = version
            outcome, closure = state.search(optimistic=True)
            work = outcome.expanded + (len(outcome.task.operators) if outcome.task is not None else 0)
            grant = min(MAX_ATTEMPTS_PER_ROUND, ATTEMPTS_PER_ROUND + work // WORK_PER_ATTEMPT)
            queue.grant(grant)
            if outcome.status is SearchStatus.TIMEOUT:
                return state.no_plan(Status.TIMEOUT, f"out of budget ({state.budget.search_stopped()}); "
                                 + explain_failure(state))
            if outcome.status is not SearchStatus.SOLVED:
                log.info("iteration %d: no optimistic plan at complexity limit %d (%d skeleton(s) queued)",
                         state.iterations, state.limit, len(queue))
                if not len(queue):
                    result = state.unsolvable_or_grow(closure)
                    if result is not None:
                        return result
                else:
                    state.limit += 1  # the queued skeletons may all be hard: look deeper meanwhile
                continue
            assert outcome.operators is not None
            state.fruitless = 0
            log.info("iteration %d: optimistic plan: %s", state.iterations, state.describe_plan(outcome.operators))
            new = skeleton_of(state, outcome.operators, closure, state.last_problem)
            if new is None:
                found = state.real_plan()
                if found is not None:
                    return state.without_loop(found, binder)
                continue
            if queue.add(new, grant):
                log.info("  queued stream plan %d: %s", new.created, new.describe())
            continue
        result = binder.bind(sk)
        log.info("iteration %d: bind stream plan %d (attempt %d): %s%s", state.iterations, sk.created,
                 sk.attempts + 1, result.status.value, f" ({result.reason})" if result.reason else "")
        if result.status is BindStatus.BOUND:
            found = state.real_plan(sk)
            if found is not None:
                return state.without_loop(found, binder)
            sk.failures["no real plan"] = sk.failures.get("no real plan", 0) + 1
            if sk.failures["no real plan"] >= INVALID_GIVE_UP_AFTER:
                log.info("  no real plan over the bound values, %d times: given up", INVALID_GIVE_UP_AFTER)
                queue.drop(sk)
                continue
            log.info("  no real plan over the bound values: sampling afresh")
            sk.reset()  # the values did not work together: sample afresh next time
            sk.attempts += 1
        elif result.status in (BindStatus.DEAD, BindStatus.GIVEN_UP):
            queue.drop(sk)
            if result.culprit is not None:
                state.sweep(result.culprit, work // WORK_PER_ATTEMPT)
        else:
            sk.attempts += 1

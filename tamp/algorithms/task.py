"""From known facts to a planning task, and from a found plan back to the user's values."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Any, Callable, Iterable

from tamp.algorithms.runtime import StreamRuntime
from tamp.errors import MissingValueError, PDDLError, ProblemDefinitionError
from tamp.grounding import normalize
from tamp.pddl.formulas import (
    NEGATED_TEST_PREFIX, And, Atom, Exists, ForAll, Formula, Imply, Increase, Not, Or, TypedVar, walk,
)
from tamp.pddl.model import Problem
from tamp.pddl.stream_parser import effect_predicates
from tamp.planners import Budget, SearchStatus, run_search, search_weight
from tamp.planners.task import GroundTask, Operator, replay_plan
from tamp.settings import Settings
from tamp.solution import PlanStep
from tamp.validate import validate_plan


@dataclass(frozen=True)
class TaskOutcome:
    """One search over the facts known so far."""

    status: SearchStatus
    operators: tuple[Operator, ...] | None
    cost: float | None
    task: GroundTask | None
    unreachable_goals: tuple[str, ...]
    time: float
    expanded: int
    evaluated: int = 0  # heuristic evaluations


def goal_formula(goal: Any, runtime: StreamRuntime, scope: frozenset[str] = frozenset()) -> Formula:
    """The goal tuples of problem.py as a formula over PDDL names."""
    head = goal[0].lower()
    if head == "and":
        return And(tuple(goal_formula(g, runtime, scope) for g in goal[1:]))
    if head == "or":
        return Or(tuple(goal_formula(g, runtime, scope) for g in goal[1:]))
    if head == "not":
        return Not(goal_formula(goal[1], runtime, scope))
    if head == "imply":
        return Imply(goal_formula(goal[1], runtime, scope), goal_formula(goal[2], runtime, scope))
    if head in ("exists", "forall"):
        params = []
        for v in goal[1]:
            name, _, tname = (p.strip().lower() for p in v.partition(" - "))
            params.append(TypedVar(name, (tname or "object",)))
        body = goal_formula(goal[2], runtime, scope | {p.name for p in params})
        return Exists(tuple(params), body) if head == "exists" else ForAll(tuple(params), body)
    args = []
    for a in goal[1:]:
        if isinstance(a, str) and a.lower() in scope:
            args.append(a.lower())
        else:
            args.append(runtime.name_of(a, "goal"))
    return Atom(head, tuple(args))


def has_increase(effect: Any) -> bool:
    """Whether ``effect`` increases total-cost anywhere."""
    return any(isinstance(n, Increase) for n in walk(effect))


def uses_costs(runtime: StreamRuntime) -> bool:
    """Whether any action increases total-cost (then plans minimize it)."""
    return any(has_increase(a.effect) for a in runtime.problem.domain.actions)


def build_problem(runtime: StreamRuntime, extra_facts: frozenset[tuple[str, ...]] = frozenset(),
                  extra_values: dict[tuple[str, ...], float] | None = None,
                  extra_objects: Iterable[str] = ()) -> Problem:
    """The PDDL problem of the facts known now, plus optional optimistic facts, values and objects."""
    domain = runtime.problem.domain
    objects: dict[str, str] = {name: "object" for name in extra_objects}
    for name in runtime.table.names():
        if name in domain.constants:
            objects[name] = domain.constants[name]
        elif runtime.table.is_symbol(name):
            objects[name] = runtime.problem.object_types.get(name, "object")
        else:
            objects[name] = "object"
    init = _real_init(runtime) | frozenset(_atoms(runtime, extra_facts))
    values = dict(runtime.function_values)
    if extra_values:
        values.update(extra_values)
    goal = runtime.goal()
    return Problem(runtime.problem.name, domain.name, objects, init, values, goal,
                   metric=uses_costs(runtime), filename=runtime.problem.source)


def _atoms(runtime: StreamRuntime, facts: Iterable[tuple[str, ...]]) -> list[Atom]:
    """``facts`` as atoms, each made once per solve (a closure's facts recur in every search)."""
    cache = runtime.atoms
    out = []
    for f in facts:
        atom = cache.get(f)
        if atom is None:
            atom = cache[f] = Atom(f[0], f[1:])
        out.append(atom)
    return out


def _real_init(runtime: StreamRuntime) -> frozenset[Atom]:
    """The known facts as atoms (not equalities), made again only when facts were added."""
    count, init = runtime.real_init
    if count != len(runtime.facts):
        init = frozenset(_atoms(runtime, (f for f in runtime.facts if f[0] != "=")))
        runtime.real_init = (len(runtime.facts), init)
    return init


def search_task(problem: Problem, runtime: StreamRuntime, settings: Settings, budget: Budget,
                task: GroundTask | None = None,
                constrain: Callable[[GroundTask], GroundTask] | None = None,
                work: float = math.inf) -> TaskOutcome:
    """Ground and search ``problem`` (or search ``task``, its grounding, again); the plan is
    replayed on the grounded task before it is returned. ``constrain`` changes the grounded
    task before the search (see :mod:`tamp.algorithms.contexts`); ``work`` caps the search's
    heuristic evaluations times the grounded task's operators."""
    start = time.perf_counter()
    if task is not None:
        return _search_ground(task, runtime, settings, budget, start)
    try:
        with runtime.timers.phase("ground"):
            grounding = runtime.grounder.ground(normalize(runtime.problem.domain, problem))
    except MissingValueError as err:
        raise ProblemDefinitionError(
            f"{err.message} (an action uses a cost function outside the :domain of its declaration?)") from None
    except PDDLError as err:
        raise ProblemDefinitionError(err.message) from None
    task = grounding.task if constrain is None else constrain(grounding.task)
    if work < math.inf:
        budget = replace(budget, max_evaluations=max(1, int(work // max(1, len(task.operators)))))
    if grounding.unreachable_goals:
        conditional = runtime.problem.streams.conditional
        goals = grounding.unreachable_goals if conditional is None else \
            tuple(conditional.plain(g) for g in grounding.unreachable_goals)
        return TaskOutcome(SearchStatus.UNSOLVABLE, None, None, task, goals, time.perf_counter() - start, 0)
    return _search_ground(task, runtime, settings, budget, start)


def _search_ground(task: GroundTask, runtime: StreamRuntime, settings: Settings, budget: Budget,
                   start: float) -> TaskOutcome:
    with runtime.timers.phase("search"):
        result = run_search(task, settings.search, settings.heuristic, settings.weight, budget)
    ops = None
    if result.plan is not None:
        problem_found = replay_plan(task, result.plan)
        if problem_found is not None:
            raise AssertionError(f"internal error: plan fails on the grounded task: {problem_found}")
        ops = tuple(task.operators[i] for i in result.plan)
    return TaskOutcome(result.status, ops, result.cost, task, (), time.perf_counter() - start,
                       result.stats.expanded, result.stats.evaluated)


IMPROVE_WEIGHT = 2.0  # the weighted A* that looks for a cheaper plan over the real values found
IMPROVE_FACTOR, IMPROVE_FLOOR = 20, 2000  # ...within max(FLOOR, FACTOR x the first search's expansions)


def improvement(settings: Settings, first_expanded: int) -> tuple[Settings, int] | None:
    """The search that looks for a cheaper plan over the same real values once the solve's own
    search found one (its settings and expansion cap), or None when there is none to make:
    ``settings.improve`` is 0, or the solve's search already weighs costs (w <= 2). Counted
    expansions, not time (the same seed gives the same plan), and at most a few times the first
    search's, so that a task the greedy search found easy stays cheap."""
    if not settings.improve or search_weight(settings.search, settings.weight) <= IMPROVE_WEIGHT:
        return None
    cap = min(settings.improve, max(IMPROVE_FLOOR, IMPROVE_FACTOR * first_expanded))
    return settings.with_(search="eager", weight=IMPROVE_WEIGHT), int(cap)


def plan_steps(ops: tuple[Operator, ...], runtime: StreamRuntime) -> tuple[PlanStep, ...]:
    """Operators over PDDL names as steps over the user's values."""
    return tuple(PlanStep(o.name, tuple(runtime.table.value(a) for a in o.args), o.cost) for o in ops)



def relied_atoms(domain: Any, problem: Problem, ops: tuple[Operator, ...]) -> dict[tuple[str, ...], bool]:
    """Every basic atom the lifted validator looks up while checking ``ops``, with its value
    (in the order looked up): the facts a plan relies on, and the absences it relies on."""
    relied: dict[tuple[str, ...], bool] = {}
    validate_plan(domain, problem, [(o.name, o.args) for o in ops],
                  observe=lambda atom, value: relied.setdefault(atom, value))
    return relied


def plan_certificate(ops: tuple[Operator, ...], runtime: StreamRuntime,
                     problem: Problem | None = None) -> tuple[tuple[Any, ...], ...]:
    """The static facts (initial or certified by streams) that the plan's preconditions and goal
    rely on, over the user's values: what must stay true for the plan to stay valid. ``problem``
    is the real PDDL problem the plan was found in (built again if not given)."""
    domain = runtime.problem.domain
    fluents = effect_predicates(domain) | set(domain.derived)
    relied = relied_atoms(domain, problem or build_problem(runtime), ops)
    atoms = [atom for atom, value in relied.items()
             if value and atom[0] not in fluents and not atom[0].startswith(NEGATED_TEST_PREFIX)]
    conditional = runtime.problem.streams.conditional
    if conditional is not None:  # the stream file's facts, not their compiled names
        atoms = list(dict.fromkeys(f for atom in atoms for f in conditional.original(atom)))
    return tuple((atom[0],) + tuple(runtime.table.value(a) for a in atom[1:]) for atom in atoms)

"""Classical planning in one call: PDDL in, a :class:`~tamp.solution.Solution` out."""
from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

from tamp.errors import TampError
from tamp.grounding import ground, normalize
from tamp.pddl import Domain, Problem, parse_domain, parse_problem
from tamp.planners import Budget, SearchStatus, run_search
from tamp.planners.task import replay_plan
from tamp.settings import Settings
from tamp.solution import PlanStep, Solution
from tamp.status import Status
from tamp.validate import validate_plan

log = logging.getLogger(__name__)


def read_source(source: str | Path, kind: str) -> tuple[str, str]:
    """(text, name) from a path or from PDDL text (a string containing '(')."""
    if isinstance(source, str) and "(" in source:
        return source, f"<{kind}>"
    path = Path(source)
    try:
        return path.read_text(), str(path)
    except FileNotFoundError:
        raise TampError(f"{kind} file not found: {path}") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise TampError(f"cannot read {kind} file {path}: {exc}") from None


def load_pddl(domain: str | Path, problem: str | Path) -> tuple[Domain, Problem]:
    """Parse a domain and a problem given as paths or as PDDL text."""
    dtext, dname = read_source(domain, "domain")
    ptext, pname = read_source(problem, "problem")
    d = parse_domain(dtext, dname)
    return d, parse_problem(ptext, d, pname)


def plan_pddl(domain: str | Path, problem: str | Path, settings: Settings | None = None, **options: Any) -> Solution:
    """Plan for a PDDL ``problem`` of ``domain`` (paths or PDDL text).

    ``options`` override fields of ``settings`` (see :class:`~tamp.settings.Settings`: ``search``,
    ``heuristic``, ``weight``, ``max_time``, ``max_expansions``, ``validate``). Raises
    :class:`~tamp.errors.TampError` on bad input. The plan returned has been replayed on the
    grounded task and, with ``validate``, checked by the independent lifted validator.
    """
    settings = Settings.of(settings, **options)
    search, heuristic, weight = settings.search, settings.heuristic, settings.weight
    budget = Budget(max_time=settings.max_time, max_expansions=settings.max_expansions)
    t0 = time.perf_counter()
    d, p = load_pddl(domain, problem)
    t1 = time.perf_counter()
    grounding = ground(normalize(d, p))
    t2 = time.perf_counter()
    task = grounding.task
    stats: dict[str, Any] = {
        "search": search, "heuristic": heuristic, "weight": weight,
        "parse_time": round(t1 - t0, 6), "ground_time": round(t2 - t1, 6),
        "facts": len(task.facts), "operators": len(task.operators),
        "axioms": sum(len(s) for s in task.strata), "reachable_atoms": grounding.reachable_atoms,
    }
    log.info("grounded: %d facts, %d operators, %d axiom rules in %.3fs", len(task.facts),
             len(task.operators), stats["axioms"], t2 - t1)
    if grounding.unreachable_goals:
        stats["total_time"] = round(time.perf_counter() - t0, 6)
        shown = ", ".join(grounding.unreachable_goals[:10])
        return Solution(Status.UNSOLVABLE, None, None, stats,
                          f"goal facts unreachable even ignoring deletes: {shown}")
    try:
        result = run_search(task, search, heuristic, weight, budget)
    except KeyboardInterrupt:
        stats["total_time"] = round(time.perf_counter() - t0, 6)
        return Solution(Status.INTERRUPTED, None, None, stats, "interrupted")
    stats.update(result.stats.as_dict())
    stats["total_time"] = round(time.perf_counter() - t0, 6)
    if result.status is SearchStatus.UNSOLVABLE:
        return Solution(Status.UNSOLVABLE, None, None, stats, "the reachable state space was exhausted")
    if result.status is SearchStatus.TIMEOUT:
        return Solution(Status.TIMEOUT, None, None, stats, "out of budget before a plan was found")
    assert result.plan is not None
    problem_found = replay_plan(task, result.plan)
    if problem_found is not None:
        raise AssertionError(f"internal error: the plan found fails on the grounded task: {problem_found}")
    ops = [task.operators[i] for i in result.plan]
    steps = tuple(PlanStep(o.name, o.args, o.cost) for o in ops)
    if settings.validate:
        v = validate_plan(d, p, [(s.action, s.args) for s in steps])
        if not v.valid:
            raise AssertionError(f"internal error: the plan found fails validation: {v.message}")
    return Solution(Status.SOLVED, steps, result.cost, stats)

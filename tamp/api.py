"""The public Python API: :func:`solve` a problem, :func:`plan` a classical PDDL task."""
from __future__ import annotations

from dataclasses import replace
from typing import Any

from tamp.errors import TampError
from tamp.algorithms.incremental import solve_incremental
from tamp.loading import seed_everything
from tamp.problem import TampProblem
from tamp.settings import Settings
from tamp.solution import Solution


def solve(problem: TampProblem, settings: Settings | None = None, **options: Any) -> Solution:
    """Solve a TAMP ``problem``; ``options`` override fields of ``settings`` (see :class:`Settings`).

    Returns a :class:`Solution` with the status, the plan over the user's own
    values, its cost and the statistics; bad input raises :class:`TampError`.
    """
    settings = (settings or Settings()).with_(**options) if options else (settings or Settings())
    seed_everything(settings.seed)
    if settings.algorithm == "incremental":
        return with_domain_statistics(problem, solve_incremental(problem, settings))
    from tamp.algorithms.focused import solve_focused

    solution = solve_focused(problem, settings)
    return with_domain_statistics(problem, solution)


def with_domain_statistics(problem: TampProblem, solution: Solution) -> Solution:
    """Add problem.py's own ``statistics()`` (e.g. IK and motion timings) under ``stats['domain']``."""
    hook = problem.hooks.get("statistics")
    if hook is None:
        return solution
    return replace(solution, stats={**solution.stats, "domain": hook()})


def check_plan(problem: TampProblem, solution: Solution) -> list[str]:
    """Replay ``solution``'s plan with problem.py's ``check`` hook (for robot domains: in a fresh
    copy of the world, every step checked for collisions, the goal checked at the end).
    Returns the problems found: empty means the plan is good. Raises if there is no hook."""
    hook = problem.hooks.get("check")
    if hook is None:
        raise TampError(f"problem '{problem.name}' has no check(plan) function in its problem.py")
    if solution.plan is None:
        raise TampError("the solution has no plan to check")
    return list(hook(solution.plan))


def render_plan(problem: TampProblem, solution: Solution, path: str) -> str:
    """Draw ``solution``'s plan to ``path`` with problem.py's ``render`` hook; returns the file written."""
    hook = problem.hooks.get("render")
    if hook is None:
        raise TampError(f"problem '{problem.name}' has no render(plan, path) function in its problem.py")
    if solution.plan is None:
        raise TampError("the solution has no plan to draw")
    return str(hook(solution.plan, path))

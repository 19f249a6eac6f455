"""The public Python API: :func:`solve` a TAMP problem, :func:`check_plan` and :func:`render_plan` with
problem.py's hooks (classical PDDL planning is :func:`tamp.planning.plan_pddl`)."""
from __future__ import annotations

import logging
import os
import math
import threading
from dataclasses import replace
from typing import Any

from tamp.errors import TampError
from tamp.algorithms.incremental import solve_incremental
from tamp.loading import SOLVES, seed_everything
from tamp.problem import TampProblem
from tamp.settings import Settings
from tamp.solution import Solution
from tamp.status import Status
from tamp.watchdog import hard_deadline


def solve(problem: TampProblem, settings: Settings | None = None, **options: Any) -> Solution:
    """Solve a TAMP ``problem``; ``options`` override fields of ``settings`` (see :class:`Settings`).

    Returns a :class:`Solution` with the status, the plan over the user's own
    values, its cost and the statistics; bad input raises :class:`TampError`.
    """
    settings = Settings.of(settings, **options)
    if (threading.current_thread() is not threading.main_thread() and math.isfinite(settings.max_time)
            and settings.isolation == "auto"):
        # no signal reaches this thread: a stream blocked in C code (time.sleep, a C extension) could not
        # be stopped in-process, so every stream call runs in a worker process, killed at its limit
        log.info("solving outside the main thread with a time budget: stream calls run in a worker process")
        settings = settings.with_(isolation="process")
    # a stream that defeats even the escalated in-process interruption is named in the log (the CLI
    # ends the process a second earlier; a library cannot)
    with SOLVES, hard_deadline(settings.max_time, lambda status, why: log.error("%s", why), stop_process=False,
                               after=1.0):
        return _solve(problem, settings)


log = logging.getLogger("tamp")


def _solve(problem: TampProblem, settings: Settings) -> Solution:
    seed_everything(settings.seed)
    if settings.algorithm == "incremental":
        return with_domain_statistics(problem, solve_incremental(problem, settings))
    from tamp.algorithms.focused import solve_focused

    solution = solve_focused(problem, settings)
    return with_domain_statistics(problem, solution)


def with_domain_statistics(problem: TampProblem, solution: Solution) -> Solution:
    """Add problem.py's own ``statistics()`` (e.g. IK and motion timings) under ``stats['domain']``
    and, for a plan, its ``plan_statistics(plan)`` (e.g. the plan's duration) under ``stats['plan']``."""
    stats = dict(solution.stats)
    if "statistics" in problem.hooks:
        stats["domain"] = call_hook(problem, "statistics")
    if "plan_statistics" in problem.hooks and solution.solved and solution.plan is not None:
        found = call_hook(problem, "plan_statistics", solution.plan)
        if not isinstance(found, dict):
            raise TampError(f"problem.py's plan_statistics(plan) returned {type(found).__name__}; expected a dict")
        stats["plan"] = found
    return solution if stats == solution.stats else replace(solution, stats=stats)


def check_plan(problem: TampProblem, solution: Solution) -> list[str]:
    """Replay ``solution``'s plan with problem.py's ``check`` hook (for robot domains: in a fresh
    copy of the world, every step checked for collisions, the goal checked at the end).
    Returns the problems found: empty means the plan is good. Raises if there is no hook."""
    hook = problem.hooks.get("check")
    if hook is None:
        raise TampError(f"problem '{problem.name}' has no check(plan) function in its problem.py")
    if solution.plan is None:
        raise TampError("the solution has no plan to check")
    found = call_hook(problem, "check", solution.plan)
    if not isinstance(found, (list, tuple)):
        raise TampError(f"problem.py's check(plan) returned {type(found).__name__}; expected a list of problems found")
    return [str(f) for f in found]


def replay_checked(problem: TampProblem, solution: Solution) -> Solution:
    """``solution``, or an error if its plan fails problem.py's ``check`` hook (a plan that fails
    its replay is a bug of ours or of the streams: never "solved"). Unchanged without a hook."""
    if not solution.solved or "check" not in problem.hooks:
        return solution
    found = check_plan(problem, solution)
    if not found:
        log.info("replay check: the plan is collision-free and reaches the goal")
        return solution
    return replace(solution, status=Status.ERROR,
                   message="the plan failed the domain's replay check: " + "; ".join(found[:5]))


def render_plan(problem: TampProblem, solution: Solution, path: str) -> str:
    """Draw ``solution``'s plan to ``path`` with problem.py's ``render`` hook; returns the file written."""
    hook = problem.hooks.get("render")
    if hook is None:
        raise TampError(f"problem '{problem.name}' has no render(plan, path) function in its problem.py")
    if solution.plan is None:
        raise TampError("the solution has no plan to draw")
    written = call_hook(problem, "render", solution.plan, path)
    if written is None:
        raise TampError("problem.py's render(plan, path) returned None; expected the path of the file it wrote")
    if not os.path.isfile(str(written)):
        raise TampError(f"problem.py's render(plan, path) returned '{written}', but wrote no such file",
                        expected="the path of the file it wrote")
    return str(written)


def call_hook(problem: TampProblem, name: str, *args: Any) -> Any:
    """Call one of problem.py's hooks; what it raises is the user's fault, reported as such."""
    try:
        return problem.hooks[name](*args)
    except (TampError, KeyboardInterrupt):
        raise
    except BaseException as exc:  # sys.exit() or a BaseException of the user's is its error, not tamp's end
        raise TampError(f"problem.py's {name}() raised {type(exc).__name__}: {exc}") from None

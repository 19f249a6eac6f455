"""The public Python API: :func:`solve` a problem, :func:`plan` a classical PDDL task."""
from __future__ import annotations

from typing import Any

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
        return solve_incremental(problem, settings)
    from tamp.algorithms.focused import solve_focused

    return solve_focused(problem, settings)

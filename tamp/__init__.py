"""tamp: task and motion planning with PDDL and streams.

>>> import tamp
>>> problem = tamp.load("domains/blocks2d", seed=0)       # doctest: +SKIP
>>> solution = tamp.solve(problem, max_time=30)           # doctest: +SKIP
>>> solution.status, [str(step) for step in solution.plan]  # doctest: +SKIP
"""
from tamp.api import check_plan, render_plan, solve
from tamp.errors import TampError
from tamp.loading import import_problem, load
from tamp.outputs import WildOutput
from tamp.problem import TampProblem, costly, eager
from tamp.settings import Settings
from tamp.solution import PlanStep, Solution
from tamp.status import Status

__all__ = ["PlanStep", "Settings", "Solution", "Status", "TampError", "TampProblem", "check_plan", "costly", "eager", "import_problem", "load",
           "render_plan", "solve", "WildOutput"]

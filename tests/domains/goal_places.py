"""A check shared by the Panda layout tests: where a plan last sets down each goal object."""
from __future__ import annotations

import tamp


def assert_goal_objects_end_in_their_regions(problem: tamp.TampProblem, solution: tamp.Solution) -> None:
    """The last place of each object of the goal's ``(On object region)`` facts is inside that
    region (by the problem's scene description)."""
    assert solution.plan is not None, solution.message
    goal = problem.goal
    wanted = [goal] if goal[0] == "On" else list(goal[1:])
    regions = {r["name"]: r for r in problem.hooks["scene"]()["regions"]}
    last = {step.args[0]: step.args[1] for step in solution.plan if step.action == "place"}
    for _, body, region in wanted:
        x, y = last[body].position[:2]
        low, high = regions[region]["lower"], regions[region]["upper"]
        assert low[0] <= x <= high[0] and low[1] <= y <= high[1], (body, region)

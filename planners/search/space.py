"""The search space: states seen, their best g value and how they were reached."""
from __future__ import annotations

from tamp.planners.task import GroundTask


class SearchSpace:
    """Maps each state to (g, parent state, operator index)."""

    def __init__(self) -> None:
        self.nodes: dict[int, tuple[float, int | None, int]] = {}

    def __contains__(self, state: int) -> bool:
        return state in self.nodes

    def __len__(self) -> int:
        return len(self.nodes)

    def g(self, state: int) -> float:
        return self.nodes[state][0]

    def add(self, state: int, g: float, parent: int | None, op: int) -> None:
        self.nodes[state] = (g, parent, op)

    def plan_to(self, state: int) -> tuple[int, ...]:
        plan = []
        nodes = self.nodes
        while True:
            _, parent, op = nodes[state]
            if parent is None:
                break
            plan.append(op)
            state = parent
        plan.reverse()
        return tuple(plan)


def plan_cost(task: GroundTask, plan: tuple[int, ...]) -> float:
    return float(sum(task.operators[i].cost for i in plan))

"""handoff: two grippers, constant costs on every action, a collision test that is true on a
collision and used under (not (exists ...)), a goal quantified over the grippers. Each plan is
replayed by an independent checker of reach, overlaps and the goal."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

FOLDER = Path(__file__).resolve().parent / "handoff"
REACH = {"left": (-10.0, 1.0), "right": (-1.0, 10.0)}
START = {"cross": {"cup": -7.0}, "blocked": {"cup": -7.0, "plate": 0.0}}


def replay(plan, items: dict[str, float]) -> tuple[dict[str, float], float]:
    items, held, cost = dict(items), {}, 0.0
    for i, step in enumerate(plan):
        gripper, item, x = step.args
        lo, hi = REACH[gripper]
        assert lo <= x <= hi, f"step {i + 1}: {gripper} cannot reach {x}"
        if step.action == "pick":
            assert gripper not in held and items.get(item) == x, f"step {i + 1}: cannot pick {item} at {x}"
            held[gripper] = items.pop(item)
            cost += 3
        else:
            assert step.action == "put" and gripper in held, f"step {i + 1}: {gripper} holds nothing"
            for other, y in items.items():
                assert abs(x - y) >= 1.0, f"step {i + 1}: {item} at {x} overlaps {other} at {y}"
            items[item] = x
            del held[gripper]
            cost += 2
    assert not held, "a gripper is not empty at the end"
    return items, cost


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
@pytest.mark.parametrize("name", sorted(START))
def test_handoff_solves_and_replays(name: str, algorithm: str) -> None:
    solution = solve(load(FOLDER, name=name, seed=2), algorithm=algorithm, seed=2, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    items, cost = replay(solution.plan, START[name])
    assert 6.5 <= items["cup"] <= 8.5, "the cup is not on the shelf"
    assert solution.cost == pytest.approx(cost)
    grippers = [s.args[0] for s in solution.plan if s.args[1] == "cup"]
    assert "left" in grippers and "right" in grippers  # the cup changed hands


def test_checker_rejects_a_put_out_of_reach() -> None:
    from tamp.solution import PlanStep

    with pytest.raises(AssertionError, match="cannot reach"):
        replay([PlanStep("pick", ("left", "cup", -7.0)), PlanStep("put", ("left", "cup", 8.0))], {"cup": -7.0})

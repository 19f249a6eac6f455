"""fleet: disc robots sharing a corridor with side bays (after PDDLStream's turtlebots, one move
at a time). Collisions are external predicates read inside derived predicates and used only
negated. Plans are replayed here from the floor's own description, not the problem's code."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

from .fleet.problem import PROBLEMS

FOLDER = Path(__file__).resolve().parent / "fleet"
GAP = 1.0 - 1e-9   # two robots of radius 0.5 may touch, never overlap


def free(p, bays) -> bool:
    """The floor a robot's centre may be on: the corridor, and each bay 0.6 wide up to 1.9."""
    x, y = p
    if 0.5 - 1e-9 <= x <= 9.5 + 1e-9 and abs(y) <= 0.1 + 1e-9:
        return True
    return any(abs(x - b) <= 0.3 + 1e-9 and -0.1 - 1e-9 <= y <= 1.9 + 1e-9 for b in bays)


def along(a, b, step: float = 0.01):
    n = max(1, math.ceil(math.dist(a, b) / step))
    return [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(n + 1)]


def replay(plan, name: str) -> float:
    """Check every move (the robot is where it starts, the motion is a straight line on the floor
    that never comes within 1.0 of another robot) and the goal; the plan's length."""
    bays, starts, goals = PROBLEMS[name]
    at = dict(starts)
    length = 0.0
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}"
        assert step.action == "move", where
        robot, q1, traj, q2 = step.args
        assert tuple(at[robot]) == tuple(q1), f"{where}: {robot} is at {at[robot]}, not {q1}"
        a, b = traj
        assert tuple(a) == tuple(q1) and tuple(b) == tuple(q2), f"{where}: the motion does not join {q1} to {q2}"
        for p in along(a, b):
            assert free(p, bays), f"{where}: {p} is off the floor"
            for other, q in at.items():
                if other != robot:
                    assert math.dist(p, q) >= GAP, f"{where}: passes {other} at {q} ({math.dist(p, q):.3f} apart)"
        at[robot] = tuple(q2)
        length += math.dist(a, b)
    for robot, q in goals.items():
        assert tuple(at[robot]) == q, f"{robot} ends at {at[robot]}, not {q}"
    return length


@pytest.mark.parametrize("name", sorted(PROBLEMS))
@pytest.mark.parametrize("seed", [0, 1])
def test_incremental_plans_keep_the_robots_apart(name: str, seed: int) -> None:
    problem = load(FOLDER, name=name, seed=seed)
    solution = solve(problem, algorithm="incremental", seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))


@pytest.mark.parametrize("name", ["swap", "three"])
def test_focused_plans_keep_the_robots_apart(name: str) -> None:
    """Two robots trading the corridor's ends: one steps into a bay through its mouth (a
    straight motion from the corridor into the bay elsewhere leaves the floor)."""
    problem = load(FOLDER, name=name, seed=0)
    solution = solve(problem, algorithm="focused", seed=0, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))
    bays = PROBLEMS[name][0]
    parked = [s for s in solution.plan if s.args[3][1] >= 1.1 and any(abs(s.args[3][0] - b) <= 0.3 for b in bays)]
    assert parked, "someone must wait in a bay"


def test_the_adaptive_algorithm_steps_aside_for_a_robot_to_pass() -> None:
    problem = load(FOLDER, name="clear", seed=0)
    solution = solve(problem, algorithm="adaptive", seed=0, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, "clear"))
    assert [s.args[0] for s in solution.plan][-1] == "r1"  # r1 passes once r2 is out of the way
    assert solution.plan[-1].args[3] == (9.0, 0.0)


@pytest.mark.parametrize("name,seed", [("swap", 0), ("swap", 3), ("three", 0), ("three", 2)])
def test_the_adaptive_algorithm_trades_the_corridor(name: str, seed: int) -> None:
    """The plans that park a robot in the corridor while another passes it are given up after 8
    bindings with no real plan (each new corridor conf is hit by the passing motion), and the
    plans that drive a robot from its start straight into a bay after 8 motions that leave the
    floor; before, both were bound again until the time ran out (swap: 0 of 5 seeds at 30 s)."""
    problem = load(FOLDER, name=name, seed=seed)
    solution = solve(problem, algorithm="adaptive", seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))


def test_the_same_seed_gives_the_same_plan() -> None:
    plans = [solve(load(FOLDER, name="three", seed=3), algorithm="incremental", seed=3, max_time=60).plan
             for _ in range(2)]
    assert plans[0] is not None and [(s.action, s.args) for s in plans[0]] == [(s.action, s.args) for s in plans[1]]

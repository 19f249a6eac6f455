"""waiter: a domain in another style (a subtype and a constant, a universal conditional effect
whose condition is an existential, a derived collision predicate over a negated test, a cost
function over every pair of bases, a forall/not goal). Plans are replayed here from the
problem's geometry, not by the domain's rules."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.api import solve
from tamp.loading import load
from tamp.status import Status

from .waiter.problem import REACH, START, TABLES, WANT, WIDTH

FOLDER = Path(__file__).resolve().parent / "waiter"


def replay(plan, name: str) -> float:
    """Check every step; the plan's cost."""
    base, poses, tray, cost = 3.0, dict(START), {}, 0.0
    for i, step in enumerate(plan):
        where = f"step {i + 1} {step.action}{step.args}"
        if step.action in ("walk", "dash"):
            x, y = step.args
            assert x == base and x != y, where
            if step.action == "dash":
                assert "soup" not in tray.values(), f"{where}: the soup is spilled"
                cost += 1
            else:
                cost += 2 * abs(y - x) + 0.5
            base = y
        elif step.action == "load":
            dish, pose, x, slot = step.args
            assert x == base and abs(pose - x) <= REACH + 1e-9, f"{where}: out of reach"
            assert poses.get(dish) == pose and slot not in tray, where
            tray[slot] = dish
            del poses[dish]
            cost += 1
        elif step.action == "unload":
            dish, slot, pose, x, table = step.args
            assert x == base and abs(pose - x) <= REACH + 1e-9, f"{where}: out of reach"
            assert tray.get(slot) == dish, where
            lo, hi = TABLES[table]
            assert lo + WIDTH[dish] / 2 - 1e-9 <= pose <= hi - WIDTH[dish] / 2 + 1e-9, f"{where}: off the table"
            for other, q in poses.items():
                assert abs(pose - q) >= (WIDTH[dish] + WIDTH[other]) / 2 - 1e-9, f"{where}: on {other}"
            poses[dish] = pose
            del tray[slot]
            cost += 1
        else:
            raise AssertionError(f"unknown action {where}")
    for dish, table in WANT[name].items():
        lo, hi = TABLES[table]
        assert dish in poses and lo <= poses[dish] <= hi, f"{dish} is not on {table}"
    return cost


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
@pytest.mark.parametrize("name", sorted(WANT))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_waiter_serves_and_never_dashes_with_the_soup(name: str, seed: int, algorithm: str) -> None:
    problem = load(FOLDER, name=name, seed=seed)
    solution = solve(problem, algorithm=algorithm, seed=seed, max_time=60)
    assert solution.status is Status.SOLVED, solution.message
    assert solution.cost == pytest.approx(replay(solution.plan, name))
    carried = [s for s in solution.plan if s.action == "dash"]
    assert carried, "no dash: the cheap move is never used"  # each problem has a dash worth taking


def test_a_typed_list_mistake_is_named_at_its_parameter(tmp_path) -> None:
    """Written first as ``(?d - dish ?p ?x ?s - slot)``: in a typed list ``?p`` and ``?x`` are
    slots too, which no sampled value is; the solve says so at the parameter and proves the goal
    out of reach (as PDDL reads it), rather than searching."""
    text = (FOLDER / "domain.pddl").read_text()
    (tmp_path / "domain.pddl").write_text(text.replace("(?d - dish ?p ?x - object ?s - slot)", "(?d - dish ?p ?x ?s - slot)"))
    (tmp_path / "stream.pddl").write_text((FOLDER / "stream.pddl").read_text())
    (tmp_path / "problem.py").write_text((FOLDER / "problem.py").read_text())
    problem = load(tmp_path, name="lunch", seed=0)
    assert any("parameter '?x' of action 'load' has type 'slot'" in str(w) for w in problem.warnings), problem.warnings
    solution = solve(problem, seed=0, max_time=30)
    assert solution.status is Status.UNSOLVABLE and "served soup t1" in solution.message

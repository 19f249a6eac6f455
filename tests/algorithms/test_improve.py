"""Once a plan over real values is found, a weighted A* looks for a cheaper one over the same values."""
from __future__ import annotations

import pytest

from tamp import TampProblem, solve
from tamp.errors import TampError
from tamp.settings import Settings

# The relaxed plan of the greedy search's heuristic counts `prepare` twice (once for P1, once for
# P2: 13 against the shortcut's 10), so the greedy search takes the shortcut; the cheapest plan
# is prepare, finish (7).
DOMAIN = """
(define (domain detour)
  (:requirements :strips :action-costs)
  (:predicates (Start) (P1) (P2) (Done))
  (:functions (total-cost) - number)
  (:action prepare :parameters () :precondition (Start) :effect (and (P1) (P2) (increase (total-cost) 6)))
  (:action finish :parameters () :precondition (and (P1) (P2)) :effect (and (Done) (increase (total-cost) 1)))
  (:action shortcut :parameters () :precondition (Start) :effect (and (Done) (increase (total-cost) 10))))
"""


def detour() -> TampProblem:
    return TampProblem.from_python(DOMAIN, "(define (stream detour))", [("Start",)], ("Done",), {})


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_the_cheaper_plan_over_the_same_values_replaces_the_greedy_one(algorithm) -> None:
    first = solve(detour(), algorithm=algorithm, improve=0)
    assert [s.action for s in first.plan] == ["shortcut"] and first.cost == 10
    assert first.stats["improved_plans"] == 0
    better = solve(detour(), algorithm=algorithm)
    assert [s.action for s in better.plan] == ["prepare", "finish"] and better.cost == 7
    assert better.stats["improved_plans"] == 1


def test_a_search_that_weighs_costs_is_not_searched_again() -> None:
    s = solve(detour(), search="astar")
    assert [st.action for st in s.plan] == ["prepare", "finish"] and s.stats["improved_plans"] == 0


def test_improve_must_be_a_count() -> None:
    with pytest.raises(TampError, match="improve must be a number >= 0"):
        Settings(improve=-1)


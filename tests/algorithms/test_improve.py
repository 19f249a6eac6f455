"""Once a plan over real values is found, a weighted A* looks for a cheaper one over the same values."""
from __future__ import annotations

import time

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



def _sleeps(*_args, **_kwargs):
    time.sleep(10)  # past the time limit: the solve's alarm stops it here


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_a_plan_found_is_returned_when_the_budget_ends_while_a_cheaper_one_is_looked_for(algorithm, monkeypatch) -> None:
    """Random layout r6 seed 2 found a plan at 28 s of 30 and reported a timeout with no plan:
    the time ran out while the loop refinement looked for a cheaper one."""
    from tamp.algorithms import focused

    monkeypatch.setattr(focused.Optimistic, "has_loop", lambda self, found: True)
    monkeypatch.setattr(focused.Optimistic, "shallow_plan", _sleeps)
    start = time.perf_counter()
    s = solve(detour(), algorithm=algorithm, max_time=1.0)
    assert time.perf_counter() - start < 5
    assert s.solved and [st.action for st in s.plan] == ["prepare", "finish"] and s.cost == 7
    assert s.message.startswith("the search for a cheaper plan than this one was cut short: out of budget (time")


def test_the_plan_found_is_returned_when_the_budget_ends_in_the_search_for_a_cheaper_one(monkeypatch) -> None:
    from tamp.algorithms import focused

    real = focused.Optimistic._valid_real_plan

    def slow_again(self, *args, again: bool = False, **kwargs):
        if again:
            _sleeps()
        return real(self, *args, again=again, **kwargs)

    monkeypatch.setattr(focused.Optimistic, "_valid_real_plan", slow_again)
    s = solve(detour(), max_time=1.0)
    assert s.solved and [st.action for st in s.plan] == ["shortcut"] and s.cost == 10
    assert "cut short" in s.message
    monkeypatch.undo()
    unhurried = solve(detour(), max_time=1.0)  # without the slow search: the cheaper plan, and no such message
    assert unhurried.cost == 7 and "cut short" not in unhurried.message


def test_the_incremental_algorithm_returns_its_plan_when_the_budget_ends_in_the_search_for_a_cheaper_one(
        monkeypatch) -> None:
    from tamp.algorithms import incremental

    real = incremental.search_task

    def slow_improvement(*args):
        if len(args) > 4:  # the search for a cheaper plan over the task just searched
            _sleeps()
        return real(*args)

    monkeypatch.setattr(incremental, "search_task", slow_improvement)
    s = solve(detour(), algorithm="incremental", max_time=1.0)
    assert s.solved and [st.action for st in s.plan] == ["shortcut"] and s.cost == 10
    assert s.message.startswith("the search for a cheaper plan than this one was cut short: out of budget (time")

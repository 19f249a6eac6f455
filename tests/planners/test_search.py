"""Searches and heuristics on small tasks: plans checked step by step, optimal costs, values."""
from __future__ import annotations

import math

import pytest

from tamp.grounding import ground, normalize
from tamp.pddl import parse_domain, parse_problem
from tamp.planners import HEURISTICS, SEARCHES, Budget, SearchStatus, make_heuristic, run_search
from tamp.planners.task import replay_plan

# A line of cities; driving costs its length; a shortcut that is cheaper in steps but dearer in cost.
LINE = """(define (domain line) (:requirements :typing :action-costs) (:types city)
  (:predicates (at ?c - city) (road ?a ?b - city))
  (:functions (total-cost) - number (len ?a ?b - city) - number)
  (:action drive :parameters (?a ?b - city) :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (len ?a ?b)))))"""
LINE_P = """(define (problem l) (:domain line) (:objects c0 c1 c2 c3 - city)
  (:init (at c0) (road c0 c1) (road c1 c2) (road c2 c3) (road c0 c3)
         (= (len c0 c1) 1) (= (len c1 c2) 1) (= (len c2 c3) 1) (= (len c0 c3) 10))
  (:goal (at c3)) (:metric minimize (total-cost)))"""


@pytest.fixture(scope="module")
def line_task():
    d = parse_domain(LINE)
    return ground(normalize(d, parse_problem(LINE_P, d))).task


@pytest.mark.parametrize("heuristic", ["blind", "hmax"])
def test_astar_is_optimal_with_admissible_heuristics(line_task, heuristic: str) -> None:
    r = run_search(line_task, "astar", heuristic)
    assert r.status is SearchStatus.SOLVED and r.cost == 3.0
    assert [str(line_task.operators[i]) for i in r.plan] == ["(drive c0 c1)", "(drive c1 c2)", "(drive c2 c3)"]


def test_uniform_cost_is_optimal(line_task) -> None:
    r = run_search(line_task, "ucs", "blind")
    assert r.cost == 3.0


def test_greedy_may_take_the_shortcut(line_task) -> None:
    r = run_search(line_task, "gbfs", "goalcount")
    assert r.status is SearchStatus.SOLVED and replay_plan(line_task, r.plan) is None


def test_heuristic_values_in_the_initial_state(line_task) -> None:
    s = line_task.initial_state()
    values = {name: make_heuristic(name, line_task).evaluate(s)[0] for name in HEURISTICS}
    assert values == {"blind": 1.0, "goalcount": 1.0, "hmax": 3.0, "hadd": 3.0, "hff": 3.0}


GRID = """(define (domain grid) (:requirements :strips)
  (:predicates (at ?x) (adj ?x ?y) (key ?x) (has-key) (locked ?x))
  (:action move :parameters (?x ?y) :precondition (and (at ?x) (adj ?x ?y) (not (locked ?y)))
     :effect (and (not (at ?x)) (at ?y)))
  (:action take :parameters (?x) :precondition (and (at ?x) (key ?x)) :effect (and (has-key) (not (key ?x))))
  (:action unlock :parameters (?x ?y) :precondition (and (at ?x) (adj ?x ?y) (has-key) (locked ?y))
     :effect (not (locked ?y))))"""
GRID_P = """(define (problem g) (:domain grid) (:objects a b c d e)
  (:init (at a) (adj a b) (adj b a) (adj b c) (adj c b) (adj c d) (adj d c) (adj b e) (adj e b)
         (key e) (locked d))
  (:goal (at d)))"""


@pytest.mark.parametrize("search", sorted(SEARCHES))
@pytest.mark.parametrize("heuristic", sorted(HEURISTICS))
def test_every_search_and_heuristic_solves(search: str, heuristic: str) -> None:
    d = parse_domain(GRID.replace("(:requirements :strips)", "(:requirements :strips :negative-preconditions)"))
    t = ground(normalize(d, parse_problem(GRID_P, d))).task
    r = run_search(t, search, heuristic)
    assert r.status is SearchStatus.SOLVED
    assert replay_plan(t, r.plan) is None
    names = [str(t.operators[i]) for i in r.plan]
    assert "(take e)" in names and names[-1] == "(move c d)"
    if search in ("astar", "ucs") and heuristic in ("blind", "hmax"):
        assert len(names) == 7  # a b e (take) b c (unlock) d


def test_unsolvable_is_proven() -> None:
    d = parse_domain(GRID.replace("(:requirements :strips)", "(:requirements :strips :negative-preconditions)"))
    t = ground(normalize(d, parse_problem(GRID_P.replace("(key e)", "(key d)"), d))).task
    for search in ("lazy", "eager", "astar"):
        r = run_search(t, search, "blind")
        assert r.status is SearchStatus.UNSOLVABLE


def test_budget_is_honoured() -> None:
    d = parse_domain(GRID.replace("(:requirements :strips)", "(:requirements :strips :negative-preconditions)"))
    t = ground(normalize(d, parse_problem(GRID_P, d))).task
    r = run_search(t, "ucs", "blind", budget=Budget(max_expansions=2))
    assert r.status is SearchStatus.TIMEOUT and r.stats.expanded <= 2
    r = run_search(t, "lazy", "hff", budget=Budget(max_time=0.0))
    assert r.status is SearchStatus.TIMEOUT
    for search in ("eager", "lazy"):  # heuristic evaluations: checked before each expansion
        free = run_search(t, search, "hff")
        assert free.status is SearchStatus.SOLVED and free.stats.evaluated > 2
        r = run_search(t, search, "hff", budget=Budget(max_evaluations=2))
        assert r.status is SearchStatus.TIMEOUT and r.stats.expanded < free.stats.expanded


def test_weight_zero_and_inf_are_accepted(line_task) -> None:
    assert run_search(line_task, "eager", "hadd", weight=0.0).cost == 3.0
    assert run_search(line_task, "eager", "hadd", weight=math.inf).status is SearchStatus.SOLVED

"""'unsolvable' from the optimistic algorithms is a proof: a sampler's real output can equal a
value the goal names, which no stand-in does, so a closure with stand-ins proves nothing then."""
from __future__ import annotations

import pytest

from tamp import Status, solve
from tamp.problem import TampProblem

DOMAIN = """(define (domain jump)
  (:predicates (At ?x) (Start ?x) (Next ?x ?y))
  (:action jump :parameters (?x ?y) :precondition (and (At ?x) (Next ?x ?y))
     :effect (and (At ?y) (not (At ?x)))))"""
STREAM = """(define (stream jump)
  (:stream s-next :inputs (?x) :domain (Start ?x) :outputs (?y) :certified (Next ?x ?y)))"""


def problem(lands_on: float) -> TampProblem:
    def s_next(x):
        yield (lands_on,)  # one jump, to a fixed point

    return TampProblem.from_python(DOMAIN, STREAM, [("Start", 0.0), ("At", 0.0)], ("At", 5.0),
                                   {"s-next": s_next})


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_a_sampler_that_lands_on_the_goal_value_is_called_not_ruled_out(algorithm: str) -> None:
    # the closure is complete (s-next has one instance) and its stand-in is not 5.0: the code
    # before called this problem unsolvable without calling s-next
    solution = solve(problem(5.0), algorithm=algorithm, max_time=10)
    assert solution.status is Status.SOLVED, solution.message
    assert [(s.action, s.args) for s in solution.plan] == [("jump", (0.0, 5.0))]


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_the_proof_comes_once_the_sampler_is_out_of_outputs(algorithm: str) -> None:
    solution = solve(problem(4.0), algorithm=algorithm, max_time=10)
    assert solution.status is Status.UNSOLVABLE, solution.message
    assert solution.stats["streams"]["s-next"]["calls"] >= 1


SPEND = """(define (domain spend)
  (:predicates (Token ?t) (Has ?t) (Item ?x) (Used ?x) (Price ?x ?p))
  (:action spend :parameters (?t ?x ?p) :precondition (and (Has ?t) (Item ?x) (Price ?x ?p))
     :effect (and (Used ?x) (not (Has ?t)))))"""
SPEND_STREAM = """(define (stream spend)
  (:stream s-price :inputs (?x) :domain (Item ?x) :outputs (?p) :certified (Price ?x ?p)))"""


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_a_search_cut_at_its_cap_proves_nothing(algorithm: str, monkeypatch) -> None:
    """Four items to buy with three tokens: the relaxed task says yes, every state says no, so
    each optimistic search runs until it has seen every state. Stopped at its expansion cap, it
    proves nothing: the limit grows, the cap doubles, and "unsolvable" comes only from a search
    that ended on its own."""
    from tamp.algorithms import focused

    def s_price(x):
        yield (1.0,)

    def spend(tokens: str) -> TampProblem:
        init = [("Token", t) for t in tokens] + [("Has", t) for t in tokens] + [("Item", x) for x in "wxyz"]
        return TampProblem.from_python(SPEND, SPEND_STREAM, init, ("and",) + tuple(("Used", x) for x in "wxyz"),
                                       {"s-price": s_price})

    monkeypatch.setattr(focused, "OPTIMISTIC_EXPANSIONS", 1)
    solution = solve(spend("abc"), algorithm=algorithm, max_time=20)
    assert solution.status is Status.UNSOLVABLE, solution.message
    assert solution.stats["cut_searches"] >= 1
    solution = solve(spend("abcd"), algorithm=algorithm, max_time=20)  # four tokens: a plan, found past the cap
    assert solution.status is Status.SOLVED and solution.stats["cut_searches"] >= 1, solution.message
    assert sorted(s.args[1] for s in solution.plan) == list("wxyz")
    monkeypatch.setattr(focused, "OPTIMISTIC_EXPANSIONS", 10_000)
    solution = solve(spend("abc"), algorithm=algorithm, max_time=20)
    assert solution.status is Status.UNSOLVABLE and solution.stats["cut_searches"] == 0

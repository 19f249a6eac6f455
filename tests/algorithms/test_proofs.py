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

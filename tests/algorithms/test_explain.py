"""Why no plan was found (tamp/algorithms/explain.py), seen through a solve's message."""
from __future__ import annotations

from tamp import Status, TampProblem, solve

DOMAIN = """(define (domain key) (:requirements :strips)
  (:predicates (Room ?r) (At ?r) (Door ?a ?b) (HasKey) (Open ?a ?b) (Key ?k))
  (:action move :parameters (?a ?b) :precondition (and (At ?a) (Open ?a ?b)) :effect (and (At ?b) (not (At ?a))))
  (:action unlock :parameters (?a ?b) :precondition (and (At ?a) (Door ?a ?b) (HasKey)) :effect (Open ?a ?b)))"""
STREAMS = """(define (stream key)
  (:stream s-door :inputs (?a) :domain (Room ?a) :outputs (?b) :certified (and (Room ?b) (Door ?a ?b))))"""


def doors(a):
    if a < 3:
        yield (a + 1,)


def test_a_predicate_nothing_produces_is_named() -> None:
    problem = TampProblem.from_python(DOMAIN, STREAMS, [("Room", 0), ("At", 0)], ("At", 2), {"s-door": doors})
    s = solve(problem, seed=1, max_time=30)
    assert s.status is Status.UNSOLVABLE
    assert "no action, stream or initial fact produces: haskey" in s.message
    assert "goal facts unreachable even optimistically: (at " in s.message


def test_nothing_is_blamed_when_every_needed_predicate_has_a_producer() -> None:
    problem = TampProblem.from_python(DOMAIN, STREAMS, [("Room", 0), ("At", 0), ("HasKey",)], ("At", 7),
                                      {"s-door": doors})
    s = solve(problem, seed=1, max_time=30)
    assert s.status is Status.UNSOLVABLE and "produces" not in s.message


def test_streams_that_failed_are_listed_with_counts() -> None:
    def broken(a):
        raise RuntimeError("no doors today")

    problem = TampProblem.from_python(DOMAIN, STREAMS, [("Room", 0), ("At", 0), ("HasKey",)], ("At", 2),
                                      {"s-door": broken})
    s = solve(problem, seed=1, max_time=30)
    assert s.status is Status.FAILED
    assert "stream 's-door' raised RuntimeError: no doors today" in s.message
    assert "streams that failed: s-door failed 1 of 1 call(s) (1 raised)" in s.message

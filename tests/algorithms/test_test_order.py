"""A collision test written before the fact it is about (PDDLStream's kuka style:
``(and (Pose ?o2 ?p2) (not (CFree ?t ?o2 ?p2)) (AtPose ?o2 ?p2))``) is evaluated only where
that fact holds: a plan relies on an object standing elsewhere, not on a test with a pose no
object stands at."""
from __future__ import annotations

import pytest

from tamp import TampProblem, solve
from tamp.status import Status

DOMAIN = """
(define (domain line)
  (:requirements :strips :negative-preconditions :derived-predicates)
  (:predicates (Pose ?o ?p) (AtPose ?o ?p) (Holding ?o) (HandEmpty) (Path ?o ?p ?t) (Traj ?t)
               (CFree ?t ?o ?p) (Unsafe ?t))
  (:derived (Unsafe ?t)
    (exists (?o2 ?p2) (and (Traj ?t) (Pose ?o2 ?p2) (not (CFree ?t ?o2 ?p2)) (AtPose ?o2 ?p2))))
  (:action pick :parameters (?o ?p)
    :precondition (and (AtPose ?o ?p) (HandEmpty))
    :effect (and (Holding ?o) (not (AtPose ?o ?p)) (not (HandEmpty))))
  (:action place :parameters (?o ?p ?t)
    :precondition (and (Holding ?o) (Path ?o ?p ?t) (not (Unsafe ?t)))
    :effect (and (AtPose ?o ?p) (HandEmpty) (not (Holding ?o)))))
"""

STREAMS = """
(define (stream line)
  (:stream plan-path :inputs (?o ?p) :domain (Pose ?o ?p) :outputs (?t)
    :certified (and (Traj ?t) (Path ?o ?p ?t)))
  (:stream test-cfree :inputs (?t ?o2 ?p2) :domain (and (Traj ?t) (Pose ?o2 ?p2))
    :certified (CFree ?t ?o2 ?p2)))
"""


def problem(calls: list, blocked: set) -> TampProblem:
    """Block a from 0 to 3 past b at 5; known poses a@0, a@3, a@8, b@5, b@9. A path to ``p``
    sweeps from the hand's start at 4 to ``p``: it collides with whatever stands on the way, and
    also with the poses in ``blocked``."""
    def path(o, p):
        yield (("sweep", o, p),)

    def cfree(t, o2, p2):
        calls.append((t[2], o2, p2))
        low, high = sorted((4, t[2]))
        return not (low <= p2 <= high) and (o2, p2) not in blocked

    init = [("AtPose", "a", 0), ("AtPose", "b", 5), ("HandEmpty",)]
    init += [("Pose", o, p) for o, p in (("a", 0), ("a", 3), ("a", 8), ("b", 5), ("b", 9))]
    return TampProblem.from_python(DOMAIN, STREAMS, init, ("AtPose", "a", 3),
                                   {"plan-path": path, "test-cfree": cfree})


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_the_place_relies_on_the_test_with_the_pose_an_object_stands_at_only(algorithm: str) -> None:
    calls: list = []
    s = solve(problem(calls, set()), algorithm=algorithm, seed=0, max_time=30)
    assert s.status is Status.SOLVED, s.message
    assert [(step.action, step.args[:2]) for step in s.plan] == [("pick", ("a", 0)), ("place", ("a", 3))]
    # the path to 3 was tested against b at 5, where b stands; not against a's own poses (a is in
    # the hand) nor against b at 9, where nothing stands. In the order written, the plan relied
    # on all four tests
    assert sorted(set(calls)) == [(3, "b", 5)]


def test_a_test_that_would_say_no_where_nothing_stands_is_not_asked() -> None:
    """The path to 3 "collides" with b@9, a pose no object stands at: the plan is valid, and
    the test is not called (before, the place relied on it: it was called, said no, and the
    skeleton counted as dead; on PDDLStream's kuka ``serve`` such deaths led to 17-step plans
    through the stove instead of 14)."""
    calls: list = []
    s = solve(problem(calls, {("b", 9)}), algorithm="adaptive", seed=0, max_time=30)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["pick", "place"]
    assert (3, "b", 9) not in calls

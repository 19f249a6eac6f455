"""Binding a skeleton: which values are sampled afresh when the values just made fail a test."""
from __future__ import annotations

from tamp import TampProblem, solve
from tamp.algorithms.binding import fresh_blame

DOMAIN = """
(define (domain reach)
  (:requirements :strips)
  (:predicates (Pose ?p) (Conf ?q) (Traj ?t) (Kin ?p ?q) (Motion ?q ?t) (CFree ?t ?p) (Done))
  (:action go :parameters (?p ?q ?t)
    :precondition (and (Kin ?p ?q) (Motion ?q ?t) (CFree ?t ?p))
    :effect (Done)))
"""

STREAMS = """
(define (stream reach)
  (:stream sample-pose :outputs (?p) :certified (Pose ?p))
  (:stream ik :inputs (?p) :domain (Pose ?p) :outputs (?q) :certified (and (Conf ?q) (Kin ?p ?q)))
  (:stream motion :inputs (?q) :domain (Conf ?q) :outputs (?t) :certified (and (Traj ?t) (Motion ?q ?t)))
  (:stream test-cfree :inputs (?t ?p) :domain (and (Traj ?t) (Pose ?p)) :certified (CFree ?t ?p)))
"""


def reach(calls: dict[str, int]) -> TampProblem:
    """A pose, a conf from it, and a motion from that conf that must clear the pose: the first
    motion from every conf hits it (a planner that did not know of the pose), the second clears it."""

    def counted(name, gen):
        def stream(*args):
            for out in gen(*args):
                calls[name] = calls.get(name, 0) + 1
                yield out
        return stream

    def poses():
        k = 0
        while True:
            k += 1
            yield (f"p{k}",)

    def motions(q):
        k = 0
        while True:
            k += 1
            yield (f"t{k}({q})",)

    return TampProblem.from_python(DOMAIN, STREAMS, [], ("Done",), {
        "sample-pose": counted("sample-pose", poses),
        "ik": counted("ik", lambda p: iter([(f"q({p})",)])),
        "motion": counted("motion", motions),
        "test-cfree": lambda t, p: not t.startswith("t1("),
    })


def test_a_motion_that_hits_the_pose_it_was_tested_against_is_replanned_and_the_pose_kept() -> None:
    calls: dict[str, int] = {}
    s = solve(reach(calls), algorithm="adaptive", seed=0, max_time=20)
    assert s.plan is not None and [step.action for step in s.plan] == ["go"]
    p, q, t = s.plan[0].args
    assert (p, q, t) == ("p1", "q(p1)", "t2(q(p1))")
    # one pose and one conf: the failed test resampled only the motion made just before it
    assert calls == {"sample-pose": 1, "ik": 1, "motion": 2}


def test_fresh_blame_keeps_the_values_bound_before() -> None:
    assert fresh_blame({"@t", "@p"}, {"@t"}) == {"@t"}
    assert fresh_blame({"@p"}, {"@t"}) == {"@p"}  # the fresh values are not in the failed test
    assert fresh_blame({"@t", "@p"}, {"@t", "@u"}) == {"@t"}

"""A test of a predicate that a sampler certifies of its outputs (``t-region`` of a pose that
``s-region`` drew in another region) is evaluated on such real values, not assumed."""
from __future__ import annotations

from tamp import TampProblem, solve
from tamp.status import Status

DOMAIN = """
(define (domain regions)
  (:requirements :strips)
  (:predicates (Block ?b) (Region ?r) (Pose ?b ?p) (Contain ?b ?p ?r) (In ?b ?r))
  (:action place :parameters (?b ?p ?r)
    :precondition (and (Pose ?b ?p) (Contain ?b ?p ?r))
    :effect (In ?b ?r)))
"""

STREAMS = """
(define (stream regions)
  (:stream s-region :inputs (?b ?r) :domain (and (Block ?b) (Region ?r)) :outputs (?p)
    :certified (and (Pose ?b ?p) (Contain ?b ?p ?r)))
  (:stream t-region :inputs (?b ?p ?r) :domain (and (Pose ?b ?p) (Region ?r))
    :certified (Contain ?b ?p ?r)))
"""

REGIONS = {"r1": (0.0, 1.0), "r2": (2.0, 3.0)}


def problem(calls: list) -> TampProblem:
    """Block a into r1 and into r2; the sampler draws nothing in r2 on its first call."""
    def sample(b, r):
        if r == "r2":
            yield None  # one failed draw: the next search knows the pose drawn in r1 by then
        low, high = REGIONS[r]
        k = 0
        while True:
            k += 1
            yield (low + (high - low) * k / (k + 1),)

    def inside(b, p, r):
        calls.append((b, p, r))
        low, high = REGIONS[r]
        return low <= p <= high

    init = [("Block", "a"), ("Region", "r1"), ("Region", "r2")]
    return TampProblem.from_python(DOMAIN, STREAMS, init, ("and", ("In", "a", "r1"), ("In", "a", "r2")),
                                   {"s-region": sample, "t-region": inside})


def test_a_pose_drawn_in_one_region_is_tested_against_the_other_before_a_plan_assumes_it() -> None:
    calls: list = []
    s = solve(problem(calls), algorithm="adaptive", seed=0, max_time=30)
    assert s.status is Status.SOLVED, s.message
    placed = {step.args[2]: step.args[1] for step in s.plan}
    assert set(placed) == {"r1", "r2"} and 0 <= placed["r1"] <= 1 and 2 <= placed["r2"] <= 3
    # the pose drawn in r1 was tested against r2 (and found outside), and never planned with:
    # no skeleton was built on it (one skeleton: the first search's, bound again after the failed draw)
    assert ("a", placed["r1"], "r2") in calls
    assert s.stats["skeletons"] == 1, s.stats["skeletons"]

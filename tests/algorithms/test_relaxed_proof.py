"""The relaxed proof (tamp/algorithms/proof.py): no plan exists when the goal is out of reach
even with every output the samplers could still give (one stand-in per output of each
declaration) and with deletes and negated conditions ignored.

A one-dimensional shelf written for these tests: objects are picked with a grasp (a finite
sampler: none for an object wider than the hand) and placed at poses a region sampler draws
without end; ``nudge`` makes a pose from any pose, so no optimistic closure is ever complete
(each limit leaves its deeper nudges out) and the closure alone proves nothing. ``test-in``
says which region a pose lies in: its false answer on the tray's start pose is what tells the
proof that no bin pose a sampler gives is that start pose."""
from __future__ import annotations

import itertools

import pytest

from tamp.api import solve
from tamp.problem import TampProblem
from tamp.status import Status

DOMAIN = """(define (domain shelf)
  (:requirements :strips :negative-preconditions :equality)
  (:constants bin)
  (:predicates (Obj ?o) (Region ?r) (Pose ?o ?p) (Grasp ?o ?g) (In ?o ?p ?r) (At ?o ?p) (Holding ?o ?g)
               (HandEmpty) (Stacked) (Near ?p ?p2))
  (:derived (On ?o ?r) (exists (?p) (and (In ?o ?p ?r) (At ?o ?p))))
  (:action pick :parameters (?o ?p ?g) :precondition (and (At ?o ?p) (Grasp ?o ?g) (HandEmpty))
    :effect (and (Holding ?o ?g) (not (At ?o ?p)) (not (HandEmpty))))
  (:action place :parameters (?o ?p ?g) :precondition (and (Holding ?o ?g) (Pose ?o ?p))
    :effect (and (At ?o ?p) (HandEmpty) (not (Holding ?o ?g))))
  (:action pair :parameters (?o1 ?p1 ?o2 ?p2)
    :precondition (and (At ?o1 ?p1) (At ?o2 ?p2) (In ?o1 ?p1 bin) (In ?o2 ?p2 bin) (not (= ?p1 ?p2)))
    :effect (Stacked)))"""
STREAMS = """(define (stream shelf)
  (:stream sample-grasp :inputs (?o) :domain (Obj ?o) :outputs (?g) :certified (Grasp ?o ?g))
  (:stream sample-pose :inputs (?o ?r) :domain (and (Obj ?o) (Region ?r)) :outputs (?p)
    :certified (and (Pose ?o ?p) (In ?o ?p ?r)))
  (:stream nudge :inputs (?o ?p) :domain (Pose ?o ?p) :outputs (?p2) :certified (and (Pose ?o ?p2) (Near ?p ?p2)))
  (:stream test-in :inputs (?o ?p ?r) :domain (and (Pose ?o ?p) (Region ?r)) :certified (In ?o ?p ?r)))"""
WIDTH = {"cup": 0.05, "mug": 0.07, "tray": 0.30}  # the hand opens to 8 cm
REGIONS = {"bin": (0.0, 1.0), "table": (1.0, 3.0)}


def streams(calls: list | None = None, raise_on=None):
    def sample_grasp(o):
        if o == raise_on:
            raise RuntimeError("the grasp database is down")
        if WIDTH[o] <= 0.08:
            yield (("top", o),)

    def sample_pose(o, r):
        lo, hi = REGIONS[r]
        for k in itertools.count():
            if calls is not None:
                calls.append((o, r))
            yield (round(lo + (hi - lo) * ((k * 0.618) % 1.0), 4),)

    def nudge(o, p):
        for k in itertools.count(1):
            yield (round(p + 0.01 * k, 4),)

    def test_in(o, p, r):
        lo, hi = REGIONS[r]
        return lo <= p <= hi

    return {"sample-grasp": sample_grasp, "sample-pose": sample_pose, "nudge": nudge, "test-in": test_in}


def problem(objects=("cup",), goal=None, **kw):
    init = [("HandEmpty",)] + [("Region", r) for r in REGIONS]
    for i, o in enumerate(objects):
        init += [("Obj", o), ("At", o, 1.5 + i / 4), ("Pose", o, 1.5 + i / 4), ("In", o, 1.5 + i / 4, "table")]
    goal = goal or ("and",) + tuple(("On", o, "bin") for o in objects)
    return TampProblem.from_python(DOMAIN, STREAMS, init, goal, streams(**kw))


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_an_object_no_grasp_fits_is_proven_unsolvable_at_once(algorithm: str) -> None:
    """The tray has no grasp; poses in the bin never run out. Before the proof this ran to its
    budget (a timeout), sampling poses for a tray that can never be picked."""
    calls: list = []
    s = solve(problem(("cup", "tray"), calls=calls), algorithm=algorithm, max_time=60, seed=0)
    assert s.status is Status.UNSOLVABLE, s.message
    assert "the goal facts (on tray bin) cannot be reached" in s.message
    assert "sample-grasp('tray')" in s.message  # the sampler that gave nothing is named
    assert s.stats["relaxed_proofs"] >= 1 and s.stats["total_time"] < 10 and len(calls) < 50


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_a_solvable_problem_is_solved_as_before(algorithm: str) -> None:
    s = solve(problem(("cup",)), algorithm=algorithm, max_time=60, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["pick", "place"]
    assert 0.0 <= s.plan[1].args[1] <= 1.0  # a pose drawn in the bin


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_two_values_of_one_sampler_may_differ(algorithm: str) -> None:
    """pair needs two different poses in the bin; both come from sample-pose, whose outputs share
    one stand-in in the proof: the inequality is not read there, so no false proof."""
    s = solve(problem(("cup", "mug"), goal=("Stacked",)), algorithm=algorithm, max_time=60, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["pick", "place", "pick", "place", "pair"]
    p1, p2 = s.plan[-1].args[1], s.plan[-1].args[3]
    assert p1 != p2 and 0.0 <= p1 <= 1.0 and 0.0 <= p2 <= 1.0


def test_a_goal_that_names_a_value_gets_no_proof() -> None:
    """The goal names pose 0.618, which sample-pose(cup, bin) draws on its second call: no
    stand-in equals it, so the merged closure cannot see it; the goal's values keep the proof out."""
    s = solve(problem(("cup",), goal=("At", "cup", 0.618)), algorithm="adaptive", max_time=60, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert s.plan[-1].args[1] == 0.618


def test_a_stream_that_raised_leaves_no_proof() -> None:
    s = solve(problem(("cup", "tray"), raise_on="tray"), algorithm="adaptive", max_time=2, seed=0)
    assert s.status in (Status.FAILED, Status.TIMEOUT, Status.ERROR) and s.status is not Status.UNSOLVABLE
    assert "sample-grasp" in s.message


def test_the_merged_closure_reads_no_inequality_and_sees_an_exhausted_sampler() -> None:
    """The proof itself, on a runtime: two different poses in the bin share one stand-in, and
    pair is still reachable; the tray's grasp sampler, once out of outputs, leaves (on tray bin)
    out of reach, while it has not been called nothing is proven."""
    from tamp.algorithms.polarity import predicate_polarity
    from tamp.algorithms.proof import relaxed_proof
    from tamp.algorithms.runtime import StreamRuntime

    runtime = StreamRuntime(problem(("cup", "mug"), goal=("Stacked",)))
    unreachable, merged = relaxed_proof(runtime, predicate_polarity(runtime.problem.domain, runtime.goal()))
    assert unreachable == [] and merged

    runtime = StreamRuntime(problem(("cup", "tray")))
    polarity = predicate_polarity(runtime.problem.domain, runtime.goal())
    assert relaxed_proof(runtime, polarity)[0] == []
    decls = {d.name: d for d in runtime.decls}
    inst = runtime.get_instance(decls["sample-grasp"], ("tray",))
    runtime.call(inst)
    assert inst.exhausted and not inst.outputs
    # a bin sampler might yet give the tray's start pose: (on tray bin) with no move at all
    assert relaxed_proof(runtime, polarity)[0] == []
    test = runtime.get_instance(decls["test-in"], ("tray", runtime.table.name(1.75), "bin"))
    runtime.call(test)
    assert test.exhausted and not test.truth
    assert relaxed_proof(runtime, polarity)[0] == ["(on tray bin)"]


CHAIN = """(define (domain chain) (:requirements :strips)
 (:predicates (Cell ?c) (Next ?a ?b) (At ?c) (Target ?c) (Done))
 (:action step :parameters (?a ?b) :precondition (and (At ?a) (Next ?a ?b)) :effect (and (At ?b) (not (At ?a))))
 (:action finish :parameters (?c) :precondition (and (At ?c) (Target ?c)) :effect (Done)))"""
CHAIN_STREAMS = """(define (stream chain)
  (:stream s-next :inputs (?a) :domain (Cell ?a) :outputs (?b) :certified (and (Cell ?b) (Next ?a ?b))))"""


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_a_sampler_may_give_a_value_of_the_problem(algorithm: str) -> None:
    """Cells on a line: the target (5,) is named only by an initial fact, and the cell sampler
    reaches it on its fifth step. A stand-in never equals (5,), so the proof must let a sampler's
    output be the problem's own values: without that it called this problem unsolvable."""
    init = [("Cell", (0,)), ("At", (0,)), ("Target", (5,))]
    p = TampProblem.from_python(CHAIN, CHAIN_STREAMS, init, ("Done",), {"s-next": lambda a: iter([((a[0] + 1,),)])})
    s = solve(p, algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.args for step in s.plan] == [((i,), (i + 1,)) for i in range(5)] + [((5,),)]

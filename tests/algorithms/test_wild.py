"""Wild outputs: a stream's callable gives facts beyond its :certified ones (tamp.WildOutput)."""
from __future__ import annotations

import pytest

from tamp import WildOutput
from tamp.api import solve
from tamp.errors import StreamError
from tamp.problem import TampProblem
from tamp.status import Status

DOMAIN = """(define (domain line)
  (:predicates (Conf ?q) (Target ?q) (Edge ?a ?b) (At ?q) (Seen ?q))
  (:action move :parameters (?a ?b)
    :precondition (and (Edge ?a ?b) (At ?a))
    :effect (and (At ?b) (not (At ?a)) (increase (total-cost) 1))))"""
# `hop` promises a midpoint between a conf and a target; on a long gap the callable gives instead
# the edges of a chain of unit steps, as wild facts: the only way to reach the target
STREAMS = """(define (stream line)
  (:stream hop :inputs (?a ?b) :domain (and (Conf ?a) (Target ?b)) :outputs (?m)
    :certified (and (Conf ?m) (Edge ?a ?m) (Edge ?m ?b))))"""
INIT = [("Conf", 0), ("At", 0), ("Target", 6)]


def chain(a, b):
    if b - a <= 2:
        yield ((a + b) // 2,)
    else:
        yield WildOutput(facts=[f for x in range(a, b) for f in (("Conf", x + 1), ("Edge", x, x + 1))])


def make(hop=chain, stream_text=STREAMS):
    return TampProblem.from_python(DOMAIN, stream_text, INIT, ("At", 6), {"hop": hop})


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_wild_facts_are_known_facts_for_later_searches(algorithm: str) -> None:
    s = solve(make(), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [tuple(step.args) for step in s.plan] == [(x, x + 1) for x in range(6)]
    assert s.cost == 6.0
    assert ("edge", 2, 3) in {(f[0].lower(),) + tuple(f[1:]) for f in s.certificate}


def test_without_its_wild_facts_the_problem_has_no_plan() -> None:
    """The check above can fail: the same stream, its facts dropped, leaves the target unreachable."""
    def no_facts(a, b):
        for out in chain(a, b):
            if not isinstance(out, WildOutput):
                yield out

    s = solve(make(no_facts), algorithm="incremental", max_time=30, seed=0)
    assert s.status is not Status.SOLVED


def test_a_wild_output_may_carry_an_output_too() -> None:
    def both(a, b):
        yield WildOutput(((a + b) // 2,), facts=[("Edge", a, b)])

    s = solve(make(both), algorithm="adaptive", max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [tuple(step.args) for step in s.plan] == [(0, 6)]  # the wild edge: one move, not two


def test_a_test_may_give_wild_facts() -> None:
    streams = STREAMS[:-1] + """
  (:stream near :inputs (?a ?b) :domain (and (Conf ?a) (Target ?b)) :certified (Edge ?a ?b)))"""
    def near(a, b):  # false (too far), but knows a way round
        return WildOutput(False, facts=[("Conf", 3), ("Edge", a, 3), ("Edge", 3, b)])

    def nothing(a, b):
        return iter(())

    s = solve(TampProblem.from_python(DOMAIN, streams, INIT, ("At", 6), {"hop": nothing, "near": near}),
              algorithm="incremental", max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [tuple(step.args) for step in s.plan] == [(0, 3), (3, 6)]


@pytest.mark.parametrize("facts,fragment", [
    ([("Nowhere", 1)], "predicate 'Nowhere' is not declared in the domain"),
    ([("Edge", 1)], "'Edge' takes 2 argument(s), got 1"),
    ([("At", 1)], "'At' is changed by action 'move', not a static predicate"),
    ([("Edge", 1, {"x": 2})], "unusable value in the wild fact"),
    (["Edge"], "gave the wild fact 'Edge'; expected a tuple"),
    ("Edge", "expected a list of fact tuples"),
])
def test_bad_wild_facts_name_the_stream(facts, fragment: str) -> None:
    def bad(a, b):
        yield WildOutput(facts=facts)

    with pytest.raises(StreamError) as info:
        solve(make(bad), algorithm="incremental", max_time=30)
    assert "stream 'hop' on hop(0, 6)" in info.value.message
    assert fragment in info.value.message


def test_a_fluent_stream_cannot_give_wild_facts() -> None:
    domain = """(define (domain line)
  (:predicates (Conf ?q) (Target ?q) (Edge ?a ?b) (At ?q) (Motion ?a ?t ?b))
  (:action move :parameters (?a ?t ?b)
    :precondition (and (Motion ?a ?t ?b) (At ?a))
    :effect (and (At ?b) (not (At ?a)))))"""
    streams = """(define (stream line)
  (:stream motion :inputs (?a ?b) :domain (and (Conf ?a) (Target ?b)) :fluents (At) :outputs (?t)
    :certified (Motion ?a ?t ?b)))"""

    def motion(a, b, fluents=()):
        yield WildOutput(((a, b),), facts=[("Edge", a, b)])

    with pytest.raises(StreamError, match="stream 'motion' on motion.0, 6. gave a WildOutput with facts, but it is a "
                                          "fluent stream"):
        solve(TampProblem.from_python(domain, streams, INIT, ("At", 6), {"motion": motion}),
              algorithm="adaptive", max_time=30)


@pytest.mark.parametrize("algorithm,status", [("adaptive", Status.FAILED), ("focused", Status.FAILED),
                                              ("incremental", Status.UNSOLVABLE)])
def test_no_unsolvable_proof_from_the_optimistic_closure_once_streams_give_wild_facts(algorithm, status) -> None:
    """The chain stops one short of the target. The optimistic closure foresees only declared
    facts, so once a stream gave undeclared ones its exhaustion proves nothing: failed, not
    unsolvable. The incremental algorithm has called every instance to its end: a proof."""
    def short(a, b):
        if b - a <= 2:
            return
        yield WildOutput(facts=[f for x in range(a, b - 2) for f in (("Conf", x + 1), ("Edge", x, x + 1))])

    s = solve(make(short), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is status, s.message
    if status is Status.FAILED:
        assert "streams gave wild facts (hop), which the optimistic closure cannot foresee" in s.message


def test_wild_facts_cross_from_a_worker_process() -> None:
    """With every stream in a worker process (``isolation="process"``) the WildOutput is
    pickled back, and the plan is the in-process one."""
    here = solve(make(), algorithm="adaptive", max_time=30, seed=0)
    away = solve(make(), algorithm="adaptive", max_time=30, seed=0, isolation="process")
    assert away.status is Status.SOLVED, away.message
    assert [tuple(s.args) for s in away.plan] == [tuple(s.args) for s in here.plan] == [(x, x + 1) for x in range(6)]
    assert away.stats["streams"]["hop"]["wild_facts"] == here.stats["streams"]["hop"]["wild_facts"] > 0
    assert away.stats["isolation"]["isolated"] == ["hop"] and away.stats["isolation"]["forks"] == 1

"""A stream that certifies a fact of a value it takes (not one it makes) is bound before the
steps and tests whose :domain needs that fact: PDDLStream's pr2_belief, whose
``inverse-visibility`` certifies ``(BConf ?bq)`` of the base conf it is given."""
from __future__ import annotations

import pytest

from tamp import TampProblem, costly, solve
from tamp.status import Status

DOMAIN = """
(define (domain look)
  (:requirements :strips)
  (:predicates (Spot ?q) (Conf ?q) (Looked ?q ?h) (Motion ?q ?t) (Ok ?q) (Done))
  (:action go :parameters (?q ?t ?h)
    :precondition (and (Motion ?q ?t) (Looked ?q ?h) (Ok ?q))
    :effect (Done)))
"""
STREAMS = """
(define (stream look)
  (:stream sample-spot :outputs (?q) :certified (Spot ?q))
  (:stream motion :inputs (?q) :domain (Conf ?q) :outputs (?t) :certified (Motion ?q ?t))
  (:stream look :inputs (?q) :domain (Spot ?q) :outputs (?h) :certified (and (Looked ?q ?h) (Conf ?q)))
  (:stream t-ok :inputs (?q) :domain (Conf ?q) :certified (Ok ?q)))
"""


def problem(init: list[tuple], calls: list[str], costly_look: bool = False) -> TampProblem:
    def logged(name, out):
        def stream(*args):
            calls.append(name)
            yield out(*args)
        return stream

    def t_ok(q):
        calls.append("t-ok")
        return True

    streams = {"sample-spot": logged("sample-spot", lambda: ("s1",)),
               "motion": logged("motion", lambda q: (f"t({q})",)),
               "look": logged("look", lambda q: (f"h({q})",)), "t-ok": t_ok}
    if costly_look:  # a costly step is bound last among those ready: not before what needs it
        streams["look"] = costly(streams["look"])
    return TampProblem.from_python(DOMAIN, STREAMS, init, ("Done",), streams)


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
@pytest.mark.parametrize("init", [[], [("Spot", "s0")]], ids=["sampled-spot", "given-spot"])
@pytest.mark.parametrize("costly_look", [False, True], ids=["cheap", "costly"])
def test_the_certifier_of_a_domain_fact_is_bound_first(algorithm: str, init: list, costly_look: bool) -> None:
    """``motion`` and the test ``t-ok`` need ``(Conf ?q)``, which only ``look`` certifies, of a
    spot it takes. Bound in the plan's order (motion first), the motion's domain did not hold
    and the test on the given spot was judged dead: no plan."""
    calls: list[str] = []
    solution = solve(problem(init, calls, costly_look), algorithm=algorithm, max_time=10, seed=0)
    assert solution.status is Status.SOLVED, solution.message
    (step,) = solution.plan
    spot = "s0" if init else "s1"
    assert step.action == "go" and step.args == (spot, f"t({spot})", f"h({spot})")
    assert calls.index("look") < calls.index("motion") and calls.index("look") < calls.index("t-ok")
    assert calls.count("motion") == 1 and calls.count("look") == 1

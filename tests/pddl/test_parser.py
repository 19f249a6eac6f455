"""The PDDL front end on hand-written domains covering each supported feature."""
from __future__ import annotations

import pytest

from tamp.errors import PDDLError
from tamp.pddl import parse_domain, parse_problem
from tamp.pddl.formulas import And, Atom, Exists, ForAll, Imply, Increase, Not, Or, When, ForAllEffect
from tamp.pddl.sexpr import parse_sexprs

ADL = """
; comment at the top
(define (domain ADL-Test)   ; names are case-insensitive
  (:requirements :adl :derived-predicates :action-costs)
  (:types vehicle place - object truck - vehicle
          cargo)
  (:constants Depot - place)
  (:predicates (at ?v - (either vehicle cargo) ?p - place) (road ?a ?b - place)
               (in ?c - cargo ?t - truck) (reachable ?p - place))
  (:functions (total-cost) - number (dist ?a ?b - place) - number)
  (:derived (reachable ?p - place) (or (= ?p depot) (exists (?q - place) (and (road ?q ?p) (reachable ?q)))))
  (:action DRIVE
    :parameters (?t - truck ?a ?b - place)
    :precondition (and (AT ?t ?a) (road ?a ?b) (not (= ?a ?b))
                       (forall (?c - cargo) (imply (at ?c ?a) (in ?c ?t))))
    :effect (and (not (at ?t ?a)) (at ?t ?b)
                 (forall (?c - cargo) (when (in ?c ?t) (and (at ?c ?b) (not (at ?c ?a)))))
                 (increase (total-cost) (dist ?a ?b)))))
"""

PROBLEM = """
(define (problem p1) (:domain adl-test)
  (:objects T1 - truck A B - place C1 - cargo)
  (:init (at t1 depot) (road depot a) (road a b) (at c1 depot) (in c1 t1)
         (= (dist depot a) 2) (= (dist a b) 3.5) (= (total-cost) 0))
  (:goal (and (at c1 b) (reachable b)))
  (:metric minimize (total-cost)))
"""


def test_sexpr_positions_and_case() -> None:
    exprs = parse_sexprs("(a\n  (B c))", "f.pddl")
    (top,) = exprs
    inner = top[1]
    assert (inner.loc.line, inner.loc.column) == (2, 3)
    assert inner[0].name == "b" and inner[0].raw == "B"


def test_adl_domain() -> None:
    d = parse_domain(ADL, "adl.pddl")
    assert d.name == "adl-test"
    assert d.types.ancestors("truck") == frozenset({"truck", "vehicle", "object"})
    assert d.constants == {"depot": "place"}
    assert d.predicates["at"].params[0].types == ("vehicle", "cargo")
    (drive,) = d.actions
    assert drive.name == "drive" and [p.name for p in drive.params] == ["?t", "?a", "?b"]
    pre = drive.precondition
    assert isinstance(pre, And) and isinstance(pre.parts[2], Not) and isinstance(pre.parts[3], ForAll)
    assert isinstance(pre.parts[3].body, Imply)
    parts = drive.effect.parts
    assert isinstance(parts[2], ForAllEffect) and isinstance(parts[2].effect, When)
    assert parts[3] == Increase(Atom("dist", ("?a", "?b")))
    (ax,) = d.axioms
    assert ax.head == "reachable" and isinstance(ax.body, Or) and isinstance(ax.body.parts[1], Exists)


def test_problem_values_and_metric() -> None:
    d = parse_domain(ADL)
    p = parse_problem(PROBLEM, d)
    assert p.objects["t1"] == "truck" and p.objects["depot"] == "place"
    assert Atom("at", ("t1", "depot")) in p.init
    assert p.function_values[("dist", "a", "b")] == 3.5
    assert p.metric


def test_untyped_and_missing_requirements() -> None:
    d = parse_domain("(define (domain g) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))")
    assert d.requirements == frozenset() and d.actions[0].params[0].types == ("object",)


@pytest.mark.parametrize("text,fragment", [
    ("(define (domain g) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (< (f) 1) :effect (p ?x)))",
     "numeric comparisons are not supported"),
    ("(define (domain g) (:predicates (p ?x) (p ?x ?y)))", "predicate 'p' declared twice, with 1 and 2 argument(s)"),
    ("(define (domain g) (:predicates (p ?x)) (:action a :parameters (?x ?x) :effect (p ?x)))", "parameter '?x' appears twice"),
    ("(define (problem g))", "expected (domain NAME)"),
])
def test_errors(text: str, fragment: str) -> None:
    with pytest.raises(PDDLError) as info:
        parse_domain(text, "x.pddl")
    assert fragment in info.value.message
    assert info.value.location is not None and info.value.location.file == "x.pddl"

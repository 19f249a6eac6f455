"""Normalization and grounding on tiny hand-made tasks."""
from __future__ import annotations

import pytest

from tamp.errors import PDDLError
from tamp.grounding import ground, normalize
from tamp.pddl import parse_domain, parse_problem

ROOMS = """
(define (domain rooms)
  (:requirements :typing :negative-preconditions :conditional-effects)
  (:types room ball)
  (:predicates (at ?r - room) (door ?a ?b - room) (ball-at ?b - ball ?r - room) (carry ?b - ball) (dark ?r - room))
  (:action go :parameters (?a ?b - room)
    :precondition (and (at ?a) (door ?a ?b) (not (dark ?b)))
    :effect (and (not (at ?a)) (at ?b)
                 (forall (?x - ball) (when (carry ?x) (and (ball-at ?x ?b) (not (ball-at ?x ?a)))))))
  (:action pick :parameters (?x - ball ?r - room)
    :precondition (and (at ?r) (ball-at ?x ?r))
    :effect (carry ?x)))
"""
ROOMS_P = """
(define (problem r1) (:domain rooms)
  (:objects r1 r2 r3 r4 - room b1 b2 - ball)
  (:init (at r1) (door r1 r2) (door r2 r1) (door r2 r3) (door r3 r4) (dark r4) (ball-at b1 r1))
  (:goal (ball-at b1 r3)))
"""


def grounded(domain: str, problem: str):
    d = parse_domain(domain)
    return ground(normalize(d, parse_problem(problem, d)))


def test_only_reachable_and_static_compiled_away() -> None:
    g = grounded(ROOMS, ROOMS_P)
    t = g.task
    names = {str(o) for o in t.operators}
    # r4 is dark: no (go r3 r4); b2 is nowhere: never picked; door facts are static
    assert "(go r3 r4)" not in names and "(pick b2 r1)" not in names
    assert {"(go r1 r2)", "(go r2 r1)", "(go r2 r3)", "(pick b1 r1)"} <= names
    assert not any(f.startswith("(door") for f in t.facts)
    assert not any(f.startswith("(dark") for f in t.facts)
    assert "(at r4)" not in t.facts
    go = next(o for o in t.operators if str(o) == "(go r2 r3)")
    assert go.neg == ()  # (dark r3) is static and false: compiled away
    assert [t.facts[f] for f in go.pre] == ["(at r2)"]


def test_conditional_effects_are_kept() -> None:
    t = grounded(ROOMS, ROOMS_P).task
    go = next(o for o in t.operators if str(o) == "(go r1 r2)")
    (cond,) = go.cond
    assert [t.facts[f] for f in cond.pre] == ["(carry b1)"]
    assert [t.facts[f] for f in cond.add] == ["(ball-at b1 r2)"]
    assert [t.facts[f] for f in cond.delete] == ["(ball-at b1 r1)"]
    state = t.initial_state()
    moved = t.successor(state, go)
    assert "(ball-at b1 r1)" in t.fact_names(moved)  # not carried: the ball stays


AXIOMS = """
(define (domain chain)
  (:requirements :derived-predicates :negative-preconditions :typing)
  (:types node)
  (:predicates (edge ?a ?b - node) (on ?a - node) (reach ?a - node) (unreached ?a - node) (src ?a - node))
  (:derived (reach ?a - node) (or (src ?a) (exists (?b - node) (and (reach ?b) (edge ?b ?a) (on ?a)))))
  (:derived (unreached ?a - node) (not (reach ?a)))
  (:action switch :parameters (?a - node) :precondition (not (on ?a)) :effect (on ?a)))
"""
AXIOMS_P = """
(define (problem c) (:domain chain)
  (:objects n1 n2 n3 - node)
  (:init (src n1) (edge n1 n2) (edge n2 n3))
  (:goal (and (reach n3) (not (unreached n2)))))
"""


def test_derived_predicates_are_stratified_and_evaluated() -> None:
    t = grounded(AXIOMS, AXIOMS_P).task
    assert len(t.strata) == 2  # reach, then unreached (negation)
    s0 = t.initial_state()
    names = t.fact_names(s0)
    assert "(reach n1)" in names and "(reach n2)" not in names and "(unreached n2)" in names
    on2 = next(o for o in t.operators if str(o) == "(switch n2)")
    s1 = t.successor(s0, on2)
    assert "(reach n2)" in t.fact_names(s1) and "(unreached n2)" not in t.fact_names(s1)


def test_unstratified_negation_is_rejected() -> None:
    bad = AXIOMS.replace("(:derived (unreached ?a - node) (not (reach ?a)))",
                         "(:derived (unreached ?a - node) (not (unreached ?a)))")
    with pytest.raises(PDDLError, match="not stratified"):
        grounded(bad, AXIOMS_P)


def test_unreachable_goal_is_reported() -> None:
    g = grounded(ROOMS, ROOMS_P.replace("(ball-at b1 r3)", "(ball-at b1 r4)"))
    assert g.unreachable_goals == ("(ball-at b1 r4)",)


def test_action_costs_from_static_functions() -> None:
    domain = """(define (domain c) (:requirements :typing :action-costs) (:types p)
      (:predicates (at ?x - p) (link ?x ?y - p)) (:functions (total-cost) - number (len ?x ?y - p) - number)
      (:action go :parameters (?x ?y - p) :precondition (and (at ?x) (link ?x ?y))
        :effect (and (not (at ?x)) (at ?y) (increase (total-cost) (len ?x ?y)) (increase (total-cost) 1))))"""
    problem = """(define (problem c1) (:domain c) (:objects a b - p)
      (:init (at a) (link a b) (= (len a b) 7)) (:goal (at b)) (:metric minimize (total-cost)))"""
    (op,) = grounded(domain, problem).task.operators
    assert op.cost == 8.0
    with pytest.raises(PDDLError, match=r"no value for \(len a b\)"):
        grounded(domain, problem.replace("(= (len a b) 7)", ""))


def test_an_equality_binds_a_variable_no_literal_binds() -> None:
    """``(= ?x ?a)`` and ``(= ?y home)`` bind the derived predicate's head variables: the
    reachability joins through them instead of trying every object for ?x and ?y (the same
    atoms either way)."""
    from tamp.grounding.normalize import NormLiteral
    from tamp.grounding.reachability import Reachability, Rule

    objects = [f"n{i}" for i in range(30)] + ["home"]
    init = [("type@object", o) for o in objects] + [("link", f"n{i}", f"n{(i + 1) % 30}") for i in range(30)]
    body = (NormLiteral("link", ("?a", "?b")), NormLiteral("type@object", ("?x",)), NormLiteral("type@object", ("?y",)))
    eqs = (NormLiteral("=", ("?x", "?a")), NormLiteral("=", ("?y", "home")), NormLiteral("=", ("?b", "?b")))
    rule = Rule("good", ("?x", "?y"), body, eqs, (NormLiteral("good", ("?x", "?y")),))
    visits = []
    reach = Reachability([rule], init, lambda atom: False)
    original = reach._walk

    def counted(plan, k, vals):
        visits.append(k)
        original(plan, k, vals)

    reach._walk = counted  # type: ignore[method-assign]
    reach.run()
    assert reach.atoms["good"] == {(f"n{i}", "home") for i in range(30)}
    assert len(visits) < 5000  # trying every object for ?x (each ?y, each link) alone would be 31 * 30 * 31 joins

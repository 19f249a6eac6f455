"""In which polarity each predicate is used (tamp/algorithms/polarity.py)."""
from __future__ import annotations

from tamp.algorithms.polarity import predicate_polarity
from tamp.pddl import parse_domain

DOMAIN = """(define (domain d) (:requirements :adl :derived-predicates)
  (:predicates (a ?x) (b ?x) (c ?x) (unsafe ?x) (e ?x) (f ?x) (g ?x))
  (:derived (unsafe ?x) (and (a ?x) (not (b ?x))))
  (:action go :parameters (?x)
    :precondition (and (not (unsafe ?x)) (imply (c ?x) (e ?x)))
    :effect (when (not (f ?x)) (g ?x))))"""


def test_signs_flow_through_derived_predicates_imply_and_effect_conditions() -> None:
    signs = predicate_polarity(parse_domain(DOMAIN))
    assert signs["unsafe"] == {False}
    assert signs["a"] == {False} and signs["b"] == {True}  # (not unsafe) flips unsafe's body
    assert signs["c"] == {False} and signs["e"] == {True}  # the antecedent of imply is negative
    assert signs["f"] == {False}  # a conditional effect's condition counts
    assert "g" not in signs  # effects are not conditions

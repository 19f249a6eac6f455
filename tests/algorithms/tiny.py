"""A tiny TAMP problem built in Python: reach a number from 0 by sampled steps."""
from __future__ import annotations

DOMAIN = """
(define (domain walk)
  (:requirements :strips :negative-preconditions)
  (:predicates (Num ?x) (Step ?x ?y) (At ?x) (Goal ?x) (Bad ?x))
  (:functions (total-cost) - number (Len ?x ?y) - number)
  (:action step :parameters (?x ?y)
    :precondition (and (Step ?x ?y) (At ?x) (not (Bad ?y)))
    :effect (and (At ?y) (not (At ?x)) (increase (total-cost) (Len ?x ?y)))))
"""

STREAMS = """
(define (stream walk)
  (:stream next :inputs (?x) :domain (Num ?x) :outputs (?y) :certified (and (Num ?y) (Step ?x ?y)))
  (:predicate (Bad ?x) (Num ?x))
  (:function (Len ?x ?y) (Step ?x ?y)))
"""


def successor(x):
    yield (x + 1,)
    yield (x + 2,)


def init_facts():
    return [("Num", 0), ("At", 0)]

"""Derived facts along a path: the successor's incremental update (only the heads whose rules
read a changed fact) gives exactly the state derived afresh from its basic facts."""
from __future__ import annotations

import random

import pytest

from tamp.grounding import ground, normalize
from tamp.pddl import parse_domain, parse_problem

from ..conftest import BENCHMARKS

# a recursive derived predicate (a stratum whose heads read each other) next to a plain one and
# one over a negation of it (a higher stratum)
BRIDGES = """(define (domain bridges) (:requirements :strips :derived-predicates :negative-preconditions)
  (:predicates (bridge ?a ?b) (site ?a) (reach ?a ?b) (cut ?a) (isolated ?a) (home ?a))
  (:derived (reach ?a ?b) (bridge ?a ?b))
  (:derived (reach ?a ?c) (exists (?b) (and (reach ?a ?b) (bridge ?b ?c))))
  (:derived (cut ?a) (and (site ?a) (not (home ?a)) (not (reach ?a ?a))))
  (:derived (isolated ?a) (and (site ?a) (forall (?b) (or (not (site ?b)) (not (reach ?b ?a))))))
  (:action build :parameters (?a ?b) :precondition (and (site ?a) (site ?b) (not (bridge ?a ?b)))
    :effect (bridge ?a ?b))
  (:action burn :parameters (?a ?b) :precondition (bridge ?a ?b) :effect (not (bridge ?a ?b)))
  (:action move-home :parameters (?a ?b) :precondition (and (home ?a) (site ?b))
    :effect (and (not (home ?a)) (home ?b))))"""
BRIDGES_P = """(define (problem b) (:domain bridges) (:objects s0 s1 s2 s3)
  (:init (site s0) (site s1) (site s2) (site s3) (home s0) (bridge s0 s1))
  (:goal (reach s3 s0)))"""


def walk(task, steps: int, seed: int) -> int:
    """Random walks from the initial state; every successor checked against a fresh derive."""
    rng = random.Random(seed)
    checked = 0
    state = task.initial_state()
    for _ in range(steps):
        ops = [op for op in task.operators if op.applicable(state)]
        if not ops:
            state = task.initial_state()
            continue
        op = rng.choice(ops)
        new = task.successor(state, op)
        assert new == task.derive(op.apply_basic(state)), f"after {op}"
        state = new
        checked += 1
    return checked


def test_a_recursive_stratum_and_the_strata_above_it() -> None:
    d = parse_domain(BRIDGES)
    task = ground(normalize(d, parse_problem(BRIDGES_P, d))).task
    assert len(task.strata) >= 2
    assert walk(task, 400, 0) == 400


@pytest.mark.skipif(not (BENCHMARKS / "tasks.tsv").exists(), reason="shared/benchmarks not present")
@pytest.mark.parametrize("folder, problem", [("psr-middle", "p01-s17-n2-l2-f30.pddl"),
                                             ("airport-adl", "p01-airport1-p1.pddl"),
                                             ("optical-telegraphs", None), ("philosophers", None)])
def test_ipc_domains_with_derived_predicates(folder: str, problem: str | None) -> None:
    path = BENCHMARKS / folder
    problem_file = path / problem if problem else sorted(p for p in path.glob("*.pddl") if p.name != "domain.pddl")[0]
    d = parse_domain((path / "domain.pddl").read_text())
    task = ground(normalize(d, parse_problem(problem_file.read_text(), d))).task
    assert task.strata
    assert walk(task, 300, 1) > 0

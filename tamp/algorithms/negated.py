"""Tests used only under ``not``: plan with the answers that came back false.

A collision test such as ``(CFreeTrajPose ?t ?o ?p)`` typically appears only as
``(not (CFreeTrajPose ...))`` inside a derived "unsafe" predicate that actions
require to be false (so the test is wanted true). Assuming
every such test true for every optimistic object makes the optimistic task
grow with (trajectories x poses) facts. Instead, each literal
``(not (P ...))`` of such a predicate is compiled to an atom of ``~P`` (a name
no PDDL file can spell), whose facts are the instances of the test that were
evaluated and came back false. Unevaluated tests are then helpful by default,
with no facts at all; evaluated ones are exact. Every test on real values is
evaluated before a real search, so for real plans ``~P`` is exactly ``not P``.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any

from tamp.algorithms.polarity import effect_conditions, predicate_polarity
from tamp.pddl.formulas import (
    NEGATED_TEST_PREFIX, And, AndEffect, Atom, Exists, ForAll, ForAllEffect, Formula, Imply, Not, Or, When,
)
from tamp.pddl.model import Domain, Predicate
from tamp.problem import TampProblem

PREFIX = NEGATED_TEST_PREFIX


def _count(f: Formula, tests: set[str], pos: set[str], neg: set[str]) -> None:
    if isinstance(f, Not) and isinstance(f.part, Atom):
        (neg if f.part.predicate in tests else pos).add(f.part.predicate)
    elif isinstance(f, Atom):
        pos.add(f.predicate)
    elif isinstance(f, Not):
        _count(f.part, tests, pos, pos)  # a test under a compound negation: not a plain literal
    elif isinstance(f, (And, Or)):
        for p in f.parts:
            _count(p, tests, pos, neg)
    elif isinstance(f, Imply):
        _count(f.antecedent, tests, pos, pos)
        _count(f.consequent, tests, pos, neg)
    elif isinstance(f, (Exists, ForAll)):
        _count(f.body, tests, pos, neg)


def _conditions(domain: Domain) -> list[Formula]:
    out: list[Formula] = [a.precondition for a in domain.actions] + [ax.body for ax in domain.axioms]
    for a in domain.actions:
        effect_conditions(a.effect, out)
    return out


def _goal_predicates(goal: Any, out: set[str]) -> None:
    if isinstance(goal, (tuple, list)) and goal and isinstance(goal[0], str):
        out.add(goal[0].lower())
        for part in goal[1:]:
            _goal_predicates(part, out)


def negated_only(problem: TampProblem) -> frozenset[str]:
    """Predicates certified only by tests and used only as plain negated literals."""
    tests = {a.predicate for d in problem.streams.streams if d.is_test for a in d.certified}
    produced = {a.predicate for d in problem.streams.streams if not d.is_test for a in d.certified}
    initial = {f[0].lower() for f in problem.init if isinstance(f, tuple) and f and isinstance(f[0], str)}
    pos: set[str] = set()
    neg: set[str] = set()
    for f in _conditions(problem.domain):
        _count(f, tests, pos, neg)
    _goal_predicates(problem.goal, pos)
    # the literal (not (P ...)) must itself sit in negative contexts only (inside a derived
    # "unsafe" predicate that actions require false): then P's own uses are all positive, the
    # helpful default is "no false answer known", and that needs no facts
    signs = predicate_polarity(problem.domain)
    return frozenset(p for p in neg if p not in pos and p not in produced and p not in initial
                     and signs.get(p) == {True})


def _rewrite(f: Formula, preds: frozenset[str]) -> Formula:
    if isinstance(f, Not) and isinstance(f.part, Atom) and f.part.predicate in preds:
        return Atom(PREFIX + f.part.predicate, f.part.args, f.part.loc)
    if isinstance(f, Not):
        return Not(_rewrite(f.part, preds))
    if isinstance(f, And):
        return And(tuple(_rewrite(p, preds) for p in f.parts))
    if isinstance(f, Or):
        return Or(tuple(_rewrite(p, preds) for p in f.parts))
    if isinstance(f, Imply):
        return Imply(_rewrite(f.antecedent, preds), _rewrite(f.consequent, preds))
    if isinstance(f, Exists):
        return Exists(f.params, _rewrite(f.body, preds))
    if isinstance(f, ForAll):
        return ForAll(f.params, _rewrite(f.body, preds))
    return f


def _rewrite_effect(e: Any, preds: frozenset[str]) -> Any:
    if isinstance(e, AndEffect):
        return AndEffect(tuple(_rewrite_effect(p, preds) for p in e.parts))
    if isinstance(e, When):
        return When(_rewrite(e.condition, preds), _rewrite_effect(e.effect, preds))
    if isinstance(e, ForAllEffect):
        return ForAllEffect(e.params, _rewrite_effect(e.effect, preds))
    return e


def compile_negated_tests(problem: TampProblem) -> tuple[TampProblem, frozenset[str]]:
    """The problem with ``(not (P ...))`` as ``(~P ...)`` for each negated-only test predicate."""
    preds = negated_only(problem)
    if not preds:
        return problem, preds
    d = problem.domain
    predicates = dict(d.predicates)
    for p in preds:
        predicates[PREFIX + p] = Predicate(PREFIX + p, d.predicates[p].params)
    actions = tuple(replace(a, precondition=_rewrite(a.precondition, preds), effect=_rewrite_effect(a.effect, preds))
                    for a in d.actions)
    axioms = tuple(replace(ax, body=_rewrite(ax.body, preds)) for ax in d.axioms)
    return replace(problem, domain=replace(d, predicates=predicates, actions=actions, axioms=axioms)), preds

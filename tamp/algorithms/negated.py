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

Equivalent ways of writing "no collision" compile to the same form: conditions are
first rewritten so that every universal is a negated existential
(``forall x: A -> P`` is ``not exists x: A and not P``, see :func:`canonical`), so a
``forall``/``imply`` precondition, a ``not exists`` and a derived "unsafe" predicate
over ``(not (P ...))`` all end up as ``~P`` literals under a negation.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any

from tamp.algorithms.polarity import effect_conditions, predicate_polarity
from tamp.pddl.formulas import (
    NEGATED_TEST_PREFIX, And, Atom, Exists, ForAll, Formula, Imply, Not, Or, Truth, Visitor, When, transform,
)
from tamp.pddl.model import Domain, Predicate
from tamp.problem import TampProblem

PREFIX = NEGATED_TEST_PREFIX


def canonical(f: Formula, negate: bool = False) -> Formula:
    """``f`` (or its negation) with negations pushed onto atoms and existentials, ``imply``
    expanded, and every universal written as a negated existential. Equivalent to ``f``."""
    return _Canonical().visit(f, negate)


class _Canonical(Visitor):
    """The rules of :func:`canonical`, one per node type."""

    def visit_atom(self, f: Atom, negate: bool) -> Formula:
        return Not(f) if negate else f

    def visit_truth(self, f: Truth, negate: bool) -> Formula:
        return Or(()) if negate else f

    def visit_not(self, f: Not, negate: bool) -> Formula:
        return self.visit(f.part, not negate)

    def _junction(self, f: And | Or, negate: bool) -> Formula:
        kind = Or if isinstance(f, And) == negate else And
        parts: list[Formula] = []
        for p in f.parts:  # flattened: (and (and a b) c) is (and a b c)
            c = self.visit(p, negate)
            parts += c.parts if isinstance(c, kind) else [c]
        return kind(tuple(parts))

    visit_and = visit_or = _junction

    def visit_imply(self, f: Imply, negate: bool) -> Formula:
        return self.visit(Or((Not(f.antecedent), f.consequent)), negate)

    def visit_exists(self, f: Exists, negate: bool) -> Formula:
        inner = Exists(f.params, self.visit(f.body, False))
        return Not(inner) if negate else inner

    def visit_forall(self, f: ForAll, negate: bool) -> Formula:  # forall x: phi == not exists x: not phi
        inner = Exists(f.params, self.visit(f.body, True))
        return inner if negate else Not(inner)


def _canonical_effect(e: Any) -> Any:
    """``e`` with the condition of every conditional effect in canonical form."""
    return transform(e, lambda n: When(canonical(n.condition), n.effect) if isinstance(n, When) else n)


def _count(f: Formula, tests: set[str], pos: set[str], neg: set[str]) -> None:
    """Add to ``neg`` the tests of ``tests`` that ``f`` uses as negated literals, to ``pos`` every
    predicate it uses otherwise."""
    _Uses(tests, pos).visit(f, neg)


class _Uses(Visitor):
    """The rules of :func:`_count`; ``neg`` is where a negated literal of a test goes (an
    ``imply``'s antecedent counts its literals as plain uses)."""

    def __init__(self, tests: set[str], pos: set[str]) -> None:
        self.tests, self.pos = tests, pos

    def visit_atom(self, f: Atom, neg: set[str]) -> None:
        self.pos.add(f.predicate)

    def visit_truth(self, f: Truth, neg: set[str]) -> None:
        pass

    def visit_not(self, f: Not, neg: set[str]) -> None:
        if isinstance(f.part, Atom):
            (neg if f.part.predicate in self.tests else self.pos).add(f.part.predicate)
        else:  # a compound negation (a negated existential): plain literals inside still count as
            self.visit(f.part, neg)  # such; that their context is negative is the polarity's to check

    def _parts(self, f: And | Or, neg: set[str]) -> None:
        for p in f.parts:
            self.visit(p, neg)

    visit_and = visit_or = _parts

    def visit_imply(self, f: Imply, neg: set[str]) -> None:
        self.visit(f.antecedent, self.pos)
        self.visit(f.consequent, neg)

    def _body(self, f: Exists | ForAll, neg: set[str]) -> None:
        self.visit(f.body, neg)

    visit_exists = visit_forall = _body


def _conditions(domain: Domain) -> list[Formula]:
    out: list[Formula] = [a.precondition for a in domain.actions] + [ax.body for ax in domain.axioms]
    for a in domain.actions:
        effect_conditions(a.effect, out)
    return [canonical(f) for f in out]


def goal_shape(goal: Any) -> Formula:
    """problem.py's goal tuples as a formula of the same structure (arguments left out)."""
    head = goal[0].lower()
    parts = goal[1:]
    if head in ("and", "or"):
        return (And if head == "and" else Or)(tuple(goal_shape(g) for g in parts))
    if head == "not":
        return Not(goal_shape(parts[0]))
    if head == "imply":
        return Imply(goal_shape(parts[0]), goal_shape(parts[1]))
    if head in ("exists", "forall"):
        return (Exists if head == "exists" else ForAll)((), goal_shape(parts[1]))
    return Atom(head, ())


def negated_only(problem: TampProblem) -> frozenset[str]:
    """Predicates certified only by tests and used only as plain negated literals."""
    tests = {a.predicate for d in problem.streams.streams if d.is_test for a in d.certified}
    produced = {a.predicate for d in problem.streams.streams if not d.is_test for a in d.certified}
    initial = {f[0].lower() for f in problem.init if isinstance(f, tuple) and f and isinstance(f[0], str)}
    pos: set[str] = set()
    neg: set[str] = set()
    goal = goal_shape(problem.goal)
    for f in _conditions(problem.domain) + [canonical(goal)]:
        _count(f, tests, pos, neg)
    # the literal (not (P ...)) must itself sit in negative contexts only (inside a derived
    # "unsafe" predicate that actions require to be false): then P's own uses are all positive, the
    # helpful default is "no false answer known", and that needs no facts
    signs = predicate_polarity(problem.domain, goal)
    return frozenset(p for p in neg if p not in pos and p not in produced and p not in initial
                     and signs.get(p) == {True})


def _rewrite(f: Any, preds: frozenset[str]) -> Any:
    """``(not (P ...))`` of a test used only negated becomes ``(~P ...)``, in a condition or in
    the conditions of an effect."""
    def one(n: Any) -> Any:
        if isinstance(n, Not) and isinstance(n.part, Atom) and n.part.predicate in preds:
            return Atom(PREFIX + n.part.predicate, n.part.args, n.part.loc)
        return n

    return transform(f, one)


_rewrite_effect = _rewrite


def compile_condition(f: Formula, preds: frozenset[str]) -> Formula:
    """A condition (a precondition, an axiom body, the goal) in canonical form with
    ``(not (P ...))`` as ``(~P ...)`` for the negated-only tests ``preds``."""
    return _rewrite(canonical(f), preds) if preds else f


def compile_negated_tests(problem: TampProblem) -> tuple[TampProblem, frozenset[str]]:
    """The problem with ``(not (P ...))`` as ``(~P ...)`` for each negated-only test predicate."""
    preds = negated_only(problem)
    if not preds:
        return problem, preds
    d = problem.domain
    predicates = dict(d.predicates)
    for p in preds:
        predicates[PREFIX + p] = Predicate(PREFIX + p, d.predicates[p].params)
    actions = tuple(replace(a, precondition=compile_condition(a.precondition, preds),
                            effect=_rewrite_effect(_canonical_effect(a.effect), preds)) for a in d.actions)
    axioms = tuple(replace(ax, body=compile_condition(ax.body, preds)) for ax in d.axioms)
    return replace(problem, domain=replace(d, predicates=predicates, actions=actions, axioms=axioms)), preds

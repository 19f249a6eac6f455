"""Canonical conditions and tests used only negated (tamp/algorithms/negated.py)."""
from __future__ import annotations

from pathlib import Path

from tamp import load
from tamp.algorithms.negated import canonical, compile_condition, compile_negated_tests, negated_only
from tamp.pddl.formulas import NEGATED_TEST_PREFIX, And, Atom, Exists, ForAll, Imply, Not, Or, TypedVar, walk

ROOT = Path(__file__).resolve().parents[2]
BLOCKS2D = ROOT / "domains" / "blocks2d"
X = TypedVar("?x")
P, Q = Atom("p", ("?x",)), Atom("q", ("?x",))


def test_forall_imply_becomes_a_negated_existential() -> None:
    f = ForAll((X,), Imply(P, Q))
    assert canonical(f) == Not(Exists((X,), And((P, Not(Q))))) == canonical(Not(Exists((X,), And((P, Not(Q))))))


def test_negations_are_pushed_onto_atoms_and_conjunctions_flattened() -> None:
    f = Not(And((P, And((Q, Not(Atom("r", ())))))))
    assert canonical(f) == Or((Not(P), Not(Q), Atom("r", ())))


def test_blocks2d_collision_test_is_negated_only_in_both_forms() -> None:
    for domain in ("domain.pddl", "domain_forall.pddl"):
        problem = load(domain=BLOCKS2D / domain, stream=BLOCKS2D / "stream.pddl", problem=BLOCKS2D / "problem.py",
                       name="blocked", seed=1)
        assert negated_only(problem) == {"cfree"}, domain
        compiled, preds = compile_negated_tests(problem)
        assert preds == {"cfree"}
        conditions = [a.precondition for a in compiled.domain.actions] + [x.body for x in compiled.domain.axioms]
        atoms = {n.predicate for c in conditions for n in walk(c) if isinstance(n, Atom)}
        assert NEGATED_TEST_PREFIX + "cfree" in atoms and "cfree" not in atoms, domain


def test_compile_condition_replaces_only_the_listed_predicates() -> None:
    f = And((Not(P), Not(Q)))
    assert compile_condition(f, frozenset({"p"})) == And((Atom(NEGATED_TEST_PREFIX + "p", ("?x",)), Not(Q)))

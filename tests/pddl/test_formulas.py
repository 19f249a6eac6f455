"""The AST's one traversal (tamp/pddl/formulas.py): walk, transform, rename, free variables, signs."""
from __future__ import annotations

from tamp.pddl import parse_domain
from tamp.pddl.formulas import (
    And, AndEffect, Atom, Exists, ForAll, ForAllEffect, Imply, Increase, Literal, Not, TypedVar, When,
    atoms_of, free_variables, rename, signed_atoms, transform, walk,
)
from tamp.pddl.stream_parser import parse_streams
import tamp.pddl.stream_parser as stream_parser

X, Y = TypedVar("?x"), TypedVar("?y")
P = Atom("p", ("?x", "?y"))
Q = Atom("q", ("?x",))


def test_walk_visits_parents_first_left_to_right_effects_included() -> None:
    e = AndEffect((When(And((P, Not(Q))), Literal(Atom("r", ("?x",)))), Increase(Atom("cost", ("?y",)))))
    kinds = [type(n).__name__ for n in walk(e)]
    assert kinds == ["AndEffect", "When", "And", "Atom", "Not", "Atom", "Literal", "Atom", "Increase", "Atom"]


def test_walk_is_iterative_at_any_depth() -> None:
    f = Q
    for _ in range(20000):  # far deeper than Python's recursion limit
        f = Not(f)
    assert sum(1 for n in walk(f) if isinstance(n, Atom)) == 1


def test_rename_leaves_quantified_variables_alone() -> None:
    f = And((P, Exists((X,), Imply(P, Q))))
    out = rename(f, {"?x": "a", "?y": "b"})
    assert out == And((Atom("p", ("a", "b")), Exists((X,), Imply(Atom("p", ("?x", "b")), Q))))
    e = ForAllEffect((Y,), Literal(Atom("p", ("?x", "?y")), negated=True))
    assert rename(e, {"?x": "a", "?y": "b"}) == ForAllEffect((Y,), Literal(Atom("p", ("a", "?y")), negated=True))


def test_free_variables_and_atoms() -> None:
    f = ForAll((X,), Imply(P, Not(Q)))
    assert free_variables(f) == {"?y"}
    assert atoms_of(f) == [P, Q]


def test_signed_atoms_flip_under_not_and_antecedent() -> None:
    f = And((Imply(P, Q), Not(Atom("r", ()))))
    assert [(a.predicate, s) for a, s in signed_atoms(f)] == [("p", False), ("q", True), ("r", False)]
    g = ForAll((X,), Q)
    assert [s for _, s in signed_atoms(g)] == [True]
    assert [s for _, s in signed_atoms(g, universal_negates=True)] == [False]


def test_transform_rebuilds_bottom_up_and_keeps_unchanged_nodes() -> None:
    f = And((Not(Q), Exists((Y,), Not(P))))
    swapped = transform(f, lambda n: Atom("~" + n.part.predicate, n.part.args)
                        if isinstance(n, Not) and isinstance(n.part, Atom) else n)
    assert swapped == And((Atom("~q", ("?x",)), Exists((Y,), Atom("~p", ("?x", "?y")))))
    assert transform(f, lambda n: n) is f


def test_the_stream_parser_docstring_example_parses() -> None:
    doc = stream_parser.__doc__
    example = doc[doc.index("(define (stream"):].split('"""')[0]
    example = "\n".join(line.split(";")[0] for line in example.splitlines())
    domain = parse_domain("""(define (domain d) (:predicates (Pose ?b ?p) (Grasp ?b ?g) (Kin ?b ?q ?p ?g)
        (Conf ?q) (CFree ?b ?p ?b2 ?p2) (Traj ?t) (Collides ?t ?b ?p)) (:functions (Dist ?q1 ?q2)))""")
    spec = parse_streams(example, domain)
    assert [s.name for s in spec.streams] == ["s-ik", "t-cfree"]
    assert [f.name for f in spec.functions] == ["dist"] and [p.name for p in spec.predicates] == ["collides"]
    assert spec.streams[1].is_test and spec.streams[0].outputs == ("?q",)

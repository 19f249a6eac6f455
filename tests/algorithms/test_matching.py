"""tamp/algorithms/matching.py: the planned join gives exactly the bindings, in exactly the order,
of matching one atom at a time (the most bound first) over the facts in insertion order."""
from __future__ import annotations

import random

from tamp.algorithms.matching import FactIndex, bindings
from tamp.pddl.formulas import Atom


def reference(atoms, facts, binding):
    """The specification: the atom with the most bound arguments first (the earliest of equals),
    each over every fact of its predicate in insertion order, arguments checked one by one."""
    if not atoms:
        yield binding
        return

    def bound(a):
        return sum(1 for x in a.args if not x.startswith("?") or x in binding)

    k = max(range(len(atoms)), key=lambda i: (bound(atoms[i]), -i))
    atom, rest = atoms[k], atoms[:k] + atoms[k + 1:]
    for fact in facts:
        if fact[0] != atom.predicate or len(fact) != len(atom.args) + 1:
            continue
        extended = dict(binding)
        if all(extended.setdefault(t, v) == v if t.startswith("?") else t == v for t, v in zip(atom.args, fact[1:])):
            yield from reference(rest, facts, extended)


def test_random_conjunctions_match_as_the_reference_does_in_the_same_order() -> None:
    rng = random.Random(7)
    objects = ["a", "b", "c", "d"]
    variables = ["?x", "?y", "?z", "?w"]
    for _ in range(400):
        index, facts = FactIndex(), []
        for _ in range(rng.randint(0, 40)):
            pred = rng.choice(["p", "q", "r"])
            fact = (pred,) + tuple(rng.choice(objects) for _ in range(rng.randint(1, 3)))
            if index.add(fact):
                facts.append(fact)
        atoms = [Atom(rng.choice(["p", "q", "r"]),
                      tuple(rng.choice(variables + objects[:1]) for _ in range(rng.randint(1, 3))))
                 for _ in range(rng.randint(0, 3))]
        start = {v: rng.choice(objects) for v in variables if rng.random() < 0.2}
        # lookups made before more facts arrive must not leave the argument index stale
        assert bindings(atoms, index, dict(start)) == list(reference(atoms, facts, dict(start)))
        extra = ("p", rng.choice(objects), rng.choice(objects))
        if index.add(extra):
            facts.append(extra)
        assert bindings(atoms, index, dict(start)) == list(reference(atoms, facts, dict(start)))
        copy = index.copy()
        copy.add(("q", "e"))
        assert ("q", "e") not in index and bindings([Atom("q", ("?x",))], index) == \
            [{"?x": f[1]} for f in facts if f[0] == "q" and len(f) == 2]

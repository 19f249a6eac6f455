"""tamp/algorithms/matching.py: the planned join gives exactly the bindings, in exactly the order,
of matching one atom at a time (the most bound first) over the facts in insertion order; the
semi-naive join over facts added since gives exactly the bindings that are new, and sorted, in
that order too."""
from __future__ import annotations

import random

from tamp.algorithms.matching import FactIndex, Skip, bindings, in_join_order, new_bindings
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


def test_new_bindings_in_join_order_are_the_new_ones_of_a_full_join_in_its_order() -> None:
    rng = random.Random(11)
    objects = ["a", "b", "c", "d"]
    variables = ["?x", "?y", "?z"]
    checked = 0
    for _ in range(400):
        index = FactIndex()
        atoms = [Atom(rng.choice(["p", "q", "r"]),
                      tuple(rng.choice(variables + objects[:1]) for _ in range(rng.randint(1, 3))))
                 for _ in range(rng.randint(1, 3))]
        seen: list[dict] = []
        start = 0
        for _ in range(rng.randint(1, 4)):  # passes, each after a few more facts
            for _ in range(rng.randint(0, 15)):
                pred = rng.choice(["p", "q", "r"])
                index.add((pred,) + tuple(rng.choice(objects) for _ in range(rng.randint(1, 3))))
            full = bindings(atoms, index)
            expected = [b for b in full if b not in seen]
            found = in_join_order(atoms, index, new_bindings(atoms, index, index.since(start)))
            assert found == expected
            checked += len(found)
            seen, start = full, len(index)
        assert index.since(0).order == index.order
    assert checked > 100  # the passes did find new bindings (225)


def test_a_skip_leaves_out_exactly_the_bindings_on_its_values_and_says_whether_any_was_whole() -> None:
    """What the optimistic closure asks of a sampler at the limit (an input at the limit puts it
    over): the join with a Skip gives the bindings of the full join that bind no variable to a
    skipped value, in the same order, and ``hit`` says whether any full binding it left out is one
    ``accept`` takes; semi-naive (new_bindings) too."""
    rng = random.Random(5)
    objects = ["a", "b", "c", "d"]
    variables = ["?x", "?y", "?z"]
    hits = misses = 0
    for _ in range(500):
        index = FactIndex()
        atoms = [Atom(rng.choice(["p", "q"]), tuple(rng.choice(variables) for _ in range(rng.randint(1, 2))))
                 for _ in range(rng.randint(1, 3))]
        skipped = set(rng.sample(objects, rng.randint(0, 2)))
        def accept(b):
            return b.get("?x") != "a"  # the caller would have dropped these anyway
        start = 0
        for _ in range(rng.randint(1, 3)):
            for _ in range(rng.randint(0, 12)):
                index.add((rng.choice(["p", "q"]),) + tuple(rng.choice(objects) for _ in range(rng.randint(1, 2))))
            full = bindings(atoms, index)
            skip = Skip(skipped, accept)
            assert bindings(atoms, index, None, skip) == [b for b in full if not set(b.values()) & skipped]
            assert skip.hit == any(set(b.values()) & skipped and accept(b) for b in full)
            delta = index.since(start)
            new = list(new_bindings(atoms, index, delta))
            skip = Skip(skipped, accept)
            assert list(new_bindings(atoms, index, delta, skip)) == [b for b in new if not set(b.values()) & skipped]
            assert skip.hit == any(set(b.values()) & skipped and accept(b) for b in new)
            hits += skip.hit
            misses += not skip.hit
            start = len(index)
    assert hits > 50 and misses > 50

"""Matching conjunctions of atoms against a set of ground facts."""
from __future__ import annotations

from typing import Iterator, Sequence

from tamp.pddl.formulas import Atom

GroundFact = tuple[str, ...]


class FactIndex:
    """Ground facts by predicate, with lookups by bound argument positions."""

    def __init__(self) -> None:
        self.by_pred: dict[str, list[GroundFact]] = {}
        self.all: set[GroundFact] = set()
        self.order: list[GroundFact] = []  # insertion order: iteration never depends on hashing

    def add(self, fact: GroundFact) -> bool:
        """Add ``fact``; True if it is new."""
        if fact in self.all:
            return False
        self.all.add(fact)
        self.order.append(fact)
        self.by_pred.setdefault(fact[0], []).append(fact)
        return True

    def __contains__(self, fact: GroundFact) -> bool:
        return fact in self.all

    def __len__(self) -> int:
        return len(self.all)

    def __iter__(self) -> Iterator[GroundFact]:
        return iter(self.order)


def bindings(atoms: Sequence[Atom], index: FactIndex, binding: dict[str, str] | None = None) -> Iterator[dict[str, str]]:
    """Every assignment of the atoms' variables under which all atoms are in ``index``."""
    binding = binding or {}
    if not atoms:
        yield binding
        return
    # the atom with the most bound arguments first
    def bound(a: Atom) -> int:
        return sum(1 for x in a.args if not x.startswith("?") or x in binding)

    k = max(range(len(atoms)), key=lambda i: (bound(atoms[i]), -i))
    atom, rest = atoms[k], list(atoms[:k]) + list(atoms[k + 1:])
    for fact in index.by_pred.get(atom.predicate, ()):
        if len(fact) != len(atom.args) + 1:
            continue
        extended = dict(binding)
        ok = True
        for term, value in zip(atom.args, fact[1:]):
            if term.startswith("?"):
                have = extended.setdefault(term, value)
                if have != value:
                    ok = False
                    break
            elif term != value:
                ok = False
                break
        if ok:
            yield from bindings(rest, index, extended)

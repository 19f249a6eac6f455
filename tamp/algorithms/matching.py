"""Matching conjunctions of atoms against a set of ground facts."""
from __future__ import annotations

from typing import Iterator, Sequence

from tamp.pddl.formulas import Atom

GroundFact = tuple[str, ...]


class FactIndex:
    """Ground facts by predicate, with lookups by bound argument positions."""

    def __init__(self) -> None:
        self.by_pred: dict[str, list[GroundFact]] = {}
        self.by_arg: dict[tuple[str, int, str], list[GroundFact]] = {}
        """The facts of a predicate with a given argument at a position, in insertion order."""
        self.all: set[GroundFact] = set()
        self.order: list[GroundFact] = []  # insertion order: iteration never depends on hashing

    def add(self, fact: GroundFact) -> bool:
        """Add ``fact``; True if it is new."""
        if fact in self.all:
            return False
        self.all.add(fact)
        self.order.append(fact)
        self.by_pred.setdefault(fact[0], []).append(fact)
        by_arg = self.by_arg
        pred = fact[0]
        for i in range(1, len(fact)):
            by_arg.setdefault((pred, i, fact[i]), []).append(fact)
        return True

    def copy(self) -> "FactIndex":
        """An independent index of the same facts, in the same order (faster than adding them again)."""
        other = FactIndex()
        other.by_pred = {k: list(v) for k, v in self.by_pred.items()}
        other.by_arg = {k: list(v) for k, v in self.by_arg.items()}
        other.all = set(self.all)
        other.order = list(self.order)
        return other

    def candidates(self, predicate: str, args: Sequence[str], binding: dict[str, str]) -> list[GroundFact]:
        """The facts of ``predicate`` that can match ``args`` under ``binding``: those agreeing on
        the most selective bound argument (every fact of the predicate if none is bound), in
        insertion order."""
        best = self.by_pred.get(predicate, ())
        for i, term in enumerate(args, 1):
            value = binding.get(term) if term.startswith("?") else term
            if value is None:
                continue
            found = self.by_arg.get((predicate, i, value), ())
            if len(found) < len(best):
                best = found
                if not best:
                    break
        return best  # type: ignore[return-value]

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

    k = max(range(len(atoms)), key=lambda i: (bound(atoms[i]), -i)) if len(atoms) > 1 else 0
    atom, rest = atoms[k], list(atoms[:k]) + list(atoms[k + 1:])
    for fact in index.candidates(atom.predicate, atom.args, binding):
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

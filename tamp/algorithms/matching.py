"""Matching conjunctions of atoms against a set of ground facts."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Iterable, Iterator, Sequence

from tamp.pddl.formulas import Atom

GroundFact = tuple[str, ...]


class FactIndex:
    """Ground facts by predicate, with lookups by bound argument positions.

    The index of a predicate's argument position is built on its first lookup and brought up to
    date on each later one: most facts a closure adds (a motion between two configurations) are
    never looked up by argument, and indexing every position of every fact on insertion cost
    about a fifth of the optimistic closure."""

    def __init__(self) -> None:
        self.by_pred: dict[str, list[GroundFact]] = {}
        self.all: dict[GroundFact, int] = {}  # each fact -> its place in insertion order
        self.order: list[GroundFact] = []  # insertion order: iteration never depends on hashing
        #: (predicate, position) -> argument -> the predicate's facts with it there, in insertion
        #: order; with how many of the predicate's facts (by_pred) it covers so far
        self._by_arg: dict[tuple[str, int], tuple[dict[str, list[GroundFact]], list[int]]] = {}

    def add(self, fact: GroundFact) -> bool:
        """Add ``fact``; True if it is new."""
        if fact in self.all:
            return False
        self.all[fact] = len(self.order)
        self.order.append(fact)
        self.by_pred.setdefault(fact[0], []).append(fact)
        return True

    def copy(self) -> "FactIndex":
        """An independent index of the same facts, in the same order (faster than adding them again)."""
        other = FactIndex()
        other.by_pred = {k: list(v) for k, v in self.by_pred.items()}
        other.all = dict(self.all)
        other.order = list(self.order)
        other._by_arg = {k: ({a: list(fs) for a, fs in table.items()}, [done[0]])
                         for k, (table, done) in self._by_arg.items()}
        return other

    def with_arg(self, predicate: str, position: int) -> dict[str, list[GroundFact]]:
        """The facts of ``predicate`` by their argument at ``position`` (1-based), up to date."""
        key = (predicate, position)
        entry = self._by_arg.get(key)
        if entry is None:
            entry = self._by_arg[key] = ({}, [0])
        table, done = entry
        facts = self.by_pred.get(predicate, ())
        if done[0] < len(facts):
            for fact in facts[done[0]:]:
                if position < len(fact):
                    table.setdefault(fact[position], []).append(fact)
            done[0] = len(facts)
        return table

    def candidates(self, predicate: str, known: list[tuple[int, str]]) -> tuple[Sequence[GroundFact], int]:
        """The facts of ``predicate`` that can agree with the arguments ``known`` (position,
        value): those agreeing on the most selective of them (every fact of the predicate if none
        is known), in insertion order; and that position (-1 if none)."""
        best: Sequence[GroundFact] = self.by_pred.get(predicate, ())
        chosen = -1
        for pos, value in known:
            found = self.with_arg(predicate, pos).get(value, ())
            if len(found) < len(best):
                best, chosen = found, pos
                if not best:
                    break
        return best, chosen

    def since(self, start: int) -> "FactIndex":
        """An index of the facts added after the first ``start``, in the same order."""
        other = FactIndex()
        for fact in self.order[start:]:
            other.add(fact)
        return other

    def __contains__(self, fact: GroundFact) -> bool:
        return fact in self.all

    def __len__(self) -> int:
        return len(self.all)

    def __iter__(self) -> Iterator[GroundFact]:
        return iter(self.order)


@dataclass
class Skip:
    """Values a join passes over (:func:`bindings`, :func:`new_bindings`): a binding that would
    give a variable one of ``values`` is not made. ``hit`` becomes true once one such binding
    would have been a whole one that ``accept`` takes (a cheaper way to learn that something
    was left out than making every binding and dropping it; the caller says which it would have
    kept); until then each value passed over is followed to see."""

    values: set[str]
    accept: Callable[[dict[str, str]], bool]
    hit: bool = False

    def note(self, steps: tuple["_JoinStep", ...], i: int, binding: dict[str, str], index: "FactIndex") -> None:
        """``binding`` was passed over at step ``i`` of a join: is some whole binding behind it?"""
        if self.hit:
            return
        out: list[dict[str, str]] = []
        if i < len(steps):
            _join(steps, i, binding, index, out)
        else:
            out.append(binding)
        self.hit = any(self.accept(b) for b in out)


def bindings(atoms: Sequence[Atom], index: FactIndex, binding: dict[str, str] | None = None,
             skip: Skip | None = None) -> list[dict[str, str]]:
    """Every assignment of the atoms' variables under which all atoms are in ``index``, extending
    ``binding``: the atom with the most bound arguments is matched first (the earliest of equals),
    each over the facts agreeing on its most selective bound argument, in insertion order.

    The order of the atoms depends only on which variables are bound, so it is planned once per
    conjunction and set of bound variables (:func:`_join_plan`); the join is then nested loops."""
    binding = binding or {}
    if not atoms:
        return [binding]
    atoms = tuple(atoms)
    bound = frozenset(x for a in atoms for x in a.args if x in binding)
    out: list[dict[str, str]] = []
    _join(_join_plan(atoms, bound), 0, binding, index, out, skip)
    return out


@dataclass(frozen=True)
class _JoinStep:
    """One atom of a planned join: ``known`` are its arguments bound before it (position, a
    variable?, the variable or the constant), ``binds`` the variables it sets (position, variable),
    ``same`` a variable's repeats within the atom (position, variable)."""

    predicate: str
    size: int  # the length of a matching fact (the predicate and its arguments)
    known: tuple[tuple[int, bool, str], ...]
    binds: tuple[tuple[int, str], ...]
    same: tuple[tuple[int, str], ...]


@lru_cache(maxsize=4096)
def _join_order(atoms: tuple[Atom, ...], bound: frozenset[str]) -> tuple[Atom, ...]:
    """The order :func:`bindings` matches ``atoms`` in, given the variables ``bound`` before:
    the atom with the most known arguments first (the earliest of equals)."""
    known_vars = set(bound)
    rest = list(atoms)
    order = []
    while rest:
        def score(a: Atom) -> int:
            return sum(1 for x in a.args if not x.startswith("?") or x in known_vars)

        k = max(range(len(rest)), key=lambda i: (score(rest[i]), -i)) if len(rest) > 1 else 0
        atom = rest.pop(k)
        order.append(atom)
        known_vars |= {x for x in atom.args if x.startswith("?")}
    return tuple(order)


@lru_cache(maxsize=4096)
def _join_plan(atoms: tuple[Atom, ...], bound: frozenset[str]) -> tuple[_JoinStep, ...]:
    """The steps :func:`bindings` matches ``atoms`` in, given the variables ``bound`` before."""
    known_vars = set(bound)
    steps = []
    for atom in _join_order(atoms, bound):
        known, binds, same, mine = [], [], [], set()
        for pos, term in enumerate(atom.args, 1):
            if not term.startswith("?"):
                known.append((pos, False, term))
            elif term in known_vars:
                known.append((pos, True, term))
            elif term in mine:
                same.append((pos, term))
            else:
                mine.add(term)
                binds.append((pos, term))
        known_vars |= mine
        steps.append(_JoinStep(atom.predicate, len(atom.args) + 1, tuple(known), tuple(binds), tuple(same)))
    return tuple(steps)


def _join(steps: tuple[_JoinStep, ...], i: int, binding: dict[str, str], index: FactIndex,
          out: list[dict[str, str]], skip: Skip | None = None) -> None:
    step = steps[i]
    pred = step.predicate
    known = [(pos, binding[x] if is_var else x) for pos, is_var, x in step.known]
    best, chosen = index.candidates(pred, known)
    checks = [(pos, value) for pos, value in known if pos != chosen]  # the chosen one agrees already
    size, binds, same = step.size, step.binds, step.same
    last = i + 1 == len(steps)
    for fact in best:
        if len(fact) != size:
            continue
        ok = True
        for pos, value in checks:
            if fact[pos] != value:
                ok = False
                break
        if not ok:
            continue
        extended = dict(binding)
        for pos, x in binds:
            extended[x] = fact[pos]
        for pos, x in same:
            if fact[pos] != extended[x]:
                ok = False
                break
        if not ok:
            continue
        if skip is not None:
            values = skip.values
            for pos, _ in binds:
                if fact[pos] in values:
                    ok = False
                    break
            if not ok:
                skip.note(steps, i + 1, extended, index)
                continue
        if last:
            out.append(extended)
        else:
            _join(steps, i + 1, extended, index, out, skip)


def new_bindings(atoms: Sequence[Atom], index: FactIndex, delta: FactIndex | None,
                 skip: Skip | None = None) -> Iterator[dict[str, str]]:
    """Bindings of ``atoms`` in ``index``; given ``delta`` (facts of ``index`` added since an
    earlier pass), only those using one of its facts (semi-naive evaluation: the others were seen
    in the earlier pass), each once: by the first of its atoms that matches a fact of ``delta``.
    With ``skip``, none that binds a variable to one of its values (see :class:`Skip`)."""
    if delta is None or not atoms:
        yield from (bindings(atoms, index, None, skip) if delta is None else ())
        return
    for i, atom in enumerate(atoms):
        if atom.predicate not in delta.by_pred:
            continue
        earlier = [a for a in atoms[:i] if a.predicate in delta.by_pred]
        rest = list(atoms[:i]) + list(atoms[i + 1:])

        def first(full: dict[str, str]) -> bool:  # found by this atom, not by an earlier one
            return not any((a.predicate,) + tuple([full.get(x, x) for x in a.args]) in delta.all for a in earlier)

        for b in bindings([atom], delta):
            if skip is not None and any(v in skip.values for v in b.values()):
                if not skip.hit:
                    skip.hit = any(first(full) and skip.accept(full) for full in bindings(rest, index, b))
                continue
            for full in bindings(rest, index, b, skip):
                if first(full):
                    yield full


def in_join_order(atoms: Sequence[Atom], index: FactIndex, found: Iterable[dict[str, str]]) -> list[dict[str, str]]:
    """``found`` (bindings of ``atoms`` in ``index``) in the order :func:`bindings` gives them.

    That order is lexicographic in the insertion places of the facts matched, atom by atom in
    :func:`_join_order`: at each atom the join goes over that predicate's facts (or those
    agreeing on a bound argument) in insertion order."""
    order = _join_order(tuple(atoms), frozenset())
    place = index.all

    def key(b: dict[str, str]) -> tuple[int, ...]:
        return tuple([place[(a.predicate,) + tuple([b.get(x, x) for x in a.args])] for a in order])

    return sorted(found, key=key)

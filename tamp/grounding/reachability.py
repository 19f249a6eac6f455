"""Relaxed reachability: which atoms, actions, effects and axiom rules can ever matter.

A semi-naive Datalog evaluation. Each rule is a conjunction of positive body
literals (joined over the atoms reached so far) and constraints checked once
all variables are bound (equality, inequality, negated static literals).
Negated fluent literals are ignored (the delete relaxation). Every firing of a
rule is recorded with its variable binding.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Hashable, Iterable

from tamp.grounding.normalize import NormLiteral

Binding = tuple[str, ...]


@dataclass(frozen=True)
class Rule:
    """``key`` identifies what fires; ``heads`` are the atoms made true on firing."""

    key: Hashable
    variables: tuple[str, ...]
    body: tuple[NormLiteral, ...]
    constraints: tuple[NormLiteral, ...]
    heads: tuple[NormLiteral, ...]


class Reachability:
    """Runs the rules to a fixpoint from ``init``; ``fired[key]`` holds the bindings found."""

    def __init__(self, rules: Iterable[Rule], init: Iterable[tuple[str, ...]],
                 static_true: Callable[[tuple[str, ...]], bool]) -> None:
        self.rules = list(rules)
        self.static_true = static_true
        self.atoms: dict[str, set[tuple[str, ...]]] = {}
        self.indices: dict[str, dict[tuple[int, ...], dict[tuple[str, ...], list[tuple[str, ...]]]]] = {}
        self.fired: dict[Hashable, set[Binding]] = {r.key: set() for r in self.rules}
        self.triggers: dict[str, list[tuple[Rule, int]]] = {}
        for rule in self.rules:
            for i, lit in enumerate(rule.body):
                self.triggers.setdefault(lit.predicate, []).append((rule, i))
        self.queue: list[tuple[str, ...]] = []
        for atom in init:
            self.add(atom)

    def add(self, atom: tuple[str, ...]) -> None:
        pred, args = atom[0], atom[1:]
        known = self.atoms.setdefault(pred, set())
        if args in known:
            return
        known.add(args)
        for positions, index in self.indices.get(pred, {}).items():
            index.setdefault(tuple(args[p] for p in positions), []).append(args)
        self.queue.append(atom)

    def lookup(self, pred: str, positions: tuple[int, ...], values: tuple[str, ...]) -> list[tuple[str, ...]]:
        by_pos = self.indices.setdefault(pred, {})
        index = by_pos.get(positions)
        if index is None:
            index = {}
            for args in self.atoms.get(pred, ()):
                index.setdefault(tuple(args[p] for p in positions), []).append(args)
            by_pos[positions] = index
        return index.get(values, [])

    def run(self) -> None:
        for rule in self.rules:
            if not rule.body:
                self.join(rule, [], {})
        while self.queue:
            atom = self.queue.pop()
            pred, args = atom[0], atom[1:]
            for rule, i in self.triggers.get(pred, ()):
                binding = unify(rule.body[i], args, {})
                if binding is not None:
                    rest = [l for j, l in enumerate(rule.body) if j != i]
                    self.join(rule, rest, binding)

    def join(self, rule: Rule, rest: list[NormLiteral], binding: dict[str, str]) -> None:
        if not rest:
            self.fire(rule, binding)
            return
        # the literal with the most bound arguments, then the smallest relation
        best, best_key = 0, None
        for j, lit in enumerate(rest):
            bound = sum(1 for a in lit.args if not a.startswith("?") or a in binding)
            key = (-(bound == len(lit.args)), -bound, len(self.atoms.get(lit.predicate, ())))
            if best_key is None or key < best_key:
                best, best_key = j, key
        lit = rest[best]
        others = rest[:best] + rest[best + 1:]
        positions = tuple(k for k, a in enumerate(lit.args) if not a.startswith("?") or a in binding)
        values = tuple(binding.get(lit.args[k], lit.args[k]) for k in positions)
        if len(positions) == len(lit.args):
            if values in self.atoms.get(lit.predicate, ()):
                self.join(rule, others, binding)
            return
        for args in self.lookup(lit.predicate, positions, values) if positions else list(self.atoms.get(lit.predicate, ())):
            extended = unify(lit, args, binding)
            if extended is not None:
                self.join(rule, others, extended)

    def fire(self, rule: Rule, binding: dict[str, str]) -> None:
        for c in rule.constraints:
            args = tuple(binding.get(a, a) for a in c.args)
            if c.predicate == "=":
                holds = args[0] == args[1]
            else:
                holds = self.static_true((c.predicate,) + args)
            if holds == c.negated:
                return
        values = tuple(binding[v] for v in rule.variables)
        fired = self.fired[rule.key]
        if values in fired:
            return
        fired.add(values)
        for head in rule.heads:
            self.add((head.predicate,) + tuple(binding.get(a, a) for a in head.args))


def unify(lit: NormLiteral, args: tuple[str, ...], binding: dict[str, str]) -> dict[str, str] | None:
    """``binding`` extended so that ``lit`` matches ``args``, or None."""
    if len(lit.args) != len(args):
        return None
    out = binding
    copied = False
    for term, value in zip(lit.args, args):
        if term.startswith("?"):
            have = out.get(term)
            if have is None:
                if not copied:
                    out = dict(out)
                    copied = True
                out[term] = value
            elif have != value:
                return None
        elif term != value:
            return None
    return out

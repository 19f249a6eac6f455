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


@dataclass(frozen=True)
class _Step:
    """One literal of a compiled join: look up ``pred`` by the arguments known before it."""

    pred: str
    bound: tuple[int, ...]  # argument positions known before this step
    key: tuple[tuple[bool, str | int], ...]  # per bound position: (a slot?, the slot or the constant)
    binds: tuple[tuple[int, int], ...]  # (argument position, slot) this step sets
    same: tuple[tuple[int, int], ...]  # (argument position, slot) of a variable repeated in the literal
    full: bool  # every argument known: a membership test


@dataclass(frozen=True)
class _Plan:
    """A rule's join once one body literal (``trigger``, or none) matched a new atom."""

    key: Hashable  # the rule's
    trigger: _Step | None
    steps: tuple[_Step, ...]
    slots: int
    variables: tuple[int, ...]  # the slots of the rule's variables, in order
    constraints: tuple[tuple[str, tuple[tuple[bool, str | int], ...], bool], ...]
    heads: tuple[tuple[str, tuple[tuple[bool, str | int], ...]], ...]


def _terms(args: tuple[str, ...], slot: dict[str, int], known: set[str]) -> tuple[tuple[bool, str | int], ...]:
    """Arguments as slots, or as themselves: constants, and variables no body literal binds."""
    return tuple((True, slot[a]) if a in known else (False, a) for a in args)


def _step(lit: NormLiteral, slot: dict[str, int], known: set[str]) -> _Step:
    bound = tuple(k for k, a in enumerate(lit.args) if not a.startswith("?") or a in known)
    binds, same, seen = [], [], set()
    for k, a in enumerate(lit.args):
        if a.startswith("?") and a not in known:
            (same if a in seen else binds).append((k, slot[a]))
            seen.add(a)
    key = _terms(tuple(lit.args[k] for k in bound), slot, known)
    return _Step(lit.predicate, bound, key, tuple(binds), tuple(same), len(bound) == len(lit.args))


class Reachability:
    """Runs the rules to a fixpoint from ``init``; ``fired[key]`` holds the bindings found.

    Each rule's join is compiled once per body literal that can trigger it (the order of the
    other literals: the most bound first, then the smallest relation; planned again when the
    atoms have doubled since), over a list of variable slots instead of dicts."""

    def __init__(self, rules: Iterable[Rule], init: Iterable[tuple[str, ...]],
                 static_true: Callable[[tuple[str, ...]], bool]) -> None:
        self.rules = list(rules)
        self.static_true = static_true
        self.atoms: dict[str, set[tuple[str, ...]]] = {}
        self.indices: dict[str, dict[tuple[int, ...], dict[tuple[str, ...], list[tuple[str, ...]]]]] = {}
        self.fired: dict[Hashable, set[Binding]] = {r.key: set() for r in self.rules}
        self.triggers: dict[str, list[tuple[int, int]]] = {}
        for ri, rule in enumerate(self.rules):
            for i, lit in enumerate(rule.body):
                self.triggers.setdefault(lit.predicate, []).append((ri, i))
        self.plans: dict[tuple[int, int], tuple[_Plan, int]] = {}
        self.total = 0  # atoms added so far
        self.queue: list[tuple[str, ...]] = []
        for atom in init:
            self.add(atom)

    def add(self, atom: tuple[str, ...]) -> None:
        pred, args = atom[0], atom[1:]
        known = self.atoms.setdefault(pred, set())
        if args in known:
            return
        known.add(args)
        self.total += 1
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
        for ri, rule in enumerate(self.rules):
            if not rule.body:
                plan = self._plan(ri, -1)
                self._walk(plan, 0, [None] * plan.slots)
        while self.queue:
            atom = self.queue.pop()
            args = atom[1:]
            for ri, i in self.triggers.get(atom[0], ()):
                if len(args) != len(self.rules[ri].body[i].args):
                    continue
                plan = self._plan(ri, i)
                trigger = plan.trigger
                assert trigger is not None
                vals: list = [None] * plan.slots
                if any(args[k] != term for k, (is_slot, term) in zip(trigger.bound, trigger.key)):
                    continue  # a constant argument differs
                for k, slot in trigger.binds:
                    vals[slot] = args[k]
                if all(args[k] == vals[slot] for k, slot in trigger.same):
                    self._walk(plan, 0, vals)

    def _plan(self, ri: int, i: int) -> _Plan:
        """The compiled join of rule ``ri`` triggered by its body literal ``i`` (-1: none)."""
        found = self.plans.get((ri, i))
        if found is not None and self.total <= 2 * found[1] + 16:
            return found[0]
        rule = self.rules[ri]
        slot: dict[str, int] = {}
        for v in rule.variables:
            slot.setdefault(v, len(slot))
        for lit in rule.body + rule.constraints + rule.heads:
            for a in lit.args:
                if a.startswith("?"):
                    slot.setdefault(a, len(slot))
        known: set[str] = set()
        trigger = None
        rest = list(rule.body)
        if i >= 0:
            trigger = _step(rule.body[i], slot, known)
            known.update(a for a in rule.body[i].args if a.startswith("?"))
            rest.pop(i)
        steps = []

        def order(lit: NormLiteral) -> tuple[int, int, int]:  # the most bound, then the smallest relation
            bound = sum(1 for a in lit.args if not a.startswith("?") or a in known)
            return (-(bound == len(lit.args)), -bound, len(self.atoms.get(lit.predicate, ())))

        equalities = [c for c in rule.constraints if c.predicate == "=" and not c.negated]

        def assign() -> None:  # (= ?v t) with t known binds ?v: no literal has to enumerate it
            for eq in list(equalities):
                unknown = [a for a in eq.args if a.startswith("?") and a not in known]
                if len(unknown) == 1 and eq.args[0] != eq.args[1]:
                    steps.append(_step(eq, slot, known))
                    known.add(unknown[0])
                    equalities.remove(eq)

        assign()
        while rest:
            best = min(range(len(rest)), key=lambda j: order(rest[j]))  # the first of equals, as before
            lit = rest.pop(best)
            steps.append(_step(lit, slot, known))
            known.update(a for a in lit.args if a.startswith("?"))
            assign()
        plan = _Plan(rule.key, trigger, tuple(steps), len(slot), tuple(slot[v] for v in rule.variables),
                     tuple((c.predicate, _terms(c.args, slot, known), c.negated) for c in rule.constraints),
                     tuple((h.predicate, _terms(h.args, slot, known)) for h in rule.heads))
        self.plans[(ri, i)] = (plan, self.total)
        return plan

    def _walk(self, plan: _Plan, k: int, vals: list) -> None:
        if k == len(plan.steps):
            self._fire(plan, vals)
            return
        st = plan.steps[k]
        key = tuple(vals[x] if is_slot else x for is_slot, x in st.key)
        if st.pred == "=":  # an equality that binds its other side (see _plan)
            for _, s in st.binds:
                vals[s] = key[0]
            self._walk(plan, k + 1, vals)
            return
        if st.full:
            if key in self.atoms.get(st.pred, ()):
                self._walk(plan, k + 1, vals)
            return
        rows = self.lookup(st.pred, st.bound, key) if st.bound else list(self.atoms.get(st.pred, ()))
        binds, same = st.binds, st.same
        for args in rows:
            for pos, slot in binds:
                vals[slot] = args[pos]
            if not same or all(args[pos] == vals[slot] for pos, slot in same):
                self._walk(plan, k + 1, vals)

    def _fire(self, plan: _Plan, vals: list) -> None:
        for pred, terms, negated in plan.constraints:
            args = tuple(vals[x] if is_slot else x for is_slot, x in terms)
            holds = args[0] == args[1] if pred == "=" else self.static_true((pred,) + args)
            if holds == negated:
                return
        values = tuple(vals[s] for s in plan.variables)
        fired = self.fired[plan.key]
        if values in fired:
            return
        fired.add(values)
        for pred, terms in plan.heads:
            self.add((pred,) + tuple(vals[x] if is_slot else x for is_slot, x in terms))

"""The grounded planning task: facts are integers, states are bit masks.

A state is a Python ``int`` whose bit ``i`` says fact ``i`` holds. Applying an
operator is two mask operations; derived facts are recomputed from the axioms
after every step.
"""
from __future__ import annotations

from dataclasses import dataclass, field


def mask_of(facts) -> int:  # type: ignore[no-untyped-def]
    """The bit mask with the bits of ``facts`` set."""
    m = 0
    for f in facts:
        m |= 1 << f
    return m


def mask_facts(mask: int) -> list[int]:
    """The fact ids set in ``mask``, ascending."""
    out = []
    i = 0
    while mask:
        low = mask & -mask
        i = low.bit_length() - 1
        out.append(i)
        mask ^= low
    return out


def set_masks(item: "CondEffect | Operator") -> None:
    """Fill the bit masks of a frozen condition/effect record from its fact-id tuples."""
    for mask, ids in (("pre_mask", item.pre), ("neg_mask", item.neg), ("add_mask", item.add),
                      ("del_mask", item.delete)):
        object.__setattr__(item, mask, mask_of(ids))


@dataclass(frozen=True)
class CondEffect:
    """Effect ``add``/``delete`` applied when ``pre`` holds and ``neg`` does not (in the old state)."""

    pre: tuple[int, ...]
    neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    pre_mask: int = field(init=False, repr=False, compare=False)
    neg_mask: int = field(init=False, repr=False, compare=False)
    add_mask: int = field(init=False, repr=False, compare=False)
    del_mask: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_masks(self)


@dataclass(frozen=True)
class Operator:
    """A ground action: ``name`` and ``args`` as in the plan, preconditions and effects as fact ids."""

    name: str
    args: tuple[str, ...]
    pre: tuple[int, ...]
    neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    cond: tuple[CondEffect, ...] = ()
    cost: float = 1.0
    pre_mask: int = field(init=False, repr=False, compare=False)
    neg_mask: int = field(init=False, repr=False, compare=False)
    add_mask: int = field(init=False, repr=False, compare=False)
    del_mask: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_masks(self)

    def applicable(self, state: int) -> bool:
        return state & self.pre_mask == self.pre_mask and not state & self.neg_mask

    def apply_basic(self, state: int) -> int:
        """The successor's basic facts (derived facts still to be recomputed). Add wins over delete."""
        add, delete = self.add_mask, self.del_mask
        for c in self.cond:
            if state & c.pre_mask == c.pre_mask and not state & c.neg_mask:
                add |= c.add_mask
                delete |= c.del_mask
        return (state & ~delete) | add

    def __str__(self) -> str:
        return "(" + " ".join((self.name,) + self.args) + ")"


@dataclass(frozen=True)
class AxiomRule:
    """``head`` holds when every fact of ``pre`` holds and none of ``neg``."""

    head: int
    pre: tuple[int, ...]
    neg: tuple[int, ...]


@dataclass(frozen=True)
class GroundTask:
    """A grounded task. ``strata`` lists the axiom rules by stratum, lowest first."""

    facts: tuple[str, ...]
    init: int
    goal_pos: tuple[int, ...]
    goal_neg: tuple[int, ...]
    operators: tuple[Operator, ...]
    strata: tuple[tuple[AxiomRule, ...], ...] = ()
    goal_pos_mask: int = field(init=False, repr=False, compare=False)
    goal_neg_mask: int = field(init=False, repr=False, compare=False)
    derived_mask: int = field(init=False, repr=False, compare=False)
    _triggers: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "goal_pos_mask", mask_of(self.goal_pos))
        object.__setattr__(self, "goal_neg_mask", mask_of(self.goal_neg))
        derived = {r.head for stratum in self.strata for r in stratum}
        object.__setattr__(self, "derived_mask", mask_of(derived))
        triggers = []
        for stratum in self.strata:
            heads = {r.head for r in stratum}
            by_fact: dict[int, list[tuple[int, int, int]]] = {}
            rules = []
            for r in stratum:
                entry = (mask_of(r.pre), mask_of(r.neg), 1 << r.head)
                rules.append(entry)
                for f in r.pre:
                    if f in heads:
                        by_fact.setdefault(f, []).append(entry)
            update = None
            if not by_fact:  # no head reads another of its stratum: each head can be updated alone
                by_head: dict[int, list[tuple[int, int]]] = {}
                readers: dict[int, set[int]] = {}
                for r in stratum:
                    by_head.setdefault(r.head, []).append((mask_of(r.pre), mask_of(r.neg)))
                    for f in r.pre + r.neg:
                        readers.setdefault(f, set()).add(r.head)
                update = ({f: tuple(sorted(h)) for f, h in readers.items()},
                          {h: tuple(bodies) for h, bodies in by_head.items()})
            triggers.append((tuple(rules), by_fact, mask_of(heads), update))
        object.__setattr__(self, "_triggers", tuple(triggers))

    @property
    def has_axioms(self) -> bool:
        return bool(self.strata)

    @property
    def unit_cost(self) -> bool:
        return all(o.cost == 1 for o in self.operators)

    def is_goal(self, state: int) -> bool:
        return state & self.goal_pos_mask == self.goal_pos_mask and not state & self.goal_neg_mask

    def derive(self, state: int) -> int:
        """``state`` with its derived facts recomputed from its basic facts, stratum by stratum."""
        if not self.strata:
            return state
        state &= ~self.derived_mask
        for rules, by_fact, _, _ in self._triggers:
            state = _derive_stratum(state, rules, by_fact)
        return state

    def successor(self, state: int, op: Operator) -> int:
        """The state ``op`` leads to from ``state`` (whose derived facts are up to date).

        Derived facts are updated from what changed: in a stratum where no head reads another
        head of its own, only the heads whose rules read a changed fact are evaluated again (a
        pick changes a few facts; PDDLStream's continuous_tamp with six blocks has hundreds of
        collision rules); a stratum with such chains is derived again whole."""
        new = op.apply_basic(state)
        if not self.strata:
            return new
        changed = new ^ state
        for rules, by_fact, heads, update in self._triggers:
            if not changed:
                return new
            if update is None:
                old = new & heads
                new = _derive_stratum(new & ~heads, rules, by_fact)
                changed |= old ^ (new & heads)
                continue
            readers, by_head = update
            affected: set[int] = set()
            c = changed
            while c:
                low = c & -c
                c ^= low
                hs = readers.get(low.bit_length() - 1)
                if hs:
                    affected.update(hs)
            for h in affected:
                bit = 1 << h
                holds = False
                for pre, neg in by_head[h]:
                    if new & pre == pre and not new & neg:
                        holds = True
                        break
                if holds != bool(new & bit):
                    new ^= bit
                    changed |= bit
        return new

    def initial_state(self) -> int:
        return self.derive(self.init)

    def fact_names(self, state: int) -> list[str]:
        return [self.facts[i] for i in mask_facts(state)]


def _derive_stratum(state: int, rules: tuple[tuple[int, int, int], ...], by_fact: dict) -> int:
    """``state`` (with this stratum's heads all false) with the heads its rules derive."""
    new = []
    for pre, neg, head in rules:
        if state & pre == pre and not state & neg and not state & head:
            state |= head
            new.append(head)
    while new and by_fact:
        head = new.pop()
        for pre, neg, h2 in by_fact.get(head.bit_length() - 1, ()):
            if not state & h2 and state & pre == pre and not state & neg:
                state |= h2
                new.append(h2)
    return state


def replay_plan(task: GroundTask, plan: tuple[int, ...]) -> str | None:
    """Replay ``plan`` on ``task``: None if every step applies and the goal holds, else why not."""
    state = task.initial_state()
    for step, i in enumerate(plan):
        op = task.operators[i]
        if not op.applicable(state):
            return f"step {step + 1} {op} is not applicable"
        state = task.successor(state, op)
    if not task.is_goal(state):
        return "the goal does not hold at the end of the plan"
    return None

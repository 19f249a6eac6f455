"""In which polarity each predicate is used by the actions' conditions and the goal.

A test certifies facts that preconditions may use positively (``(CFree ...)``)
or under a negation (``(not (Collides ...))``), directly or through derived
predicates. Optimistic planning assumes the helpful answer: true for positive
uses, false for negative ones.
"""
from __future__ import annotations

from typing import Any

from tamp.pddl.formulas import (
    And, AndEffect, Atom, Exists, ForAll, ForAllEffect, Formula, Imply, Not, Or, Truth, When,
)
from tamp.pddl.model import Domain


def _walk(f: Formula, sign: bool, out: dict[str, set[bool]]) -> None:
    if isinstance(f, Atom):
        out.setdefault(f.predicate, set()).add(sign)
    elif isinstance(f, Truth):
        return
    elif isinstance(f, Not):
        _walk(f.part, not sign, out)
    elif isinstance(f, (And, Or)):
        for p in f.parts:
            _walk(p, sign, out)
    elif isinstance(f, Imply):
        _walk(f.antecedent, not sign, out)
        _walk(f.consequent, sign, out)
    elif isinstance(f, (Exists, ForAll)):
        _walk(f.body, sign, out)


def effect_conditions(e: Any, out: list[Formula]) -> None:
    if isinstance(e, AndEffect):
        for p in e.parts:
            effect_conditions(p, out)
    elif isinstance(e, When):
        out.append(e.condition)
        effect_conditions(e.effect, out)
    elif isinstance(e, ForAllEffect):
        effect_conditions(e.effect, out)


def predicate_polarity(domain: Domain, goal: Formula | None = None) -> dict[str, set[bool]]:
    """Predicate -> the signs (True positive, False negative) of its uses in conditions."""
    out: dict[str, set[bool]] = {}
    for a in domain.actions:
        _walk(a.precondition, True, out)
        conds: list[Formula] = []
        effect_conditions(a.effect, conds)
        for c in conds:
            _walk(c, True, out)
    if goal is not None:
        _walk(goal, True, out)
    changed = True
    while changed:
        changed = False
        for ax in domain.axioms:
            for sign in list(out.get(ax.head, ())):
                before = {k: set(v) for k, v in out.items()}
                _walk(ax.body, sign, out)
                if before != out:
                    changed = True
    return out

"""In which polarity each predicate is used by the actions' conditions and the goal.

A test certifies facts that preconditions may use positively (``(CFree ...)``)
or under a negation (``(not (Collides ...))``), directly or through derived
predicates. Optimistic planning assumes the helpful answer: true for positive
uses, false for negative ones.
"""
from __future__ import annotations

from typing import Any

from tamp.pddl.formulas import Formula, When, signed_atoms, walk
from tamp.pddl.model import Domain


def _walk(f: Formula, sign: bool, out: dict[str, set[bool]]) -> None:
    for atom, positive in signed_atoms(f, sign):
        out.setdefault(atom.predicate, set()).add(positive)


def effect_conditions(e: Any, out: list[Formula]) -> None:
    """Append the conditions of ``e``'s conditional effects to ``out``."""
    out.extend(n.condition for n in walk(e) if isinstance(n, When))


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

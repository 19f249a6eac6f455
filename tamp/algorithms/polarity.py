"""In which polarity each predicate is used by the actions' conditions and the goal.

A test certifies facts that preconditions may use positively (``(CFree ...)``)
or under a negation (``(not (Collides ...))``), directly or through derived
predicates. Optimistic planning assumes the helpful answer: true for positive
uses, false for negative ones.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tamp.pddl.formulas import Atom, Formula, When, signed_atoms, walk
from tamp.pddl.model import Domain
from tamp.pddl.stream_parser import StreamDecl, effect_predicates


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


@dataclass(frozen=True)
class NegatedNeed:
    """A derived predicate used under a negation (``outer``: ``Unsafe``) whose body holds another
    derived predicate (``inner``: ``AtWorldPose``) that needs ``predicate`` (``TForm``), which
    the ``streams`` certify with new values (``compose-poses``); ``atom`` is where."""

    outer: str
    inner: str
    predicate: str
    streams: tuple[str, ...]
    atom: Atom


def negated_derived_needs(domain: Domain, streams: list, polarity: dict[str, set[bool]]) -> list[NegatedNeed]:
    """Where a negated condition's truth rests on facts that streams with outputs make
    (:class:`NegatedNeed`). The optimistic algorithms call a stream only when a plan needs its
    facts, and only a negated condition reads these: without a call the inner predicate would
    be false, the outer one too where it holds, and a plan could rely on it (PDDLStream's retired
    pr2_rel domain: an untouched mug's world pose was never composed, and 7 of 20 plans set a
    tray over it), so the algorithms call such streams on every real input
    (:class:`tamp.algorithms.incremental.SingleCalls`). A sampler's facts directly in the
    negated predicate (``(Pose ?b2 ?p2)`` beside ``(AtPose ?b2 ?p2)``), or beside a fluent over
    the same values in the inner one (``(RelPose ?o ?p ?f)`` by ``(AtRelPose ?o ?p ?f)``), are
    no such need: the fluent is only reached through them. ``polarity`` is
    :func:`predicate_polarity`'s."""
    fluents = effect_predicates(domain)
    makers: dict[str, list[str]] = {}
    for d in streams:
        if isinstance(d, StreamDecl) and d.outputs and not d.rule:
            for atom in d.certified:
                if d.name not in makers.setdefault(atom.predicate, []):
                    makers[atom.predicate].append(d.name)
    bodies: dict[str, list[Formula]] = {}
    for ax in domain.axioms:
        bodies.setdefault(ax.head, []).append(ax.body)
    out, seen = [], set()
    for outer in sorted(h for h in bodies if False in polarity.get(h, ())):
        for body in bodies[outer]:
            for inner_atom, s in signed_atoms(body):
                inner = inner_atom.predicate
                if not s or inner not in bodies or inner == outer:
                    continue
                for inner_body in bodies[inner]:
                    atoms = list(signed_atoms(inner_body))
                    for atom, s2 in atoms:
                        key = (outer, inner, atom.predicate)
                        if not s2 or atom.predicate not in makers or key in seen:
                            continue
                        if any(s3 and a.predicate in fluents and set(atom.args) <= set(a.args) for a, s3 in atoms):
                            continue
                        seen.add(key)
                        out.append(NegatedNeed(outer, inner, atom.predicate, tuple(makers[atom.predicate]), atom))
    return out

"""Lifted conditions and effects of PDDL, as frozen dataclasses.

Terms are strings: variables start with ``?``; everything else is a constant
or object name (lower case). Source locations are kept for error messages but
take no part in equality or hashing.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from tamp.errors import SourceLocation


#: prefix of the predicates that hold a test's false answers (see tamp/algorithms/negated.py);
#: no PDDL file can spell a name that starts with it
NEGATED_TEST_PREFIX = "~"


@dataclass(frozen=True)
class TypedVar:
    """A parameter ``?x - type``; ``types`` has several names for ``(either ...)``."""

    name: str
    types: tuple[str, ...] = ("object",)


@dataclass(frozen=True)
class Atom:
    """An atomic formula ``(pred t1 ... tn)``; ``=`` is equality."""

    predicate: str
    args: tuple[str, ...]
    loc: SourceLocation | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate,) + self.args) + ")"


@dataclass(frozen=True)
class Truth:
    """The empty conjunction."""


@dataclass(frozen=True)
class Not:
    part: "Formula"


@dataclass(frozen=True)
class And:
    parts: tuple["Formula", ...]


@dataclass(frozen=True)
class Or:
    parts: tuple["Formula", ...]


@dataclass(frozen=True)
class Imply:
    antecedent: "Formula"
    consequent: "Formula"


@dataclass(frozen=True)
class Exists:
    params: tuple[TypedVar, ...]
    body: "Formula"


@dataclass(frozen=True)
class ForAll:
    params: tuple[TypedVar, ...]
    body: "Formula"


Formula = Union[Atom, Truth, Not, And, Or, Imply, Exists, ForAll]


@dataclass(frozen=True)
class Literal:
    """An add (``negated=False``) or delete effect of one atom."""

    atom: Atom
    negated: bool = False


@dataclass(frozen=True)
class Increase:
    """``(increase (total-cost) X)``: X is a number or a function term."""

    amount: float | Atom


@dataclass(frozen=True)
class AndEffect:
    parts: tuple["Effect", ...]


@dataclass(frozen=True)
class When:
    condition: Formula
    effect: "Effect"


@dataclass(frozen=True)
class ForAllEffect:
    params: tuple[TypedVar, ...]
    effect: "Effect"


Effect = Union[Literal, Increase, AndEffect, When, ForAllEffect]


def free_variables(formula: Formula) -> frozenset[str]:
    """The variables of ``formula`` not bound by a quantifier inside it."""
    if isinstance(formula, Atom):
        return frozenset(a for a in formula.args if a.startswith("?"))
    if isinstance(formula, Truth):
        return frozenset()
    if isinstance(formula, Not):
        return free_variables(formula.part)
    if isinstance(formula, (And, Or)):
        return frozenset().union(*(free_variables(p) for p in formula.parts))
    if isinstance(formula, Imply):
        return free_variables(formula.antecedent) | free_variables(formula.consequent)
    if isinstance(formula, (Exists, ForAll)):
        return free_variables(formula.body) - {p.name for p in formula.params}
    raise TypeError(formula)


def atoms_of(formula: Formula) -> list[Atom]:
    """All atoms in ``formula``, in order."""
    if isinstance(formula, Atom):
        return [formula]
    if isinstance(formula, Truth):
        return []
    if isinstance(formula, Not):
        return atoms_of(formula.part)
    if isinstance(formula, (And, Or)):
        return [a for p in formula.parts for a in atoms_of(p)]
    if isinstance(formula, Imply):
        return atoms_of(formula.antecedent) + atoms_of(formula.consequent)
    if isinstance(formula, (Exists, ForAll)):
        return atoms_of(formula.body)
    raise TypeError(formula)


def signed_atoms(formula: Formula, positive: bool = True, universal_negates: bool = False):
    """Every atom of ``formula`` with its polarity (True where it occurs positively): under
    ``not`` and in an ``imply``'s antecedent the polarity flips; with ``universal_negates`` an
    atom inside a ``forall`` counts as negative too (``forall`` is a negated existential of a
    negation, which is what stratification must see)."""
    if isinstance(formula, Atom):
        yield formula, positive
    elif isinstance(formula, Not):
        yield from signed_atoms(formula.part, not positive, universal_negates)
    elif isinstance(formula, (And, Or)):
        for part in formula.parts:
            yield from signed_atoms(part, positive, universal_negates)
    elif isinstance(formula, Imply):
        yield from signed_atoms(formula.antecedent, not positive, universal_negates)
        yield from signed_atoms(formula.consequent, positive, universal_negates)
    elif isinstance(formula, ForAll) and universal_negates:
        for atom, _ in signed_atoms(formula.body, positive, universal_negates):
            yield atom, False
    elif isinstance(formula, (Exists, ForAll)):
        yield from signed_atoms(formula.body, positive, universal_negates)

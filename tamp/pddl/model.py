"""The PDDL domain and problem model produced by the parsers."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from tamp.errors import Diagnostic
from tamp.pddl.formulas import Atom, Effect, Formula, TypedVar


@dataclass(frozen=True)
class Predicate:
    name: str
    params: tuple[TypedVar, ...]

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True)
class Function:
    """A numeric function; only ``total-cost`` and static cost functions are supported."""

    name: str
    params: tuple[TypedVar, ...]


@dataclass(frozen=True)
class Action:
    name: str
    params: tuple[TypedVar, ...]
    precondition: Formula
    effect: Effect


@dataclass(frozen=True)
class Axiom:
    """A derived predicate rule: ``head`` holds when ``body`` does."""

    head: str
    params: tuple[TypedVar, ...]
    body: Formula


@dataclass(frozen=True)
class TypeHierarchy:
    """Types and their parents; ``object`` is the root."""

    parents: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    def ancestors(self, name: str) -> frozenset[str]:
        """``name`` and every type it is a subtype of."""
        seen = {name}
        todo = [name]
        while todo:
            for parent in self.parents.get(todo.pop(), ()):
                if parent not in seen:
                    seen.add(parent)
                    todo.append(parent)
        seen.add("object")
        return frozenset(seen)

    def __contains__(self, name: str) -> bool:
        return name == "object" or name in self.parents


@dataclass(frozen=True)
class Domain:
    name: str
    requirements: frozenset[str]
    types: TypeHierarchy
    constants: Mapping[str, str]
    predicates: Mapping[str, Predicate]
    functions: Mapping[str, Function]
    actions: tuple[Action, ...]
    axioms: tuple[Axiom, ...]
    filename: str = "<domain>"
    warnings: tuple[Diagnostic, ...] = field(default=(), compare=False)
    """What was accepted leniently, as PDDLStream accepts it (each with its location)."""

    @property
    def derived(self) -> frozenset[str]:
        return frozenset(a.head for a in self.axioms)


@dataclass(frozen=True)
class Problem:
    name: str
    domain_name: str
    objects: Mapping[str, str]
    init: frozenset[Atom]
    function_values: Mapping[tuple[str, ...], float]
    goal: Formula
    metric: bool  # True when the problem minimizes total-cost
    filename: str = "<problem>"

"""Lifted conditions and effects of PDDL, as frozen dataclasses.

Terms are strings: variables start with ``?``; everything else is a constant
or object name (lower case). Source locations are kept for error messages but
take no part in equality or hashing.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar, Iterator, Union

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

    kind: ClassVar[str] = "atom"

    predicate: str
    args: tuple[str, ...]
    loc: SourceLocation | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate,) + self.args) + ")"

    def children(self) -> tuple["Node", ...]:
        return ()

    def with_children(self, children: tuple["Node", ...]) -> "Atom":
        return self


@dataclass(frozen=True)
class Truth:
    """The empty conjunction."""

    kind: ClassVar[str] = "truth"

    def children(self) -> tuple["Node", ...]:
        return ()

    def with_children(self, children: tuple["Node", ...]) -> "Truth":
        return self


@dataclass(frozen=True)
class Not:
    kind: ClassVar[str] = "not"

    part: "Formula"

    def children(self) -> tuple["Node", ...]:
        return (self.part,)

    def with_children(self, children: tuple["Node", ...]) -> "Not":
        return Not(children[0])


@dataclass(frozen=True)
class And:
    kind: ClassVar[str] = "and"

    parts: tuple["Formula", ...]

    def children(self) -> tuple["Node", ...]:
        return self.parts

    def with_children(self, children: tuple["Node", ...]) -> "And":
        return And(children)


@dataclass(frozen=True)
class Or:
    kind: ClassVar[str] = "or"

    parts: tuple["Formula", ...]

    def children(self) -> tuple["Node", ...]:
        return self.parts

    def with_children(self, children: tuple["Node", ...]) -> "Or":
        return Or(children)


@dataclass(frozen=True)
class Imply:
    kind: ClassVar[str] = "imply"

    antecedent: "Formula"
    consequent: "Formula"

    def children(self) -> tuple["Node", ...]:
        return (self.antecedent, self.consequent)

    def with_children(self, children: tuple["Node", ...]) -> "Imply":
        return Imply(children[0], children[1])


@dataclass(frozen=True)
class Exists:
    kind: ClassVar[str] = "exists"

    params: tuple[TypedVar, ...]
    body: "Formula"

    def children(self) -> tuple["Node", ...]:
        return (self.body,)

    def with_children(self, children: tuple["Node", ...]) -> "Exists":
        return Exists(self.params, children[0])


@dataclass(frozen=True)
class ForAll:
    kind: ClassVar[str] = "forall"

    params: tuple[TypedVar, ...]
    body: "Formula"

    def children(self) -> tuple["Node", ...]:
        return (self.body,)

    def with_children(self, children: tuple["Node", ...]) -> "ForAll":
        return ForAll(self.params, children[0])


Formula = Union[Atom, Truth, Not, And, Or, Imply, Exists, ForAll]


@dataclass(frozen=True)
class Literal:
    """An add (``negated=False``) or delete effect of one atom."""

    kind: ClassVar[str] = "literal"

    atom: Atom
    negated: bool = False

    def children(self) -> tuple["Node", ...]:
        return (self.atom,)

    def with_children(self, children: tuple["Node", ...]) -> "Literal":
        return Literal(children[0], self.negated)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Increase:
    """``(increase (total-cost) X)``: X is a number or a function term."""

    kind: ClassVar[str] = "increase"

    amount: float | Atom

    def children(self) -> tuple["Node", ...]:
        return (self.amount,) if isinstance(self.amount, Atom) else ()

    def with_children(self, children: tuple["Node", ...]) -> "Increase":
        return Increase(children[0]) if children else self  # type: ignore[arg-type]


@dataclass(frozen=True)
class AndEffect:
    kind: ClassVar[str] = "and_effect"

    parts: tuple["Effect", ...]

    def children(self) -> tuple["Node", ...]:
        return self.parts

    def with_children(self, children: tuple["Node", ...]) -> "AndEffect":
        return AndEffect(children)  # type: ignore[arg-type]


@dataclass(frozen=True)
class When:
    kind: ClassVar[str] = "when"

    condition: Formula
    effect: "Effect"

    def children(self) -> tuple["Node", ...]:
        return (self.condition, self.effect)

    def with_children(self, children: tuple["Node", ...]) -> "When":
        return When(children[0], children[1])  # type: ignore[arg-type]


@dataclass(frozen=True)
class ForAllEffect:
    kind: ClassVar[str] = "forall_effect"

    params: tuple[TypedVar, ...]
    effect: "Effect"

    def children(self) -> tuple["Node", ...]:
        return (self.effect,)

    def with_children(self, children: tuple["Node", ...]) -> "ForAllEffect":
        return ForAllEffect(self.params, children[0])  # type: ignore[arg-type]


Effect = Union[Literal, Increase, AndEffect, When, ForAllEffect]


Node = Union[Formula, Effect]
"""Every node of the AST has ``children()`` and ``with_children(children)``: the one traversal
that every structural pass uses (:func:`walk`, :func:`transform`, :func:`rename`), so a new
node type is added in one place. Passes with their own meaning per node (normal forms,
evaluation) are :class:`Visitor` subclasses, one rule per node ``kind``."""

QUANTIFIERS = (Exists, ForAll, ForAllEffect)
NODE_TYPES = (Atom, Truth, Not, And, Or, Imply, Exists, ForAll, Literal, Increase, AndEffect, When, ForAllEffect)


class Visitor:
    """A pass over the AST with one rule per node type: ``visit_atom``, ``visit_not``,
    ``visit_and``, ... (the node class's ``kind``). ``self.visit(node, *args)`` calls the rule
    for ``node``'s type; a pass without a rule for a node it meets says so. Normal forms, the
    canonical form, polarity counts and the validator's evaluation are visitors; structural
    passes use :func:`walk`, :func:`transform` and :func:`rename`."""

    _rules: ClassVar[dict[type, Callable[..., Any]]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._rules = {t: getattr(cls, "visit_" + t.kind) for t in NODE_TYPES if hasattr(cls, "visit_" + t.kind)}

    def visit(self, node: "Node", *args: Any) -> Any:
        """Apply this pass's rule for ``node``'s type."""
        rule = self._rules.get(type(node))
        if rule is None:
            raise TypeError(f"{type(self).__name__} has no rule visit_{getattr(node, 'kind', '?')} for {node!r}")
        return rule(self, node, *args)


def walk(node: Node) -> Iterator[Node]:
    """Every node under ``node`` (itself included), parents before children, left to right.
    Iterative: any nesting depth works."""
    stack = [node]
    while stack:
        current = stack.pop()
        yield current
        stack.extend(reversed(current.children()))


def transform(node: Node, fn: Callable[[Node], Node]) -> Node:
    """``node`` rebuilt bottom-up: each node's children are transformed first, then ``fn`` is
    applied to the node with its new children (``fn`` returns the node itself to keep it)."""
    kids = node.children()
    if kids:
        new = tuple(transform(k, fn) for k in kids)
        if new != kids:
            node = node.with_children(new)
    return fn(node)


def bound_names(node: Node) -> frozenset[str]:
    """The variables a quantifier node binds (none for other nodes)."""
    return frozenset(p.name for p in node.params) if isinstance(node, QUANTIFIERS) else frozenset()


def rename(node: Node, mapping: dict[str, str]) -> Node:
    """``node`` with its free variables renamed by ``mapping`` (quantified ones are left alone)."""
    if not mapping:
        return node
    if isinstance(node, Atom):
        return Atom(node.predicate, tuple(mapping.get(a, a) for a in node.args), node.loc)
    bound = bound_names(node)
    inner = {k: v for k, v in mapping.items() if k not in bound} if bound else mapping
    kids = node.children()
    return node.with_children(tuple(rename(k, inner) for k in kids)) if kids else node


def free_variables(formula: Node) -> frozenset[str]:
    """The variables of ``formula`` not bound by a quantifier inside it."""
    if isinstance(formula, Atom):
        return frozenset(a for a in formula.args if a.startswith("?"))
    inside = frozenset().union(*(free_variables(k) for k in formula.children()))
    return inside - bound_names(formula)


def atoms_of(formula: Node) -> list[Atom]:
    """All atoms in ``formula``, in order."""
    return [n for n in walk(formula) if isinstance(n, Atom)]


def signed_atoms(formula: Formula, positive: bool = True, universal_negates: bool = False
                 ) -> Iterator[tuple[Atom, bool]]:
    """Every atom of ``formula`` with its polarity (True where it occurs positively): under
    ``not`` and in an ``imply``'s antecedent the polarity flips; with ``universal_negates`` an
    atom inside a ``forall`` counts as negative too (``forall`` is a negated existential of a
    negation, which is what stratification must see)."""
    stack: list[tuple[Node, bool, bool]] = [(formula, positive, False)]
    while stack:
        node, sign, under_forall = stack.pop()
        if isinstance(node, Atom):
            yield node, sign and not under_forall
            continue
        inner_forall = under_forall or (universal_negates and isinstance(node, ForAll))
        kids = node.children()
        for i in reversed(range(len(kids))):
            flips = isinstance(node, Not) or (isinstance(node, Imply) and i == 0)
            stack.append((kids[i], sign != flips, inner_forall))

"""Conditional streams (PDDLStream's exogenous streams): a stream whose ``:domain`` has a fact that
actions change.

    (:stream inv-kin :inputs (?p) :domain (and (Pose ?p) (Observable ?p)) :outputs (?q)
             :certified (and (Conf ?q) (Kin ?q ?p)))

where an action makes ``(Observable ?p)`` true. The stream is called where the static facts of its
domain hold (``(Pose ?p)``), and each fact it certifies holds in a state only while the rest of
its domain holds there: ``(Kin ?q ?p)`` is usable once ``(Observable ?p)`` is. PDDLStream compiles
it the same way (its ``EXOGENOUS_AXIOMS``): a certified predicate ``P`` of such a stream becomes,
for the actions, the derived predicate ``P@now``:

    P@now(x) <- P@fixed(x)                                 the unconditional facts of P
    P@now(x) <- S@result(inputs, outputs) and D(inputs)    for each conditional stream S certifying P

where ``S@result`` records the stream's answers, ``D`` is the state-dependent part of its domain
(facts that actions change, derived ones, and facts of predicates that are themselves
conditional, read as ``@now``), and ``P@fixed`` holds ``P``'s initial facts and the facts of the
streams that are not conditional. A stream whose domain reads a conditional predicate is
conditional too. The streams' own domains keep reading ``P``: every fact any stream certified.
Nothing changes for a stream file without such a domain.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Mapping

from tamp.pddl.formulas import And, Atom, Exists, Formula, Literal, Node, TypedVar, transform, walk
from tamp.pddl.model import Axiom, Domain, Predicate

if TYPE_CHECKING:
    from tamp.pddl.stream_parser import StreamDecl

NOW, FIXED, RESULT = "@now", "@fixed", "@result"


@dataclass(frozen=True)
class Conditional:
    """What compiling the conditional streams of a stream file changes in its domain and problem."""

    streams: tuple[str, ...]
    """The conditional streams, in file order."""
    predicates: tuple[str, ...]
    """The predicates they certify: actions, derived predicates and goals read ``P@now``."""
    axioms: tuple[Axiom, ...] = ()
    new_predicates: Mapping[str, Predicate] = field(default_factory=dict)
    results: Mapping[str, tuple[tuple[str, ...], tuple[Atom, ...]]] = field(default_factory=dict)
    """Each ``S@result`` predicate: the stream's inputs and outputs, and what it certifies."""

    def plain(self, text: str) -> str:
        """``text`` (a ground atom such as ``(kin@now q p)``) with the stream file's names."""
        for p in self.predicates:
            text = text.replace(f"({p}{NOW} ", f"({p} ").replace(f"({p}{NOW})", f"({p})")
        return text

    def original(self, fact: tuple[Any, ...]) -> list[tuple[Any, ...]]:
        """The facts of the stream file that a compiled fact stands for (a plan's certificate
        names those): ``P@fixed`` is ``P``; ``S@result`` is what ``S`` certified."""
        head = fact[0]
        if head.endswith(FIXED) and head[:-len(FIXED)] in self.predicates:
            return [(head[:-len(FIXED)],) + tuple(fact[1:])]
        if head in self.results:
            params, certified = self.results[head]
            value = dict(zip(params, fact[1:]))
            return [(a.predicate,) + tuple(value.get(x, x) for x in a.args) for a in certified]
        return [fact]

    def now(self, predicate: str) -> str:
        """The name the actions read ``predicate`` by (itself if it is not conditional)."""
        return predicate + NOW if predicate in self.predicates else predicate

    def fixed_copy(self, fact: tuple[Any, ...]) -> tuple[Any, ...] | None:
        """The ``@fixed`` copy of an unconditional fact of a conditional predicate (else None)."""
        head = fact[0].lower() if fact and isinstance(fact[0], str) else None
        return (head + FIXED,) + tuple(fact[1:]) if head in self.predicates else None

    def rename_goal(self, goal: Any) -> Any:
        """A problem.py goal (nested tuples) with conditional predicates read as ``@now``."""
        if not isinstance(goal, tuple) or not goal or not isinstance(goal[0], str):
            return goal
        head = goal[0].lower()
        if head in ("and", "or", "not", "imply"):
            return (goal[0],) + tuple(self.rename_goal(g) for g in goal[1:])
        if head in ("exists", "forall") and len(goal) == 3:
            return (goal[0], goal[1], self.rename_goal(goal[2]))
        return (self.now(head),) + tuple(goal[1:]) if head in self.predicates else goal

    def extend(self, domain: Domain) -> Domain:
        """``domain`` whose actions and derived predicates read the conditional predicates as
        ``@now``, with the rules that derive them."""
        def read_now(node: Node) -> Node:
            if isinstance(node, Atom) and node.predicate in self.predicates:
                return Atom(node.predicate + NOW, node.args, node.loc)
            return node

        def condition(f: Formula) -> Formula:
            return transform(f, read_now)  # type: ignore[return-value]

        def effect(e: Node) -> Node:  # only conditions of 'when' read facts; effects change fluents only
            return transform(e, lambda n: replace(n, condition=condition(n.condition)) if hasattr(n, "condition") else n)

        actions = tuple(replace(a, precondition=condition(a.precondition), effect=effect(a.effect))  # type: ignore[arg-type]
                        for a in domain.actions)
        axioms = tuple(replace(x, body=condition(x.body)) for x in domain.axioms) + self.axioms
        return replace(domain, actions=actions, axioms=axioms,
                       predicates={**domain.predicates, **self.new_predicates})


def state_predicates(domain: Domain) -> dict[str, str]:
    """The predicates whose truth depends on the state, each with what makes it so."""
    out: dict[str, str] = {x.head: "a derived predicate" for x in domain.axioms}
    for action in domain.actions:
        for n in walk(action.effect):
            if isinstance(n, Literal):
                out.setdefault(n.atom.predicate, f"a fluent (action '{action.name}' changes it)")
    return out


def conditional_closure(streams: tuple["StreamDecl", ...], changing: Mapping[str, str]) -> tuple[list[str], set[str]]:
    """The streams whose certified facts depend on the state (a state fact in their domain, or a
    fact of a predicate such a stream certifies), and the predicates they certify."""
    names: list[str] = []
    preds: set[str] = set()
    grew = True
    while grew:
        grew = False
        for s in streams:
            if s.name in names or not any(a.predicate in changing or a.predicate in preds for a in s.domain):
                continue
            names.append(s.name)
            preds.update(a.predicate for a in s.certified)
            grew = True
    order = {s.name: i for i, s in enumerate(streams)}
    return sorted(names, key=order.__getitem__), preds


def compile_conditional(streams: tuple["StreamDecl", ...], domain: Domain, changing: Mapping[str, str] | None = None
                        ) -> tuple[tuple["StreamDecl", ...], Conditional | None]:
    """The streams as they are called (conditional ones on the static part of their domain,
    certifying their ``@result``; unconditional ones also certifying ``@fixed`` copies) and the
    :class:`Conditional` for the domain and problem; ``None`` when no stream is conditional.
    ``changing``: :func:`state_predicates` of ``domain``, if known."""
    if changing is None:
        changing = state_predicates(domain)
    names, preds = conditional_closure(streams, changing)
    if not names:
        return streams, None
    taken = set(domain.predicates) | {s.name for s in streams}

    def fresh(base: str) -> str:
        name = base
        while name in taken:
            name += "'"
        taken.add(name)
        return name

    new: dict[str, Predicate] = {}
    for p in sorted(preds):
        arity = next(len(a.args) for s in streams for a in s.certified if a.predicate == p)
        for suffix in (NOW, FIXED):
            new[p + suffix] = Predicate(p + suffix, tuple(TypedVar(f"?x{i}") for i in range(arity)))
    axioms: list[Axiom] = [Axiom(p + NOW, new[p + NOW].params, Atom(p + FIXED, tuple(v.name for v in new[p + NOW].params)))
                           for p in sorted(preds)]
    out = []
    results: dict[str, tuple[tuple[str, ...], tuple[Atom, ...]]] = {}
    for s in streams:
        if s.name not in names:
            extra = tuple(Atom(a.predicate + FIXED, a.args, a.loc) for a in s.certified if a.predicate in preds)
            out.append(replace(s, certified=s.certified + extra) if extra else s)
            continue
        result = fresh(s.name + RESULT)
        params = s.inputs + s.outputs
        new[result] = Predicate(result, tuple(TypedVar(v) for v in params))
        results[result] = (params, s.certified)
        result_atom = Atom(result, params, s.loc)
        state = [Atom(a.predicate + NOW, a.args, a.loc) if a.predicate in preds else a
                 for a in s.domain if a.predicate in changing or a.predicate in preds]
        static = tuple(a for a in s.domain if a.predicate not in changing)
        for c in s.certified:
            axioms.append(derive(c, result_atom, state))
        out.append(replace(s, domain=static, certified=s.certified + (result_atom,)))
    return tuple(out), Conditional(tuple(names), tuple(sorted(preds)), tuple(axioms), new, results)


def derive(certified: Atom, result: Atom, state: list[Atom]) -> Axiom:
    """``certified@now`` holds where the stream answered and the state part of its domain holds.

    A constant or a repeated variable of the certified fact gets a head variable of its own,
    equal to it, with the (static) certified fact in the body to bind it: a grounder enumerates
    no objects for it."""
    head: list[str] = []
    eqs: list[Atom] = []
    for i, a in enumerate(certified.args):
        if a.startswith("?") and a not in head:
            head.append(a)
        else:
            head.append(f"?{i}@head")
            eqs.append(Atom("=", (head[-1], a)))
    parts = [result, *state] + ([Atom(certified.predicate, tuple(head))] + eqs if eqs else [])
    inner = sorted({a for p in parts for a in p.args if a.startswith("?")} - set(head))
    body: Formula = And(tuple(parts))
    if inner:
        body = Exists(tuple(TypedVar(v) for v in inner), body)
    return Axiom(certified.predicate + NOW, tuple(TypedVar(h) for h in head), body)


__all__ = ["Conditional", "compile_conditional", "conditional_closure", "state_predicates"]

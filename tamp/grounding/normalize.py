"""Normalize a lifted domain and problem into conjunctive rules.

Conditions are put in negation normal form; ``forall`` becomes the negation
of a fresh derived predicate (``forall x: phi`` is ``not exists x: not phi``);
disjunctions are split (several actions, effects or rules), and ``exists``
turns into extra variables. Types become static unary literals. The result
has only conjunctions of literals, ready for grounding.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import count, product

from tamp.errors import PDDLError
from tamp.pddl.formulas import (
    And, AndEffect, Atom, Effect, Exists, ForAll, ForAllEffect, Formula, Imply, Increase, Literal,
    Not, Or, Truth, TypedVar, Visitor, When, free_variables, rename,
)
from tamp.pddl.model import Domain, Problem

#: Disjunctive normal forms larger than this get auxiliary derived predicates.
MAX_DNF = 32
TYPE_PREFIX = "type@"
AUX_PREFIX = "aux@"
GOAL_PREDICATE = "goal@"


@dataclass(frozen=True)
class NormLiteral:
    """A literal in a normalized conjunction; ``predicate == '='`` is (in)equality."""

    predicate: str
    args: tuple[str, ...]
    negated: bool = False


@dataclass(frozen=True)
class NormEffect:
    params: tuple[str, ...]          # forall variables (beyond the action's)
    condition: tuple[NormLiteral, ...]
    atom: NormLiteral                        # positive atom; ``delete`` says which way
    delete: bool


@dataclass(frozen=True)
class NormAction:
    name: str
    params: tuple[str, ...]          # the action's own parameters, shown in plans
    variables: tuple[str, ...]       # params + variables from existential preconditions
    precondition: tuple[NormLiteral, ...]
    effects: tuple[NormEffect, ...]
    costs: tuple[float | Atom, ...]


@dataclass(frozen=True)
class NormAxiom:
    head: NormLiteral
    variables: tuple[str, ...]
    body: tuple[NormLiteral, ...]


@dataclass(frozen=True)
class NormalTask:
    actions: tuple[NormAction, ...]
    axioms: tuple[NormAxiom, ...]
    goal: tuple[NormLiteral, ...]
    objects_by_type: dict[str, tuple[str, ...]]
    init: frozenset[tuple[str, ...]]
    function_values: dict[tuple[str, ...], float]
    fluent_predicates: frozenset[str]
    derived_predicates: frozenset[str]
    metric: bool


def drop_trivial_types(lits: tuple[NormLiteral, ...]) -> tuple[NormLiteral, ...]:
    """Remove ``type@object`` literals of variables that another positive literal binds anyway."""
    bound = {a for l in lits if not l.negated and l.predicate != "=" and not l.predicate.startswith(TYPE_PREFIX)
             for a in l.args}
    return tuple(l for l in lits if not (l.predicate == TYPE_PREFIX + "object" and l.args[0] in bound))


def type_literal(types: tuple[str, ...], var: str) -> NormLiteral | None:
    """The static literal stating that ``var`` has one of ``types``."""
    if len(types) == 1:
        return NormLiteral(TYPE_PREFIX + types[0], (var,))
    return NormLiteral(TYPE_PREFIX + "|".join(sorted(types)), (var,))


class Normalizer:
    def __init__(self, domain: Domain, problem: Problem) -> None:
        self.domain = domain
        self.problem = problem
        self.axioms: list[NormAxiom] = []
        self.fresh = count()
        self.type_unions: set[tuple[str, ...]] = set()
        self.var_types: dict[str, tuple[str, ...]] = {}

    # -- formulas ---------------------------------------------------------
    def nnf(self, f: Formula, negate: bool = False) -> Formula:
        """``f`` (or its negation) in negation normal form."""
        return _NNF().visit(f, negate)

    def rename(self, params: tuple[TypedVar, ...]) -> tuple[dict[str, str], tuple[TypedVar, ...]]:
        mapping = {}
        fresh = []
        for p in params:
            new = f"{p.name}@{next(self.fresh)}"
            mapping[p.name] = new
            fresh.append(TypedVar(new, p.types))
        return mapping, tuple(fresh)

    def dnf(self, f: Formula, bound: dict[str, str]) -> list[tuple[tuple[TypedVar, ...], tuple[NormLiteral, ...]]]:
        """Disjuncts of an NNF formula: (extra variables, literals)."""
        return _Disjuncts(self).visit(f, bound)

    def aux_for(self, f: Formula, bound: dict[str, str]) -> tuple[tuple[TypedVar, ...], tuple[NormLiteral, ...]]:
        """A fresh derived predicate equivalent to ``f``, to keep DNFs small."""
        free = sorted(bound.get(v, v) for v in free_variables(f))
        name = AUX_PREFIX + str(next(self.fresh))
        self.add_axiom(name, tuple(free), rename(f, bound))
        return ((), (NormLiteral(name, tuple(free)),))

    def add_axiom(self, name: str, head_vars: tuple[str, ...], body: Formula) -> None:
        """Add rules ``name(head_vars) :- body`` (body in NNF, free variables = head_vars)."""
        types = tuple(type_literal(self.var_types.get(v, ("object",)), v) for v in head_vars)
        for extra, lits in self.dnf(self.nnf(body), {}):
            for v in extra:
                self.var_types[v.name] = v.types
            self.axioms.append(NormAxiom(NormLiteral(name, head_vars), head_vars + tuple(v.name for v in extra),
                                         drop_trivial_types(types + lits)))

    def conjunctions(self, f: Formula, params: tuple[TypedVar, ...]) -> list[tuple[tuple[TypedVar, ...], tuple[NormLiteral, ...]]]:
        for p in params:
            self.var_types[p.name] = p.types
        out = self.dnf(self.nnf(f), {})
        for extra, _ in out:
            for v in extra:
                self.var_types[v.name] = v.types
        return out

    # -- effects ----------------------------------------------------------
    def effects(self, e: Effect, params: tuple[TypedVar, ...], cond: tuple[NormLiteral, ...],
                out: list[NormEffect], costs: list[float | Atom], conditional: bool) -> None:
        """Flatten effect ``e`` into ``out`` (with the literals ``cond`` it is conditional on) and
        its cost terms into ``costs``."""
        _Effects(self, out, costs).visit(e, params, cond, conditional)

    # -- the whole task ---------------------------------------------------
    def run(self) -> NormalTask:
        d, p = self.domain, self.problem
        actions = []
        for a in d.actions:
            effs: list[NormEffect] = []
            costs: list[float | Atom] = []
            for v in a.params:
                self.var_types[v.name] = v.types
            self.effects(a.effect, (), (), effs, costs, False)
            ptypes = tuple(type_literal(v.types, v.name) for v in a.params)
            for extra, lits in self.conjunctions(a.precondition, a.params):
                variables = tuple(v.name for v in a.params) + tuple(v.name for v in extra)
                actions.append(NormAction(a.name, tuple(v.name for v in a.params), variables,
                                          drop_trivial_types(ptypes + lits), tuple(effs), tuple(costs)))
        for ax in d.axioms:
            for v in ax.params:
                self.var_types[v.name] = v.types
            mapping = {v.name: v.name for v in ax.params}
            head_vars = tuple(mapping[v.name] for v in ax.params)
            self.add_axiom(ax.head, head_vars, ax.body)
        goal_conj = self.conjunctions(p.goal, ())
        if len(goal_conj) == 1 and not goal_conj[0][0]:
            goal = goal_conj[0][1]
        else:
            self.add_axiom(GOAL_PREDICATE, (), p.goal)
            goal = (NormLiteral(GOAL_PREDICATE, ()),)
        used = {l.predicate for a in actions for l in a.precondition}
        used |= {l.predicate for a in actions for e in a.effects for l in e.condition}
        used |= {l.predicate for ax in self.axioms for l in ax.body}
        objects_by_type = self.objects_by_type({u for u in used if u.startswith(TYPE_PREFIX)})
        fluents = frozenset(e.atom.predicate for a in actions for e in a.effects)
        derived = frozenset(ax.head.predicate for ax in self.axioms)
        init = frozenset((a.predicate,) + a.args for a in p.init)
        return NormalTask(tuple(actions), tuple(self.axioms), goal, objects_by_type, init,
                          dict(p.function_values), fluents, derived, p.metric)

    def objects_by_type(self, used: set[str]) -> dict[str, tuple[str, ...]]:
        by_type: dict[str, list[str]] = {}
        ancestors: dict[str, frozenset[str]] = {}  # per type, once: a TAMP task has thousands of objects
        for obj, t in self.problem.objects.items():
            found = ancestors.get(t)
            if found is None:
                found = ancestors[t] = self.domain.types.ancestors(t)
            for anc in found:
                by_type.setdefault(anc, []).append(obj)
        result = {TYPE_PREFIX + t: tuple(objs) for t, objs in by_type.items()}
        for name in used:
            if name not in result:
                members = name[len(TYPE_PREFIX):].split("|")
                result[name] = tuple(dict.fromkeys(o for m in members for o in by_type.get(m, ())))
        return result


def normalize(domain: Domain, problem: Problem) -> NormalTask:
    """Normalize ``domain`` and ``problem`` into conjunctive actions, effects and rules."""
    return Normalizer(domain, problem).run()


class _NNF(Visitor):
    """Negation normal form: ``not`` only on atoms, no ``imply``."""

    def visit_atom(self, f: Atom, negate: bool) -> Formula:
        return Not(f) if negate else f

    def visit_truth(self, f: Truth, negate: bool) -> Formula:
        return Or(()) if negate else And(())

    def visit_not(self, f: Not, negate: bool) -> Formula:
        return self.visit(f.part, not negate)

    def visit_and(self, f: And, negate: bool) -> Formula:
        parts = tuple(self.visit(p, negate) for p in f.parts)
        return Or(parts) if negate else And(parts)

    def visit_or(self, f: Or, negate: bool) -> Formula:
        parts = tuple(self.visit(p, negate) for p in f.parts)
        return And(parts) if negate else Or(parts)

    def visit_imply(self, f: Imply, negate: bool) -> Formula:
        return self.visit(Or((Not(f.antecedent), f.consequent)), negate)

    def visit_exists(self, f: Exists, negate: bool) -> Formula:
        body = self.visit(f.body, negate)
        return ForAll(f.params, body) if negate else Exists(f.params, body)

    def visit_forall(self, f: ForAll, negate: bool) -> Formula:
        body = self.visit(f.body, negate)
        return Exists(f.params, body) if negate else ForAll(f.params, body)


Disjunct = tuple[tuple[TypedVar, ...], tuple[NormLiteral, ...]]


class _Disjuncts(Visitor):
    """The disjuncts of an NNF formula; universals and oversized conjunctions become fresh
    derived predicates of the normalizer."""

    def __init__(self, normalizer: Normalizer) -> None:
        self.n = normalizer

    def visit_atom(self, f: Atom, bound: dict[str, str]) -> list[Disjunct]:
        return [((), (NormLiteral(f.predicate, tuple(bound.get(a, a) for a in f.args)),))]

    def visit_not(self, f: Not, bound: dict[str, str]) -> list[Disjunct]:
        a = f.part
        if not isinstance(a, Atom):  # pragma: no cover - NNF puts negations on atoms only
            raise TypeError(f"not in negation normal form: {f!r}")
        return [((), (NormLiteral(a.predicate, tuple(bound.get(x, x) for x in a.args), True),))]

    def visit_or(self, f: Or, bound: dict[str, str]) -> list[Disjunct]:
        return [d for p in f.parts for d in self.visit(p, bound)]

    def visit_exists(self, f: Exists, bound: dict[str, str]) -> list[Disjunct]:
        mapping, fresh = self.n.rename(f.params)
        inner = self.visit(f.body, {**bound, **mapping})
        types = tuple(type_literal(v.types, v.name) for v in fresh)
        return [(fresh + vs, types + lits) for vs, lits in inner]

    def visit_forall(self, f: ForAll, bound: dict[str, str]) -> list[Disjunct]:
        # forall x: phi  ==  not aux(free), with aux(free) :- exists x: not phi
        free = sorted(bound.get(v, v) for v in free_variables(f))
        renamed = rename(f, bound)
        name = AUX_PREFIX + str(next(self.n.fresh))
        self.n.add_axiom(name, tuple(free), Exists(renamed.params, Not(renamed.body)))  # type: ignore[union-attr]
        return [((), (NormLiteral(name, tuple(free), True),))]

    def visit_and(self, f: And, bound: dict[str, str]) -> list[Disjunct]:
        parts = [self.visit(p, bound) for p in f.parts]
        size = 1
        for p in parts:
            size *= len(p)
        if size > MAX_DNF:
            parts = [p if len(p) == 1 else [self.n.aux_for(sub, bound)] for p, sub in zip(parts, f.parts)]
        out = []
        for combo in product(*parts):
            vs = tuple(v for c in combo for v in c[0])
            lits = tuple(l for c in combo for l in c[1])
            out.append((vs, lits))
        return out


class _Effects(Visitor):
    """Flattens an effect into normalized effects (conditions in DNF) and cost terms."""

    def __init__(self, normalizer: Normalizer, out: list[NormEffect], costs: list[float | Atom]) -> None:
        self.n, self.out, self.costs = normalizer, out, costs

    def visit_and_effect(self, e: AndEffect, params: tuple[TypedVar, ...], cond: tuple[NormLiteral, ...],
                         conditional: bool) -> None:
        for p in e.parts:
            self.visit(p, params, cond, conditional)

    def visit_literal(self, e: Literal, params: tuple[TypedVar, ...], cond: tuple[NormLiteral, ...],
                      conditional: bool) -> None:
        self.out.append(NormEffect(tuple(p.name for p in params), cond,
                                   NormLiteral(e.atom.predicate, e.atom.args), e.negated))

    def visit_when(self, e: When, params: tuple[TypedVar, ...], cond: tuple[NormLiteral, ...],
                   conditional: bool) -> None:
        for extra, lits in self.n.conjunctions(e.condition, params):
            self.visit(e.effect, params + extra, cond + lits, True)

    def visit_forall_effect(self, e: ForAllEffect, params: tuple[TypedVar, ...], cond: tuple[NormLiteral, ...],
                            conditional: bool) -> None:
        mapping, fresh = self.n.rename(e.params)
        for v in fresh:
            self.n.var_types[v.name] = v.types
        types = tuple(type_literal(v.types, v.name) for v in fresh)
        self.visit(rename(e.effect, mapping), params + fresh, cond + types, conditional)

    def visit_increase(self, e: Increase, params: tuple[TypedVar, ...], cond: tuple[NormLiteral, ...],
                       conditional: bool) -> None:
        if conditional:
            raise PDDLError("conditional action costs are not supported", None,
                            found=str(e.amount), expected="(increase (total-cost) ...) outside when/forall")
        self.costs.append(e.amount)

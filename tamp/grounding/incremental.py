"""Grounding that grows with a solve: nothing is ground twice.

A TAMP solve searches many tasks over one domain and one goal: the real facts only grow, and the
optimistic ones come and go with the complexity limit. :class:`IncrementalGrounder` keeps one
relaxed reachability over the *union* of every task's initial facts and extends it with each new
task's new facts and objects (semi-naive: only new atoms trigger joins). Every instantiated
operator and axiom rule remembers the static facts it needs (present and absent) and its cost
terms; a task's :class:`~tamp.planners.task.GroundTask` is the instances whose static needs hold
in that task, with costs from that task's function values.

Fact ids are append-only, so instances built for an earlier task stay valid; every fluent atom
an instance mentions gets an id (deletes and negated preconditions too, reachable or not yet),
so that a later task's new atoms cannot change what an earlier-built instance means.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from operator import itemgetter
from typing import Callable

from tamp.grounding.instantiate import (
    Grounding, action_cost, atom_name, goal_ids, initial_atoms, make_rules, merge_conditional, stratify,
)
from tamp.grounding.normalize import NormLiteral, NormAction, NormalTask
from tamp.grounding.reachability import Reachability
from tamp.pddl.formulas import Atom
from tamp.planners.task import AxiomRule, CondEffect, GroundTask, Operator

GroundAtom = tuple[str, ...]


@dataclass(frozen=True)
class Needs:
    """The static facts an instance needs true (``present``) and false (``absent``)."""

    present: tuple[GroundAtom, ...] = ()
    absent: tuple[GroundAtom, ...] = ()

    def hold(self, statics: set[GroundAtom] | frozenset[GroundAtom]) -> bool:
        for a in self.present:  # loops, not all()/any() over generators: called per instance per task
            if a not in statics:
                return False
        for a in self.absent:
            if a in statics:
                return False
        return True


Maker = Callable[[tuple[str, ...]], GroundAtom]


def atom_maker(predicate: str, args: tuple[str, ...], variables: tuple[str, ...]) -> Maker:
    """A function from a binding's values (in the order of ``variables``) to the atom of
    ``predicate`` over ``args`` (a name that is not a variable is a constant): the atom built by
    position, with no dictionary per binding (the grounder makes tens of thousands)."""
    where = {v: i for i, v in enumerate(variables)}
    idx = [where.get(x) for x in args]
    if any(i is None for i in idx):
        spec = tuple((i, x) for i, x in zip(idx, args))
        return lambda v: (predicate,) + tuple(x if i is None else v[i] for i, x in spec)
    if not idx:
        return lambda v: (predicate,)
    if len(idx) == 1:
        i = idx[0]
        return lambda v: (predicate, v[i])
    get = itemgetter(*idx)
    return lambda v: (predicate,) + get(v)


@dataclass(frozen=True)
class Template:
    """A conjunction of literals compiled against a binding's variables: its fluent literals
    (positive, negated) and its static ones (needed present, absent); (in)equalities are left to
    the reachability, which checks them exactly."""

    pos: tuple[Maker, ...]
    neg: tuple[Maker, ...]
    present: tuple[Maker, ...]
    absent: tuple[Maker, ...]


@dataclass
class OperatorEntry:
    """One action binding: fluent ids, static needs, cost terms, conditional effects."""

    order: tuple
    name: str
    args: tuple[str, ...]
    pre: tuple[int, ...]
    neg: tuple[int, ...]
    add: frozenset[int]
    delete: frozenset[int]
    needs: Needs
    costs: tuple  # floats and ground function keys
    conds: list[tuple[tuple[int, ...], tuple[int, ...], int, bool, Needs]] = field(default_factory=list)
    cache: dict = field(default_factory=dict)  # (active conditional effects, cost) -> Operator
    objects: frozenset[str] = frozenset()  # the objects of its binding


@dataclass(frozen=True)
class AxiomEntry:
    order: tuple
    level: int
    rule: AxiomRule
    needs: Needs
    objects: frozenset[str] = frozenset()  # the objects of its binding


class IncrementalGrounder:
    """Grounds the successive tasks of one solve (one domain, one goal), sharing the work."""

    def __init__(self) -> None:
        self.base: NormalTask | None = None
        self.reach: Reachability | None = None
        self.variable_preds: frozenset[str] = frozenset()
        self.complex_effects: dict[int, list[int]] = {}
        self.levels: dict[str, int] = {}
        self.fact_id: dict[GroundAtom, int] = {}
        self.facts: list[GroundAtom] = []
        self.names: list[str] = []  # each fact's name, made once (a task lists every fact by name)
        self.added: set[GroundAtom] = set()  # atoms given to the reachability so far
        self.processed: dict = {}  # rule key -> bindings already turned into entries
        self.operators: dict[tuple, OperatorEntry] = {}
        self.axioms: dict[tuple, AxiomEntry] = {}
        self.rounds = 0
        self._order: list[tuple] | None = []  # the operator keys sorted (None: to be sorted again)
        self._axiom_order: list[tuple] | None = []  # the same for axiom rules
        self._unique: set[int] = set()  # actions whose operators can never repeat one another
        self._templates: dict[tuple, Template] = {}  # conjunctions compiled against their variables
        self._shapes: dict[int, tuple] = {}  # each action compiled (see _action_shape)

    # -- ids ----------------------------------------------------------------
    def intern(self, atom: GroundAtom) -> int:
        fid = self.fact_id.get(atom)
        if fid is None:
            fid = self.fact_id[atom] = len(self.facts)
            self.facts.append(atom)
            self.names.append(atom_name(atom[0], atom[1:]))
        return fid

    def is_fluent(self, lit: NormLiteral) -> bool:
        return lit.predicate in self.variable_preds

    # -- the union ------------------------------------------------------------
    def _start(self, task: NormalTask) -> None:
        self.base = task
        self.variable_preds = task.fluent_predicates | task.derived_predicates
        rules, self.complex_effects = make_rules(task)
        self.levels = stratify(task)
        names = [a.name for a in task.actions]
        # an action whose variables are its parameters gives each binding its own arguments; if
        # no other normalized action has its name, none of its operators can repeat another
        self._unique = {ai for ai, a in enumerate(task.actions)
                        if set(a.variables) == set(a.params) and names.count(a.name) == 1}
        # absent static facts are checked per task (a fact absent now may be present in the
        # union): the union's reachability never blocks on them, only on (in)equality
        self.reach = Reachability(rules, (), lambda atom: False)

    def _compatible(self, task: NormalTask) -> bool:
        base = self.base
        assert base is not None
        return (task.actions == base.actions and task.axioms == base.axioms and task.goal == base.goal
                and task.fluent_predicates == base.fluent_predicates and task.metric == base.metric)

    def _extend(self, atoms: set[GroundAtom]) -> None:
        assert self.reach is not None
        for atom in sorted(atoms - self.added):  # sorted: the same ids in every process
            self.added.add(atom)
            self.reach.add(atom)
        self.reach.run()
        for pred in sorted(self.variable_preds):
            known = self.reach.atoms.get(pred, ())
            for args in sorted(a for a in known if (pred,) + a not in self.fact_id):
                self.intern((pred,) + args)
        self._new_entries()

    def _fresh(self, key: tuple) -> list[tuple[str, ...]]:
        assert self.reach is not None
        done = self.processed.setdefault(key, set())
        new = sorted(self.reach.fired[key] - done)
        done.update(new)
        return new

    def _template(self, key: tuple, lits: tuple[NormLiteral, ...], variables: tuple[str, ...]) -> Template:
        """``lits`` compiled against ``variables`` (made once per ``key``: an action's
        precondition, an effect's condition, an axiom's body)."""
        found = self._templates.get(key)
        if found is None:
            groups: tuple[list, list, list, list] = ([], [], [], [])
            for lit in lits:
                if lit.predicate == "=":
                    continue
                kind = (1 if lit.negated else 0) if self.is_fluent(lit) else (3 if lit.negated else 2)
                groups[kind].append(atom_maker(lit.predicate, lit.args, variables))
            found = self._templates[key] = Template(*(tuple(g) for g in groups))
        return found

    def _split(self, t: Template, values: tuple[str, ...]) -> tuple[list[int], list[int], Needs]:
        intern = self.intern
        pos = sorted({intern(make(values)) for make in t.pos})
        neg = sorted({intern(make(values)) for make in t.neg})
        return pos, neg, Needs(tuple(make(values) for make in t.present), tuple(make(values) for make in t.absent))

    def _new_entries(self) -> None:
        base = self.base
        assert base is not None
        for ai, a in enumerate(base.actions):
            for values in self._fresh(("a", ai)):
                self.operators[(ai, values)] = self._operator(ai, a, values)
                self._order = None
            for ei in self.complex_effects.get(ai, ()):
                for evalues in self._fresh(("e", ai, ei)):
                    entry = self.operators.get((ai, evalues[:len(a.variables)]))
                    if entry is None:  # the effect fired before its action: join it when the action does
                        self.processed[("e", ai, ei)].discard(evalues)
                        continue
                    self._add_conditional(entry, ai, a, ei, evalues)
        for xi, ax in enumerate(base.axioms):
            fresh = self._fresh(("x", xi))
            if not fresh:
                continue
            body = self._template(("x", xi), ax.body, ax.variables)
            make_head = atom_maker(ax.head.predicate, ax.head.args, ax.variables)
            for values in fresh:
                head = self.intern(make_head(values))
                pre, neg, needs = self._split(body, values)
                self.axioms[(xi, values)] = AxiomEntry((xi, values), self.levels[ax.head.predicate],
                                                       AxiomRule(head, tuple(pre), tuple(neg)), needs,
                                                       frozenset(values))
                self._axiom_order = None

    def _action_shape(self, ai: int, a: NormAction) -> tuple[Template, tuple, tuple, tuple[int, ...]]:
        """Action ``ai`` compiled against its variables: its precondition, its unconditional
        effects (each a maker and whether it deletes), its cost terms (numbers and makers of
        function keys) and where its parameters sit among its variables."""
        found = self._shapes.get(ai)
        if found is None:
            v = a.variables
            effects = tuple((atom_maker(e.atom.predicate, e.atom.args, v), e.delete)
                            for e in a.effects if not e.params and not e.condition)
            costs = tuple(c if isinstance(c, float) else atom_maker(c.predicate, c.args, v) for c in a.costs)
            params = tuple(v.index(x) for x in a.params)  # an action's parameters are among its variables
            found = self._shapes[ai] = (self._template(("a", ai), a.precondition, v), effects, costs, params)
        return found

    def _operator(self, ai: int, a: NormAction, values: tuple[str, ...]) -> OperatorEntry:
        pre_t, effects, cost_t, params = self._action_shape(ai, a)
        pre, neg, needs = self._split(pre_t, values)
        add, delete = set(), set()
        for make, is_delete in effects:
            (delete if is_delete else add).add(self.intern(make(values)))
        costs = tuple(c if isinstance(c, float) else c(values) for c in cost_t)
        return OperatorEntry((ai, values), a.name, tuple([values[i] for i in params]), tuple(pre), tuple(neg),
                             frozenset(add), frozenset(delete), needs, costs, objects=frozenset(values))

    def _add_conditional(self, entry: OperatorEntry, ai: int, a: NormAction, ei: int, evalues: tuple[str, ...]) -> None:
        e = a.effects[ei]
        variables = a.variables + e.params
        fid = self.intern(atom_maker(e.atom.predicate, e.atom.args, variables)(evalues))
        cpre, cneg, needs = self._split(self._template(("e", ai, ei), e.condition, variables), evalues)
        cpre = [f for f in cpre if f not in entry.pre]
        entry.conds.append((tuple(cpre), tuple(cneg), fid, e.delete, needs))
        entry.cache.clear()

    # -- one task -----------------------------------------------------------
    def ground(self, task: NormalTask) -> Grounding:
        """The grounded ``task``; the union is extended by its new facts and objects first."""
        start = time.perf_counter()
        if self.base is None or not self._compatible(task):
            self.__init__()  # type: ignore[misc]  # another domain or goal: start afresh
            self._start(task)
        self.rounds += 1
        init = initial_atoms(task)
        self._extend(init)
        statics = {a for a in init if a[0] not in self.variable_preds}
        operators = []
        seen = set()
        unique = self._unique
        if self._order is None:
            self._order = sorted(self.operators)
        # the union holds every earlier task's objects too (an earlier closure's stand-ins): an
        # instance on an object this task lacks is not this task's, even if its static needs hold
        # (spray's travel(@0, #0) needs only (Conf #0) statically; its cost had no value in a real task)
        known = frozenset().union(*task.objects_by_type.values())
        for key in self._order:
            entry = self.operators[key]
            if not entry.needs.hold(statics) or not entry.objects <= known:
                continue
            op = self._build(entry, statics, task)
            if key[0] in unique:
                operators.append(op)
                continue
            ident = (op.name, op.args, op.pre, op.neg, op.add, op.delete, op.cond)
            if ident not in seen:
                seen.add(ident)
                operators.append(op)
        nstrata = max(self.levels.values(), default=-1) + 1
        strata: list[list[AxiomRule]] = [[] for _ in range(nstrata)]
        seen_rules: set[AxiomRule] = set()
        if self._axiom_order is None:
            self._axiom_order = sorted(self.axioms)
        for key in self._axiom_order:
            ax = self.axioms[key]
            if ax.needs.hold(statics) and ax.objects <= known and ax.rule not in seen_rules:
                seen_rules.add(ax.rule)
                strata[ax.level].append(ax.rule)
        goal_pos, goal_neg, unreachable = goal_ids(
            task.goal, self.is_fluent, statics,
            lambda atom: self.fact_id[atom] if atom in self.fact_id and self._reached(atom) else None, self.intern)
        init_mask = 0
        for atom in task.init:
            if atom[0] in task.fluent_predicates:
                init_mask |= 1 << self.intern(atom)
        ground_task = GroundTask(
            facts=tuple(self.names),
            init=init_mask,
            goal_pos=tuple(sorted(set(goal_pos))),
            goal_neg=tuple(sorted(set(goal_neg))),
            operators=tuple(operators),
            strata=tuple(tuple(s) for s in strata if s),
        )
        reached = sum(len(v) for v in self.reach.atoms.values()) if self.reach else 0
        return Grounding(ground_task, tuple(unreachable), reached, time.perf_counter() - start)

    def _reached(self, atom: GroundAtom) -> bool:
        assert self.reach is not None
        return atom[1:] in self.reach.atoms.get(atom[0], ())

    def _build(self, entry: OperatorEntry, statics: set[GroundAtom], task: NormalTask) -> Operator:
        active = tuple(i for i, c in enumerate(entry.conds) if c[4].hold(statics)) if entry.conds else ()
        cost = _cost(entry.costs, task) if task.metric else 1.0
        found = entry.cache.get((active, cost))
        if found is not None:
            return found
        add, delete = set(entry.add), set(entry.delete)
        conds = []
        for i in active:
            cpre, cneg, fid, is_delete, _ = entry.conds[i]
            if not cpre and not cneg:
                (delete if is_delete else add).add(fid)
            else:
                conds.append(CondEffect(cpre, cneg, () if is_delete else (fid,), (fid,) if is_delete else ()))
        op = Operator(entry.name, entry.args, entry.pre, entry.neg, tuple(sorted(add)), tuple(sorted(delete)),
                      merge_conditional(conds), cost)
        entry.cache[(active, cost)] = op
        return op


def _cost(terms: tuple, task: NormalTask) -> float:
    """The cost of ground terms (numbers and function keys) under ``task``'s function values."""
    total = 0.0
    for t in terms:
        if isinstance(t, float):
            total += t
            continue
        value = task.function_values.get(t)
        if value is None:  # the same error as a full grounding gives
            return action_cost((Atom(t[0], t[1:]),), {}, task.function_values)
        total += value
    return total

"""Ground a normalized task into a :class:`~tamp.planners.task.GroundTask`.

Only what relaxed reachability finds is instantiated; static facts are
checked at grounding time and compiled away; conditional effects and axiom
rules are kept as they are.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Container

from tamp.errors import MissingValueError, PDDLError
from tamp.grounding.normalize import GOAL_PREDICATE, NormLiteral, NormAction, NormalTask
from tamp.grounding.reachability import Reachability, Rule
from tamp.planners.task import AxiomRule, CondEffect, GroundTask, Operator


@dataclass(frozen=True)
class Grounding:
    """The grounded task, the goal atoms no action can reach, and grounding statistics."""

    task: GroundTask
    unreachable_goals: tuple[str, ...]
    reachable_atoms: int
    time: float


def atom_name(pred: str, args: tuple[str, ...]) -> str:
    return "(" + " ".join((pred,) + args) + ")"


def stratify(task: NormalTask) -> dict[str, int]:
    """Strata of the derived predicates; raises if negation is not stratified."""
    derived = task.derived_predicates
    level = {p: 0 for p in derived}
    limit = len(derived) + 1
    changed = True
    while changed:
        changed = False
        for ax in task.axioms:
            head = ax.head.predicate
            for lit in ax.body:
                if lit.predicate in derived:
                    need = level[lit.predicate] + (1 if lit.negated else 0)
                    if level[head] < need:
                        level[head] = need
                        changed = True
                        if need > limit:
                            shown = head if not head.startswith(("aux@", GOAL_PREDICATE)) else lit.predicate
                            raise PDDLError(f"derived predicates are not stratified: '{shown}' depends on its own negation")
    return level


def make_rules(task: NormalTask, negations: bool = True) -> tuple[list[Rule], dict[int, list[int]]]:
    """The reachability rules of ``task``'s actions, complex effects and axioms (keys ``("a", i)``,
    ``("e", i, j)``, ``("x", i)``), and each action's complex effects. Without ``negations``,
    negated static literals and inequalities are taken as true too (as negated fluent ones
    always are)."""
    variable_preds = task.fluent_predicates | task.derived_predicates

    def split(lits: tuple[NormLiteral, ...]) -> tuple[tuple[NormLiteral, ...], tuple[NormLiteral, ...]]:
        body = tuple(l for l in lits if not l.negated and l.predicate != "=")
        constraints = tuple(l for l in lits if (l.predicate == "=" and (negations or not l.negated))
                            or (negations and l.negated and l.predicate not in variable_preds))
        return body, constraints

    rules = []
    complex_effects: dict[int, list[int]] = {}
    for ai, a in enumerate(task.actions):
        body, cons = split(a.precondition)
        simple = [e for e in a.effects if not e.params and not e.condition]
        heads = tuple(e.atom for e in simple if not e.delete)
        rules.append(Rule(("a", ai), a.variables, body, cons, heads))
        for ei, e in enumerate(a.effects):
            if e.params or e.condition:
                complex_effects.setdefault(ai, []).append(ei)
                ebody, econs = split(e.condition)
                rules.append(Rule(("e", ai, ei), a.variables + e.params, body + ebody, cons + econs,
                                  () if e.delete else (e.atom,)))
    for xi, ax in enumerate(task.axioms):
        body, cons = split(ax.body)
        rules.append(Rule(("x", xi), ax.variables, body, cons, (ax.head,)))
    return rules, complex_effects


def initial_atoms(task: NormalTask) -> set[tuple[str, ...]]:
    """``task``'s initial atoms with the type atoms of its objects."""
    init = set(task.init)
    for tpred, objs in task.objects_by_type.items():
        init.update((tpred, o) for o in objs)
    return init


def ground(task: NormalTask) -> Grounding:
    """Instantiate the reachable part of ``task``: (1) relaxed reachability over the rules of
    its actions, effects and axioms, (2) the reachable fluent atoms become fact ids, (3) the
    fired rules become operators and axiom rules, (4) the goal and init become fact ids."""
    start = time.perf_counter()
    init = initial_atoms(task)
    rules, complex_effects = make_rules(task)
    reach = Reachability(rules, sorted(init), lambda atom: atom in init)  # sorted: same order in every process
    reach.run()
    made = _Instances(task, reach, init)
    goal_pos, goal_neg, unreachable = goal_ids(task.goal, made.is_fluent, init, made.fact_id.get, made.fact_id.get)
    init_mask = 0
    for atom in task.init:
        fid = made.fact_id.get(atom)
        if fid is not None and atom[0] in task.fluent_predicates:
            init_mask |= 1 << fid
    ground_task = GroundTask(
        facts=tuple(atom_name(a[0], a[1:]) for a in made.atoms),
        init=init_mask,
        goal_pos=tuple(sorted(set(goal_pos))),
        goal_neg=tuple(sorted(set(goal_neg))),
        operators=made.operators(complex_effects),
        strata=made.strata(),
    )
    total = sum(len(v) for v in reach.atoms.values())
    return Grounding(ground_task, tuple(unreachable), total, time.perf_counter() - start)


def relaxed_unreachable(task: NormalTask) -> list[str]:
    """The positive goal literals of ``task`` that hold in no state reachable when deletes are
    ignored and every negated condition is taken as true: what no plan can reach, whatever
    the negated conditions say (an over-approximation of what is reachable)."""
    init = initial_atoms(task)
    rules, _ = make_rules(task, negations=False)
    reach = Reachability(rules, sorted(init), lambda atom: atom in init)
    reach.run()
    variable = task.fluent_predicates | task.derived_predicates
    out = []
    for lit in task.goal:
        if lit.negated:
            continue
        if lit.predicate == "=":
            if lit.args[0] != lit.args[1]:
                out.append(atom_name("=", lit.args))
            continue
        atom = (lit.predicate,) + lit.args
        if lit.args not in reach.atoms.get(lit.predicate, ()) and not (lit.predicate not in variable and atom in init):
            out.append(atom_name(lit.predicate, lit.args))
    return out


class _Instances:
    """The fired rules of one reachability run, turned into operators and axiom rules."""

    def __init__(self, task: NormalTask, reach: Reachability, init: set[tuple[str, ...]]) -> None:
        self.task = task
        self.reach = reach
        self.variable_preds = task.fluent_predicates | task.derived_predicates
        self.atoms = sorted((p,) + args for p in self.variable_preds for args in reach.atoms.get(p, ()))
        self.fact_id = {a: i for i, a in enumerate(self.atoms)}

    def is_fluent(self, lit: NormLiteral) -> bool:
        return lit.predicate in self.variable_preds

    def ids(self, lits: tuple[NormLiteral, ...], b: dict[str, str]) -> tuple[list[int], list[int]]:
        """The fluent literals of ``lits`` under ``b`` as (positive, negative) fact ids."""
        pos, neg = [], []
        for lit in lits:
            if lit.predicate == "=" or not self.is_fluent(lit):
                continue
            atom = ground_lit(lit, b)
            fid = self.fact_id.get(atom)
            if lit.negated:
                if fid is not None:
                    neg.append(fid)
            elif fid is None:
                raise AssertionError(f"unreachable precondition {atom} in a reachable instance")
            else:
                pos.append(fid)
        return sorted(set(pos)), sorted(set(neg))

    def operators(self, complex_effects: dict[int, list[int]]) -> tuple[Operator, ...]:
        """One operator per fired action binding (duplicates dropped), in a fixed order."""
        operators, seen = [], set()
        for ai, a in enumerate(self.task.actions):
            nvars = len(a.variables)
            effect_bindings: dict[tuple[str, ...], list[tuple[int, tuple[str, ...]]]] = {}
            for ei in complex_effects.get(ai, ()):
                for values in self.reach.fired[("e", ai, ei)]:
                    effect_bindings.setdefault(values[:nvars], []).append((ei, values))
            for values in sorted(self.reach.fired[("a", ai)]):
                op = self.operator(a, values, sorted(effect_bindings.get(values, ())))
                key = (op.name, op.args, op.pre, op.neg, op.add, op.delete, op.cond)
                if key not in seen:
                    seen.add(key)
                    operators.append(op)
        return tuple(operators)

    def operator(self, a: NormAction, values: tuple[str, ...], effect_bindings: list[tuple[int, tuple[str, ...]]]) -> Operator:
        """Action ``a`` on ``values``, with the fired bindings of its quantified or conditional effects."""
        b = dict(zip(a.variables, values))
        pre, neg = self.ids(a.precondition, b)
        add, delete = set(), set()
        conds = []
        for e in a.effects:
            if e.params or e.condition:
                continue
            fid = self.fact_id.get(ground_lit(e.atom, b))
            if fid is not None:
                (delete if e.delete else add).add(fid)
        for ei, evalues in effect_bindings:
            e = a.effects[ei]
            eb = dict(zip(a.variables + e.params, evalues))
            fid = self.fact_id.get(ground_lit(e.atom, eb))
            if fid is None:
                continue
            cpre, cneg = self.ids(e.condition, eb)
            cpre = [f for f in cpre if f not in pre]
            if not cpre and not cneg:
                (delete if e.delete else add).add(fid)
            else:
                conds.append(CondEffect(tuple(cpre), tuple(cneg), () if e.delete else (fid,),
                                        (fid,) if e.delete else ()))
        cost = action_cost(a.costs, b, self.task.function_values) if self.task.metric else 1.0
        return Operator(a.name, tuple(b[p] for p in a.params), tuple(pre), tuple(neg), tuple(sorted(add)),
                        tuple(sorted(delete)), merge_conditional(conds), cost)

    def strata(self) -> tuple[tuple[AxiomRule, ...], ...]:
        """The fired axiom bindings as rules, by stratum (empty strata dropped)."""
        levels = stratify(self.task)
        strata: list[list[AxiomRule]] = [[] for _ in range(max(levels.values(), default=-1) + 1)]
        seen = set()
        for xi, ax in enumerate(self.task.axioms):
            for values in sorted(self.reach.fired[("x", xi)]):
                b = dict(zip(ax.variables, values))
                pre, neg = self.ids(ax.body, b)
                rule = AxiomRule(self.fact_id[ground_lit(ax.head, b)], tuple(pre), tuple(neg))
                if rule not in seen:
                    seen.add(rule)
                    strata[levels[ax.head.predicate]].append(rule)
        return tuple(tuple(s) for s in strata if s)


def ground_lit(lit: NormLiteral, b: dict[str, str]) -> tuple[str, ...]:
    """``lit``'s atom with its variables replaced by the objects ``b`` gives them."""
    return (lit.predicate,) + tuple(b.get(x, x) for x in lit.args)


def goal_ids(goal: tuple[NormLiteral, ...], is_fluent: Callable[[NormLiteral], bool], statics: Container[tuple[str, ...]],
             positive: Callable[[tuple[str, ...]], int | None], negative: Callable[[tuple[str, ...]], int | None]
             ) -> tuple[list[int], list[int], list[str]]:
    """The goal's fluent atoms as fact ids (``positive``/``negative`` give an atom's id, or None if
    it cannot hold), and the goal literals that cannot hold (static ones are checked here)."""
    goal_pos, goal_neg, unreachable = [], [], []
    for lit in goal:
        atom = (lit.predicate,) + lit.args
        if lit.predicate == "=":
            if (lit.args[0] == lit.args[1]) == lit.negated:
                unreachable.append(atom_name("=", lit.args) if not lit.negated else f"(not {atom_name('=', lit.args)})")
            continue
        if not is_fluent(lit):
            if (atom in statics) == lit.negated:
                unreachable.append(atom_name(lit.predicate, lit.args) if not lit.negated
                                   else f"(not {atom_name(lit.predicate, lit.args)})")
            continue
        fid = negative(atom) if lit.negated else positive(atom)
        if lit.negated:
            if fid is not None:
                goal_neg.append(fid)
        elif fid is None:
            unreachable.append(atom_name(lit.predicate, lit.args))
        else:
            goal_pos.append(fid)
    return goal_pos, goal_neg, unreachable


def merge_conditional(conds: list[CondEffect]) -> tuple[CondEffect, ...]:
    """Join conditional effects that share a condition."""
    merged: dict[tuple, tuple[set[int], set[int]]] = {}
    for c in conds:
        add, delete = merged.setdefault((c.pre, c.neg), (set(), set()))
        add.update(c.add)
        delete.update(c.delete)
    return tuple(CondEffect(pre, neg, tuple(sorted(a)), tuple(sorted(d)))
                 for (pre, neg), (a, d) in sorted(merged.items()))


def action_cost(costs: tuple, b: dict[str, str], values: dict[tuple[str, ...], float]) -> float:
    """The sum of an action's cost terms (numbers and function atoms) under binding ``b``."""
    total = 0.0
    for c in costs:
        if isinstance(c, float):
            total += c
        else:
            key = (c.predicate,) + tuple(b.get(x, x) for x in c.args)
            value = values.get(key)
            if value is None:
                raise MissingValueError(f"no value for {atom_name(key[0], key[1:])} in :init, but a reachable action uses it",
                                c.loc, expected=f"(= {atom_name(key[0], key[1:])} NUMBER) in :init")
            total += value
    return total

"""Delete-relaxation heuristics: h_max, h_add and h_FF, vectorized with numpy.

The relaxed task has one relaxed operator per operator, per conditional
effect and per axiom rule (cost 0); negative conditions are ignored. Costs
are computed by a Bellman-Ford fixpoint in which each round is a few numpy
reductions over all relaxed operators at once. h_FF extracts a relaxed plan
from the h_add best supporters and returns its operators that apply in the
state as preferred operators.
"""
from __future__ import annotations

import math

import numpy as np

from tamp.planners.successors import StateVectors
from tamp.planners.task import GroundTask

INF = math.inf
COST_TYPES = ("normal", "one", "plusone")


class NegatedFacts:
    """Facts that stand for "fact f is false", for every f that some condition needs false.

    For a basic fact the relaxed achievers of its negation are the operators
    that delete it. For a derived fact they are the negated axiom rules: the
    disjunctive normal form of the negation of all its rules' bodies. Where
    that form would be too large, or the fact is defined recursively (the
    negation of a least fixpoint is not a fixpoint), the negation is
    over-approximated as always reachable, which keeps dead-end detection safe.
    """

    MAX_NEGATED_RULES = 64

    def __init__(self, task: GroundTask) -> None:
        n = len(task.facts)
        rules_of: dict[int, list[tuple[tuple[int, ...], tuple[int, ...]]]] = {}
        for stratum in task.strata:
            for r in stratum:
                rules_of.setdefault(r.head, []).append((r.pre, r.neg))
        recursive = recursive_facts(rules_of)
        wanted = set(task.goal_neg)
        for o in task.operators:
            wanted.update(o.neg)
            for ce in o.cond:
                wanted.update(ce.neg)
        for stratum in task.strata:
            for r in stratum:
                wanted.update(r.neg)
        self.index: dict[int, int] = {}
        self.facts: list[int] = []
        self.rules: list[tuple[int, tuple[int, ...]]] = []
        todo = sorted(wanted)
        pending: list[int] = []

        def neg_id(f: int) -> int:
            if f not in self.index:
                self.index[f] = n + len(self.facts)
                self.facts.append(f)
                pending.append(f)
            return self.index[f]

        for f in todo:
            neg_id(f)
        while pending:
            f = pending.pop()
            rules = rules_of.get(f)
            if rules is None:
                continue  # a basic fact: its deleters achieve the negation
            head = self.index[f]
            if any(not pre and not neg for pre, neg in rules):
                continue  # always derived: the negation is unreachable
            size = 1
            for pre, neg in rules:
                size *= len(pre) + len(neg)
            if f in recursive or size > self.MAX_NEGATED_RULES:
                self.rules.append((head, ()))
                continue
            disjuncts: set[frozenset[int]] = {frozenset()}
            for pre, neg in rules:
                choices = [("neg", p) for p in pre] + [("pos", q) for q in neg]
                disjuncts = {d | {neg_id(x) if kind == "neg" else x} for d in disjuncts for kind, x in choices}
            for d in sorted(disjuncts, key=sorted):
                if not any(other < d for other in disjuncts):
                    self.rules.append((head, tuple(sorted(d))))
        self.size = n + len(self.facts)


def recursive_facts(rules_of: dict[int, list[tuple[tuple[int, ...], tuple[int, ...]]]]) -> set[int]:
    """Derived facts on a cycle of positive dependencies (iterative Tarjan SCCs)."""
    graph = {h: sorted({p for pre, _ in rules for p in pre if p in rules_of}) for h, rules in rules_of.items()}
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    result: set[int] = set()
    counter = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on_stack.add(v)
            succ = graph[v]
            if i < len(succ):
                work.append((v, i + 1))
                w = succ[i]
                if w not in index:
                    work.append((w, 0))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in graph[v]:
                    result.update(comp)
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
    return result


class RelaxedHeuristic:
    """Base of h_max / h_add / h_FF; ``combine`` is ``"max"`` or ``"add"``."""

    name = "relaxed"
    combine = "add"

    def __init__(self, task: GroundTask, cost_type: str = "normal", vectors: StateVectors | None = None) -> None:
        if cost_type not in COST_TYPES:
            raise ValueError(f"unknown cost type {cost_type!r}; expected one of {COST_TYPES}")
        self.task = task
        self.task_facts = len(task.facts)
        self.vectors = vectors or StateVectors(len(task.facts))
        pres: list[tuple[int, ...]] = []
        effs: list[tuple[int, ...]] = []
        costs: list[float] = []
        owner: list[int] = []

        def op_cost(c: float) -> float:
            return c if cost_type == "normal" else (1.0 if cost_type == "one" else c + 1.0)

        negated = NegatedFacts(task)
        self.negated = negated
        neg_of = negated.index  # fact -> id of its negation fact
        dummy = negated.size

        def with_neg(pre: tuple[int, ...], neg: tuple[int, ...]) -> tuple[int, ...]:
            return tuple(sorted(set(pre) | {neg_of[f] for f in neg}))

        def effects(add: tuple[int, ...], delete: tuple[int, ...]) -> tuple[int, ...]:
            return tuple(add) + tuple(neg_of[f] for f in delete if f in neg_of)

        for i, o in enumerate(task.operators):
            c = op_cost(o.cost)
            e = effects(o.add, o.delete)
            if e:
                pres.append(with_neg(o.pre, o.neg)); effs.append(e); costs.append(c); owner.append(i)
            for ce in o.cond:
                e = effects(ce.add, ce.delete)
                if e:
                    pres.append(with_neg(tuple(set(o.pre) | set(ce.pre)), tuple(set(o.neg) | set(ce.neg))))
                    effs.append(e); costs.append(c); owner.append(i)
        for stratum in task.strata:
            for r in stratum:
                pres.append(with_neg(r.pre, r.neg)); effs.append((r.head,)); costs.append(0.0); owner.append(-1)
        for head, body in negated.rules:
            pres.append(body); effs.append((head,)); costs.append(0.0); owner.append(-1)
        n = dummy  # facts and negation facts; index ``dummy`` always holds
        self.n = n
        self.pres = pres
        self.owner = owner
        self.op_costs = [op_cost(o.cost) for o in task.operators]
        flat, starts = [], []
        for p in pres:
            starts.append(len(flat))
            flat.extend(p)
            flat.append(n)
        self.flat = np.array(flat, dtype=np.int64)
        self.starts = np.array(starts, dtype=np.int64)
        self.costs = np.array(costs, dtype=np.float64)
        pairs = sorted((f, r) for r, es in enumerate(effs) for f in es)
        self.eff_fact = np.array([f for f, _ in pairs], dtype=np.int64)
        self.eff_op = np.array([r for _, r in pairs], dtype=np.int64)
        if pairs:
            change = np.flatnonzero(np.diff(self.eff_fact)) + 1
            self.group_starts = np.concatenate(([0], change)).astype(np.int64)
        else:
            self.group_starts = np.zeros(0, dtype=np.int64)
        self.group_facts = self.eff_fact[self.group_starts] if pairs else np.zeros(0, dtype=np.int64)
        self.group_sizes = np.diff(np.concatenate((self.group_starts, [len(pairs)]))) if pairs else np.zeros(0, dtype=np.int64)
        self.goal_facts = tuple(task.goal_pos) + tuple(neg_of[f] for f in task.goal_neg)
        self.goal = np.array(self.goal_facts, dtype=np.int64)
        self.neg_base = np.array(negated.facts, dtype=np.int64)
        self.has_ops = len(pres) > 0
        self.reduce = np.maximum.reduceat if self.combine == "max" else np.add.reduceat

    def costs_in(self, state: int) -> tuple[np.ndarray, np.ndarray]:
        """Fact costs (index n is the always-true dummy) and relaxed-operator costs."""
        vec = self.vectors(state)
        base = self.task_facts
        h = np.full(self.n + 1, INF)
        h[:base][vec.astype(bool)] = 0.0
        if len(self.neg_base):
            h[base: self.n][vec[self.neg_base] == 0] = 0.0
        h[self.n] = 0.0
        if not self.has_ops:
            return h, np.zeros(0)
        reduce, flat, starts, costs = self.reduce, self.flat, self.starts, self.costs
        eff_op, group_starts, group_facts = self.eff_op, self.group_starts, self.group_facts
        while True:
            op_costs = reduce(h[flat], starts) + costs
            m = np.minimum.reduceat(op_costs[eff_op], group_starts)
            cur = h[group_facts]
            better = m < cur
            if not better.any():
                return h, op_costs
            h[group_facts[better]] = m[better]

    def value(self, h: np.ndarray) -> float:
        if not len(self.goal):
            return 0.0
        g = h[self.goal]
        return float(g.max() if self.combine == "max" else g.sum())

    def evaluate(self, state: int, preferred: bool = False) -> tuple[float, tuple[int, ...]]:
        h, _ = self.costs_in(state)
        return self.value(h), ()


class HMax(RelaxedHeuristic):
    """h_max: the costliest goal fact in the relaxation (admissible)."""

    name = "hmax"
    combine = "max"


class HAdd(RelaxedHeuristic):
    """h_add: the sum of the goal facts' relaxed costs."""

    name = "hadd"
    combine = "add"


class HFF(RelaxedHeuristic):
    """h_FF: the cost of a relaxed plan built from h_add best supporters; preferred operators."""

    name = "hff"
    combine = "add"

    def evaluate(self, state: int, preferred: bool = False) -> tuple[float, tuple[int, ...]]:
        h, op_costs = self.costs_in(state)
        if self.value(h) == INF:
            return INF, ()
        if not len(self.goal):
            return 0.0, ()
        fact_cost = h.tolist()
        ec = op_costs[self.eff_op]
        best = np.repeat(np.minimum.reduceat(ec, self.group_starts), self.group_sizes)
        idx = np.where(ec <= best, np.arange(len(ec)), len(ec))
        first = np.minimum.reduceat(idx, self.group_starts)
        supporter = dict(zip(self.group_facts.tolist(), self.eff_op[first].tolist()))
        pres, owner, op_costs = self.pres, self.owner, self.op_costs
        marked: set[int] = set()
        ops: set[int] = set()
        pref: list[int] = []
        stack = [f for f in self.goal_facts if fact_cost[f] > 0]
        while stack:
            f = stack.pop()
            if f in marked:
                continue
            marked.add(f)
            r = supporter[f]
            o = owner[r]
            pre = pres[r]
            if o >= 0 and o not in ops:
                ops.add(o)
                if preferred and all(fact_cost[p] == 0 for p in pre):
                    pref.append(o)
            stack.extend(p for p in pre if fact_cost[p] > 0 and p not in marked)
        return float(sum(op_costs[o] for o in ops)), tuple(pref)

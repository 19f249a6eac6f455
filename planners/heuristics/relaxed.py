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


class RelaxedHeuristic:
    """Base of h_max / h_add / h_FF; ``combine`` is ``"max"`` or ``"add"``."""

    name = "relaxed"
    combine = "add"

    def __init__(self, task: GroundTask, cost_type: str = "normal", vectors: StateVectors | None = None) -> None:
        if cost_type not in COST_TYPES:
            raise ValueError(f"unknown cost type {cost_type!r}; expected one of {COST_TYPES}")
        self.task = task
        n = len(task.facts)
        self.n = n
        self.vectors = vectors or StateVectors(n)
        pres: list[tuple[int, ...]] = []
        effs: list[tuple[int, ...]] = []
        costs: list[float] = []
        owner: list[int] = []

        def op_cost(c: float) -> float:
            return c if cost_type == "normal" else (1.0 if cost_type == "one" else c + 1.0)

        for i, o in enumerate(task.operators):
            c = op_cost(o.cost)
            if o.add:
                pres.append(o.pre); effs.append(o.add); costs.append(c); owner.append(i)
            for ce in o.cond:
                if ce.add:
                    pres.append(tuple(sorted(set(o.pre) | set(ce.pre)))); effs.append(ce.add)
                    costs.append(c); owner.append(i)
        for stratum in task.strata:
            for r in stratum:
                pres.append(r.pre); effs.append((r.head,)); costs.append(0.0); owner.append(-1)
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
            self.gstarts = np.concatenate(([0], change)).astype(np.int64)
        else:
            self.gstarts = np.zeros(0, dtype=np.int64)
        self.gfacts = self.eff_fact[self.gstarts] if pairs else np.zeros(0, dtype=np.int64)
        self.gsizes = np.diff(np.concatenate((self.gstarts, [len(pairs)]))) if pairs else np.zeros(0, dtype=np.int64)
        self.goal = np.array(task.goal_pos, dtype=np.int64)
        self.has_ops = len(pres) > 0
        self.reduce = np.maximum.reduceat if self.combine == "max" else np.add.reduceat

    def costs_in(self, state: int) -> tuple[np.ndarray, np.ndarray]:
        """Fact costs (index n is the always-true dummy) and relaxed-operator costs."""
        vec = self.vectors(state)
        h = np.full(self.n + 1, INF)
        h[: self.n][vec.astype(bool)] = 0.0
        h[self.n] = 0.0
        if not self.has_ops:
            return h, np.zeros(0)
        reduce, flat, starts, costs = self.reduce, self.flat, self.starts, self.costs
        eff_op, gstarts, gfacts = self.eff_op, self.gstarts, self.gfacts
        while True:
            rc = reduce(h[flat], starts) + costs
            m = np.minimum.reduceat(rc[eff_op], gstarts)
            cur = h[gfacts]
            better = m < cur
            if not better.any():
                return h, rc
            h[gfacts[better]] = m[better]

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
        h, rc = self.costs_in(state)
        if self.value(h) == INF:
            return INF, ()
        if not len(self.goal):
            return 0.0, ()
        hl = h.tolist()
        ec = rc[self.eff_op]
        best = np.repeat(np.minimum.reduceat(ec, self.gstarts), self.gsizes)
        idx = np.where(ec <= best, np.arange(len(ec)), len(ec))
        first = np.minimum.reduceat(idx, self.gstarts)
        supporter = dict(zip(self.gfacts.tolist(), self.eff_op[first].tolist()))
        pres, owner, op_costs = self.pres, self.owner, self.op_costs
        marked: set[int] = set()
        ops: set[int] = set()
        pref: list[int] = []
        stack = [f for f in self.task.goal_pos if hl[f] > 0]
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
                if preferred and all(hl[p] == 0 for p in pre):
                    pref.append(o)
            stack.extend(p for p in pre if hl[p] > 0 and p not in marked)
        return float(sum(op_costs[o] for o in ops)), tuple(pref)

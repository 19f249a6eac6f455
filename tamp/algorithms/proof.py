"""A proof that no plan exists, while samplers still have outputs to give.

The optimistic closure proves a problem unsolvable only when it is complete: no instance was
left out by the complexity limit. A sampler that never runs out (a pose in a region) keeps
every closure incomplete, so a problem that fails for a finite reason (no grasp fits an
object: the grasp sampler ends with nothing) ran to its time budget. This proof merges the
stand-ins: one per output of each declaration, whatever its inputs (:class:`MergedStandIns`),
so the closure is finite and each value any number of calls could make maps onto one of them
with its facts; every test is assumed true on them. If the goal is unreachable over those facts
even with deletes ignored and every negated condition taken as true, no plan exists. It
assumes what the optimistic algorithms' other proof assumes: a sampler's new output is a new
value (it does not equal a value already known), so it is not used while the goal names a
value (:meth:`~tamp.algorithms.focused.FocusedSolver.may_meet_goal`).
"""
from __future__ import annotations

from tamp.algorithms.optimistic import MergedStandIns, optimistic_closure
from tamp.algorithms.runtime import StreamRuntime
from tamp.algorithms.task import build_problem
from tamp.grounding import normalize
from tamp.grounding.instantiate import relaxed_unreachable


def relaxed_proof(runtime: StreamRuntime, polarity: dict[str, set[bool]]) -> tuple[list[str], bool]:
    """The goal facts no plan can reach, whatever the samplers still give (empty: no proof), and
    whether the merged closure had stand-ins at all."""
    stand_ins = MergedStandIns()
    with runtime.timers.phase("closure"):
        closure = optimistic_closure(runtime, stand_ins, float("inf"), polarity, proof=True)
    with runtime.timers.phase("ground"):
        problem = build_problem(runtime, frozenset(closure.facts), closure.values, stand_ins.origin)
        unreachable = relaxed_unreachable(normalize(runtime.problem.domain, problem))
    return unreachable, bool(stand_ins.origin)


__all__ = ["relaxed_proof"]

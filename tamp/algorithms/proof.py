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

import logging

from tamp.algorithms.optimistic import MergedStandIns, optimistic_closure
from tamp.algorithms.runtime import StreamRuntime, stream_errors
from tamp.algorithms.task import build_problem
from tamp.grounding import normalize
from tamp.grounding.instantiate import relaxed_unreachable
from tamp.pddl.formulas import Atom, walk

log = logging.getLogger("tamp")


def relaxed_proof(runtime: StreamRuntime, polarity: dict[str, set[bool]]) -> tuple[list[str], bool]:
    """The goal facts no plan can reach, whatever the samplers still give (empty: no proof), and
    whether the merged closure had stand-ins at all."""
    stand_ins = MergedStandIns()
    with runtime.timers.phase("closure"):
        closure = optimistic_closure(runtime, stand_ins, float("inf"), polarity, proof=True)
    with runtime.timers.phase("ground"):
        problem = build_problem(runtime, frozenset(closure.facts), closure.values, stand_ins.origin)
        unreachable = relaxed_unreachable(normalize(runtime.problem.domain, problem))
    conditional = runtime.problem.streams.conditional
    if conditional is not None:  # the stream file's names (see tamp.pddl.conditional)
        unreachable = [conditional.plain(u) for u in unreachable]
    return unreachable, bool(stand_ins.origin)


class RelaxedProof:
    """When to try :func:`relaxed_proof` in a solve, and what it proves: tried again only once more
    instances ran out than at the last try, never after a stream raised or gave wild facts (what
    those calls would give is unknown), and no proof while the goal names a value that a sampler
    may yet make (no stand-in equals it)."""

    def __init__(self, runtime: StreamRuntime, polarity: dict[str, set[bool]]) -> None:
        self.runtime, self.polarity = runtime, polarity
        self.exhausted = -1
        self.tries = 0

    def unreachable(self) -> list[str]:
        """The goal facts proven out of reach (empty: nothing proven)."""
        runtime = self.runtime
        exhausted = sum(1 for inst in runtime.instances.values() if inst.exhausted)
        if exhausted == self.exhausted:
            return []
        self.exhausted = exhausted
        if stream_errors(runtime) or any(st.wild_facts for st in runtime.stats.values()):
            return []
        self.tries += 1
        unreachable, merged = relaxed_proof(runtime, self.polarity)
        if unreachable and merged and goal_values(runtime):
            return []
        if unreachable:
            log.info("  proven: %s out of reach whatever the samplers still give", ", ".join(unreachable[:5]))
        return unreachable

    @staticmethod
    def message(unreachable: list[str]) -> str:
        return ("no plan exists: even with every output the streams not yet exhausted could still give, and "
                "with deletes and negated conditions ignored, the goal facts " + ", ".join(unreachable[:5])
                + " cannot be reached")


def goal_values(runtime: StreamRuntime) -> frozenset[str]:
    """The values (not symbols) the goal names: a pose, a conf."""
    table = runtime.table
    return frozenset(a for n in walk(runtime.goal()) if isinstance(n, Atom)
                     for a in n.args if a in table and not table.is_symbol(a))


__all__ = ["RelaxedProof", "goal_values", "relaxed_proof"]

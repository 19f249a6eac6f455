"""A proof that no plan exists, while samplers still have outputs to give.

The optimistic closure proves a problem unsolvable only when it is complete: no instance was
left out by the complexity limit. A sampler that never runs out (a pose in a region) keeps
every closure incomplete, so a problem that fails for a finite reason (no grasp fits an
object: the grasp sampler ends with nothing) ran to its time budget. This proof merges the
stand-ins: one per output of each declaration, whatever its inputs (:class:`MergedStandIns`),
so the closure is finite and each value any number of calls could make maps onto one of them
with its facts; every test is assumed true on them. A sampler's output may also be any value of
the problem's own (in its initial facts or goal: a grid cell, the start pose), unless that would
certify a fact a test answered false (the start pose, tested out of the bin, is no pose a bin
sampler gives). If the goal is unreachable over those facts even with deletes ignored and every
negated condition taken as true, no plan exists. It assumes that a sampler never gives a value
another stream made (it is not used once a stream gave a value known already, nor while the goal
names a value), and the closure is given up past :data:`MAX_FACTS` facts.
"""
from __future__ import annotations

import logging

from tamp.algorithms.calls import ground_atoms
from tamp.algorithms.optimistic import MergedStandIns, ProofValues, optimistic_closure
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
    table = runtime.table
    own = tuple(n for n in table.names() if not table.is_symbol(n) and n not in runtime.made_by)
    values = ProofValues(own, known_false(runtime), MAX_FACTS)
    with runtime.timers.phase("closure"):
        closure = optimistic_closure(runtime, stand_ins, float("inf"), polarity, proof=values)
    if values.overflow:
        log.info("  no relaxed proof: its closure passed %d facts", MAX_FACTS)
        return [], True
    with runtime.timers.phase("ground"):
        problem = build_problem(runtime, frozenset(closure.facts), closure.values, stand_ins.origin)
        unreachable = relaxed_unreachable(normalize(runtime.problem.domain, problem))
    conditional = runtime.problem.streams.conditional
    if conditional is not None:  # the stream file's names (see tamp.pddl.conditional)
        unreachable = [conditional.plain(u) for u in unreachable]
    return unreachable, bool(stand_ins.origin)


#: a proof closure that grows past this many facts is given up (no proof)
MAX_FACTS = 20000


def known_false(runtime: StreamRuntime) -> frozenset:
    """The facts a test that certifies one fact has answered false (a false answer of a test
    that certifies several says only that not all of them hold; a fluent test's, only that it is
    false in that state)."""
    out = set()
    for inst in runtime.instances.values():
        if (inst.kind == "test" and inst.exhausted and not inst.truth and len(inst.decl.certified) == 1
                and inst.context is None):  # a fluent test's answer holds in its state only
            out.update(ground_atoms(inst.decl.certified, dict(zip(inst.decl.inputs, inst.inputs))))
    return frozenset(out)


class RelaxedProof:
    """When to try :func:`relaxed_proof` in a solve, and what it proves: tried again only once twice
    as many instances ran out as at the last try, never after a stream raised or gave wild facts (what
    those calls would give is unknown), nor once a stream gave a value known already (a discrete
    sampler: the proof assumes that new outputs are new values), and no proof while the goal
    names a value that a sampler may yet make (no stand-in equals it)."""

    def __init__(self, runtime: StreamRuntime, polarity: dict[str, set[bool]]) -> None:
        self.runtime, self.polarity = runtime, polarity
        self.next_try = 0  # instances out of outputs needed before the next try
        self.tries = 0

    def unreachable(self) -> list[str]:
        """The goal facts proven out of reach (empty: nothing proven). After a try that proves
        nothing, the next waits until twice as many instances ran out (a roadmap's levels each
        exhaust a few more: one try per level cost the incremental algorithm 60% on PDDLStream's
        ``motion``)."""
        runtime = self.runtime
        exhausted = sum(1 for inst in runtime.instances.values() if inst.exhausted)
        if exhausted < self.next_try:
            return []
        self.next_try = max(exhausted + 1, 2 * exhausted)
        if stream_errors(runtime) or any(st.wild_facts for st in runtime.stats.values()) or runtime.repeated_outputs:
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

"""Optimistic evaluation: stand-in outputs for stream instances, without calling them.

For every instance whose domain holds over the real and optimistic facts and
whose complexity is within the current limit, each output gets a stand-in
object (the same name for the same instance every time) and the instance's
certified facts are assumed. Tests not yet evaluated are assumed to answer
helpfully (true where conditions use their facts positively, false where they
use them under a negation); cost functions on stand-ins are assumed 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from tamp.algorithms.matching import FactIndex, GroundFact, bindings
from tamp.algorithms.calls import ground_atoms
from tamp.algorithms.runtime import Decl, StreamRuntime
from tamp.pddl.stream_parser import FunctionDecl, PredicateDecl, StreamDecl

StandIn = tuple[str, tuple[str, ...], int]  # (declaration, inputs, output index)


@dataclass
class StandIns:
    """Stable names for stand-in objects, shared by all closures of one solve."""

    names: dict[StandIn, str] = field(default_factory=dict)
    origin: dict[str, StandIn] = field(default_factory=dict)

    def name(self, key: StandIn) -> str:
        found = self.names.get(key)
        if found is None:
            found = f"@{len(self.names)}"
            self.names[key] = found
            self.origin[found] = key
        return found

    def is_stand_in(self, name: str) -> bool:
        return name in self.origin


@dataclass
class Closure:
    """The optimistic facts and function values, and whether the limit cut anything off."""

    facts: set[GroundFact]
    values: dict[tuple[str, ...], float]
    pruned: bool
    test_origin: dict[GroundFact, tuple[str, tuple[str, ...]]]
    incomplete: bool = False
    """Some tests on stand-ins were not assumed (the sampler of their input certifies the same
    predicate): then an empty closure proves nothing."""


def optimistic_closure(runtime: StreamRuntime, stand_ins: StandIns, limit: int,
                       polarity: dict[str, set[bool]], shallow: bool = False) -> Closure:
    """All optimistic facts reachable within complexity ``limit``; ``shallow``: only of samplers
    whose inputs are all real (one call away from the values known), tests on any."""
    index = FactIndex()
    for f in runtime.facts:
        index.add(f)
    facts: set[GroundFact] = set()
    values: dict[tuple[str, ...], float] = {}
    complexity: dict[str, int] = {}
    done: set[tuple[str, tuple[str, ...]]] = set()
    test_origin: dict[GroundFact, tuple[str, tuple[str, ...]]] = {}
    pruned = False
    incomplete = False

    def level(name: str) -> int:
        return complexity.get(name, runtime.complexity.get(name, 0))

    # tests used only negated are never assumed (negated.py): not even enumerated
    decls: list[Decl] = [d for d in runtime.decls if not (
        isinstance(d, StreamDecl) and d.is_test and runtime.negated
        and all(a.predicate in runtime.negated for a in d.certified))]
    # what each sampler certifies about its outputs: a test of the same predicate on such a
    # stand-in is not assumed (the sampler says where its outputs lie; others would need luck)
    certifies = {d.name: {a.predicate for a in d.certified} for d in decls if isinstance(d, StreamDecl) and d.outputs}
    delta: FactIndex | None = None  # facts new since the previous pass (None: the first pass)
    changed = True
    while changed:
        changed = False
        fresh = FactIndex()
        for decl in decls:
            for b in list(_new_bindings(decl.domain, index, delta)):
                for full in runtime.typed_completions(decl.params, decl.param_types, b):
                    inputs = tuple(full[p] for p in decl.params)
                    key = (decl.name, inputs)
                    if key in done:
                        continue
                    real = runtime.instances.get(key)
                    if real is not None and real.exhausted:
                        done.add(key)
                        continue  # evaluated, or out of outputs: its real facts are known already
                    backoff = real.calls + real.penalty if real is not None else runtime.fluent_backoff(key)
                    if real is None or not real.calls:
                        backoff += runtime.blame.backoff(decl.name, inputs)
                    c = max((level(n) for n in inputs), default=0) + 1 + backoff
                    creates_objects = isinstance(decl, StreamDecl) and bool(decl.outputs)
                    if creates_objects and (c > limit or shallow and any(map(stand_ins.is_stand_in, inputs))):
                        pruned = True  # only new objects are limited; tests and costs follow them
                        continue
                    if isinstance(decl, StreamDecl) and decl.is_test and runtime.negated and all(
                            a.predicate in runtime.negated for a in decl.certified):
                        done.add(key)  # used only negated: unevaluated answers are helpful with no facts
                        continue
                    if isinstance(decl, StreamDecl) and decl.is_test and any(
                            stand_ins.is_stand_in(x) and certifies.get(stand_ins.origin[x][0], set())
                            & {a.predicate for a in decl.certified} for x in inputs):
                        done.add(key)
                        incomplete = True  # not assumed: a plan needing this answer is not in the closure
                        continue
                    done.add(key)
                    changed = True
                    new = assume(decl, inputs, full, stand_ins, polarity, values)
                    for name in new[1]:
                        complexity[name] = c
                    for f in new[0]:
                        if index.add(f):
                            fresh.add(f)
                            facts.add(f)
                            if not new[1]:
                                test_origin[f] = key
        delta = fresh
    return Closure(facts, values, pruned, test_origin, incomplete)


def _new_bindings(atoms, index: FactIndex, delta: FactIndex | None):
    """Bindings of ``atoms`` in ``index``; after the first pass only those using a fact of ``delta``
    (semi-naive evaluation: the others were seen in an earlier pass)."""
    if delta is None or not atoms:
        yield from (bindings(atoms, index) if delta is None else ())
        return
    for i, atom in enumerate(atoms):
        if atom.predicate not in delta.by_pred:
            continue
        rest = list(atoms[:i]) + list(atoms[i + 1:])
        for b in bindings([atom], delta):
            yield from bindings(rest, index, b)


def assume(decl: Decl, inputs: tuple[str, ...], b: dict[str, str], stand_ins: StandIns,
           polarity: dict[str, set[bool]], values: dict[tuple[str, ...], float]) -> tuple[list[GroundFact], list[str]]:
    """The optimistic facts of one instance, and the stand-ins it creates."""
    if isinstance(decl, FunctionDecl):
        values[(decl.name,) + inputs] = 0.0
        return [], []
    if isinstance(decl, PredicateDecl):
        return ([(decl.name,) + inputs] if helpful_true(decl.name, polarity) else []), []
    if decl.is_test:
        certified = ground_atoms(decl.certified, b)
        return [f for f in certified if helpful_true(f[0], polarity)], []
    outs = [stand_ins.name((decl.name, inputs, i)) for i in range(len(decl.outputs))]
    full = dict(b) | dict(zip(decl.outputs, outs))
    return ground_atoms(decl.certified, full), outs


def helpful_true(predicate: str, polarity: dict[str, set[bool]]) -> bool:
    """Assume a test fact true unless conditions only use it negated."""
    signs = polarity.get(predicate, {True})
    return True in signs or not signs

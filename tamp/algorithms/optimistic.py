"""Optimistic evaluation: stand-in outputs for stream instances, without calling them.

For every instance whose domain holds over the real and optimistic facts and
whose complexity is within the current limit, each output gets a stand-in
object (the same name for the same instance every time; shared by the
instances of a chain of samplers that differ only in the chain's stand-ins, or in every input
of the kinds a sampler makes, see :class:`StandIns`) and the instance's certified facts are
assumed. Tests not yet evaluated are assumed to answer helpfully (true where conditions use their facts positively, false where they
use them under a negation); cost functions on stand-ins are assumed 0.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field

from tamp.algorithms.blame import worst
from tamp.algorithms.matching import FactIndex, GroundFact, Skip, new_bindings
from tamp.algorithms.calls import ground_atoms
from tamp.algorithms.runtime import Decl, StreamRuntime
from tamp.pddl.stream_parser import FunctionDecl, PredicateDecl, StreamDecl

StandIn = tuple[str, tuple[str, ...], int]  # (declaration, inputs, output index)


@dataclass
class StandIns:
    """Stable names for stand-in objects, shared by all closures of one solve.

    Each instance output gets its own stand-in, except along a chain of samplers that feed
    themselves (see :func:`chained_samplers`: a block's pose sampled on another block's pose):
    there an instance with a stand-in of its own chain among its inputs shares its outputs with
    every instance of the same sampler that differs from it only in such inputs. A stand-in per
    instance grew the optimistic task by the number of supports at every link of the chain
    (stacker's five-block ``reverse``: 32,795 operators at limit 4, none of them a plan); shared,
    a chain grows by one stand-in per combination of its real inputs. PDDLStream shares the
    outputs of every sampler by default (``PartialInputs(unique=False)``); tamp shares only
    along chains, where the number of stand-ins would otherwise grow without bound.

    A sampler whose outputs are values of two or more kinds that it takes again as inputs
    (:func:`paired_positions`: a fill makes a tank level and a pump stock, and takes a level and
    a stock) pairs every stand-in of one kind with every one of the other, and each pair with its
    own summaries is a stand-in again: on PDDLStream's ``cashpoint`` a closure reached 866,745
    facts, and on ``tests/corpus/refuel`` (in its style) one did not end in 30 s. Such a sampler
    shares its outputs with every instance that differs from it only in the inputs at those
    positions, real values or stand-ins: one stand-in per output and combination of its other
    inputs (an amount poured), as PDDLStream's default. Every other chained sampler keeps the rule above: sharing so at every input a chain
    makes, PDDLStream's rmmp (a mode from a mode) had a single mode stand-in and no plan (0 of 10
    seeds at 60 s, 10 of 10 with the rule above), and its kitchen (a push from two poses of a
    block) made 22% more calls.
    """

    names: dict[StandIn, str] = field(default_factory=dict)
    origin: dict[str, StandIn] = field(default_factory=dict)
    """Per stand-in, the instance output it was first made for (its inputs were all made before it)."""
    keys: dict[str, list[StandIn]] = field(default_factory=dict)
    """Per shared stand-in, every instance output it stands for, the first one first."""
    chained: dict[str, frozenset[str]] | None = None
    """Per sampler on a chain, the samplers of its chain (None: not worked out yet)."""
    paired: dict[str, frozenset[int]] = field(default_factory=dict)
    """Per sampler that makes values of two or more kinds it takes, the positions of those inputs
    (see :func:`paired_positions`)."""
    assumed: dict[tuple[str, tuple[str, ...]], tuple[list[GroundFact], list[str]]] = field(default_factory=dict)
    """The facts and stand-ins of each stream instance assumed so far (the same every time)."""
    functions: dict[str, "FunctionValues"] = field(default_factory=dict)
    """Per cost function, the optimistic values found by the closures so far (see :class:`FunctionValues`)."""

    def name(self, key: StandIn) -> str:
        found = self.names.get(key)
        if found is None:
            shared = self.shared_key(key)
            if shared is not None:
                found = self.names.get(shared)
                if found is not None:
                    self.names[key] = found
                    self.keys[found].append(key)
                    return found
            found = f"@{len(self.origin)}"
            self.names[key] = found
            self.origin[found] = key
            if shared is not None:
                self.names[shared] = found
                self.keys[found] = [key]
        return found

    def shared_key(self, key: StandIn) -> StandIn | None:
        """The key of the stand-in ``key`` shares (its inputs made along its own chain as ``*``),
        or None if it has one of its own."""
        group = self.chained.get(key[0]) if self.chained else None
        if not group:
            return None
        spots = self.paired.get(key[0])
        if spots:  # every input of the kinds it makes, whatever it is
            inputs = tuple(["*" if i in spots else x for i, x in enumerate(key[1])])
        else:
            origin = self.origin
            inputs = tuple([self._summary(origin[x]) if x in origin and origin[x][0] in group else x
                            for x in key[1]])
        return (key[0], inputs, key[2]) if inputs != key[1] else None

    def _summary(self, key: StandIn) -> str:
        """A chained stand-in as a shared key remembers it: the instance it was made by, with
        the stand-ins among its inputs left out (a pose on c on b, whichever pose b has)."""
        inputs = ",".join("*" if x in self.origin else x for x in key[1])
        return f"*{key[0]}({inputs})"

    def is_stand_in(self, name: str) -> bool:
        return name in self.origin


@dataclass
class FunctionValues:
    """The optimistic values (0) of one cost function, kept across the closures of a solve.

    A function on stand-ins costs 0 wherever its domain holds. Enumerating its domain in every
    closure cost most of the closure: ``(Distance ?q1 ?q2)`` over ``(Conf ?q1) (Conf ?q2)`` is
    every pair of configurations, 22,000 per closure late in a random-layout solve. The value of
    such a key never changes, and a value whose domain does not hold in a closure is never looked
    up (it makes no fact), so the keys are enumerated once, over the domain facts each closure
    adds to those seen before (semi-naive, as within a closure). Keys over real objects only are
    remembered while their instance is not evaluated: they get 0 in a closure only while it is not.
    """

    seen: FactIndex = field(default_factory=FactIndex)
    values: dict[tuple[str, ...], float] = field(default_factory=dict)
    real: dict[tuple[str, ...], tuple[str, ...]] = field(default_factory=dict)
    """Keys over real objects (head and inputs) whose instance was not exhausted when found -> inputs."""

    def update(self, decl: FunctionDecl, index: FactIndex, is_stand_in) -> None:
        """Add the keys whose domain holds over ``index`` and was not seen before."""
        delta = FactIndex()
        for predicate in dict.fromkeys(a.predicate for a in decl.domain):
            for fact in index.by_pred.get(predicate, ()):
                if fact not in self.seen:
                    delta.add(fact)
        first = not len(self.seen)
        if not first and not len(delta):
            return
        for fact in delta:
            self.seen.add(fact)
        name, params = decl.name, decl.params
        if _independent(decl.domain):
            found = _product_inputs(decl.domain, params, self.seen, None if first else delta)
        else:
            found = (tuple([b[p] for p in params]) for b in new_bindings(decl.domain, self.seen,
                                                                          None if first else delta))
        values, real = self.values, self.real
        for inputs in found:
            if any(map(is_stand_in, inputs)):
                values[(name,) + inputs] = 0.0
            else:
                real[(name,) + inputs] = inputs


def _independent(atoms) -> bool:
    """Whether ``atoms`` share no variable and each has distinct variables only (no constant,
    no repeat): their bindings are the product of each atom's facts, as ``(Conf ?q1) (Conf ?q2)``."""
    seen: set[str] = set()
    for a in atoms:
        if not all(x.startswith("?") for x in a.args) or len(set(a.args)) != len(a.args) or seen & set(a.args):
            return False
        seen |= set(a.args)
    return bool(atoms)


def _product_inputs(atoms, params, index: FactIndex, delta: FactIndex | None, keep=None, dropped=None):
    """The inputs (values of ``params``) of :func:`new_bindings` over :func:`_independent`
    ``atoms``, in the same order, made as a product of each atom's facts: on a random layout the
    bindings of ``(Distance ?q1 ?q2)``, a million after a shallow closure, took 7 of a solve's 37 s.

    With ``keep`` (a test on a fact), only facts it keeps take part, in the same order; a fact it
    drops that would have made some inputs is recorded by setting ``dropped[0]`` true."""
    where = {}
    for i, a in enumerate(atoms):
        for pos, x in enumerate(a.args, 1):
            where[x] = (i, pos)
    spots = [where[p] for p in params]

    def facts(source: FactIndex, atom) -> list[GroundFact]:
        size = len(atom.args) + 1
        return [f for f in source.by_pred.get(atom.predicate, ()) if len(f) == size]

    if keep is not None:
        unfiltered = facts

        def facts(source: FactIndex, atom) -> list[GroundFact]:  # noqa: F811  (the same, filtered)
            return [f for f in unfiltered(source, atom) if keep(f)]

        if dropped is not None and not dropped[0]:
            # did the filter leave out an input that the product would have made? (over every
            # fact seen: an over-estimate after the first pass, which only makes a closure say
            # it was cut off, never that it was complete)
            full = [unfiltered(index, a) for a in atoms]
            if all(full) and any(len(facts(index, a)) < len(fs) for a, fs in zip(atoms, full)):
                dropped[0] = True

    if delta is None:
        lists = [facts(index, a) for a in atoms]
        for combo in itertools.product(*lists):
            yield tuple([combo[k][pos] for k, pos in spots])
        return
    for i, atom in enumerate(atoms):
        if atom.predicate not in delta.by_pred:
            continue
        # as new_bindings: the new facts of atom i outermost, the other atoms in their order;
        # an earlier atom with a new fact took those bindings already
        order = [i] + [j for j in range(len(atoms)) if j != i]
        lists = []
        for j in order:
            other = atoms[j]
            if j == i:
                lists.append(facts(delta, other))
            elif j < i and other.predicate in delta.by_pred:
                lists.append([f for f in facts(index, other) if f not in delta.all])
            else:
                lists.append(facts(index, other))
        slot = {j: n for n, j in enumerate(order)}
        at = [(slot[k], pos) for k, pos in spots]
        for combo in itertools.product(*lists):
            yield tuple([combo[n][pos] for n, pos in at])


def _enumerated_once(decl: Decl) -> bool:
    """A cost function whose values :class:`FunctionValues` keeps: untyped, every parameter in its domain."""
    if not isinstance(decl, FunctionDecl) or any(t != ("object",) for t in decl.param_types):
        return False
    bound = {x for a in decl.domain for x in a.args}
    return all(p in bound for p in decl.params)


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


def chained_samplers(decls) -> dict[str, frozenset[str]]:
    """The samplers that feed themselves, each with the samplers of its chain: a sampler feeds
    another when a predicate it certifies is in the other's :domain (stacker's ``s-stack``, a
    pose on a pose; PDDLStream's kitchen ``sample-push``, a pose pushed from a pose); a chain is
    a cycle of such feeds."""
    samplers = [d for d in decls if isinstance(d, StreamDecl) and d.outputs]
    feeds = {d.name: {e.name for e in samplers
                      if {a.predicate for a in d.certified} & {a.predicate for a in e.domain}}
             for d in samplers}
    reach: dict[str, set[str]] = {}
    for d in samplers:
        seen: set[str] = set()
        todo = list(feeds[d.name])
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                todo += feeds[n]
        reach[d.name] = seen
    return {n: frozenset(m for m in seen if n in reach[m]) for n, seen in reach.items() if n in seen}


def paired_positions(decls, chained: dict[str, frozenset[str]]) -> dict[str, frozenset[int]]:
    """The chained samplers whose outputs are values of two or more kinds that they take again,
    each with the positions of those inputs: an input at the place of an output in a fact the
    sampler certifies, the facts of two or more predicates (refuel's ``pour`` certifies ``(Level
    ?l2)`` and ``(Stock ?s2)`` and takes ``(Level ?l1)`` and ``(Stock ?s1)``: positions 1 and 2;
    stacker's ``s-stack`` makes and takes poses only, and is not listed)."""
    by_name = {d.name: d for d in decls}
    out = {}
    for name in chained:
        decl = by_name[name]
        made = {(a.predicate, k) for a in decl.certified for k, x in enumerate(a.args) if x in decl.outputs}
        kinds: dict[str, set[str]] = {}
        for a in decl.domain:
            for k, x in enumerate(a.args):
                if (a.predicate, k) in made and x in decl.inputs:
                    kinds.setdefault(x, set()).add(a.predicate)
        if len({p for ps in kinds.values() for p in ps}) >= 2:
            out[name] = frozenset(i for i, p in enumerate(decl.inputs) if p in kinds)
    return out


class MergedStandIns(StandIns):
    """One stand-in per output of each declaration, whatever its inputs: a closure over them is
    finite and covers every value any number of calls could make (see :func:`relaxed_proof`)."""

    def __init__(self) -> None:
        super().__init__(chained={})

    def name(self, key: StandIn) -> str:
        return super().name((key[0], (), key[2]))


@dataclass
class ProofValues:
    """What a proof closure (see :func:`tamp.algorithms.proof.relaxed_proof`) lets a sampler's
    output be besides its stand-in: any value of the problem's own (in its initial facts or
    goal; not made by a stream), unless that gives a fact a test has answered false."""

    values: tuple[str, ...]
    false: frozenset[GroundFact]
    max_facts: int
    overflow: bool = False

    def variants(self, facts: list[GroundFact], outs: list[str]) -> list[GroundFact]:
        """``facts`` with each combination of the stand-ins ``outs`` replaced by problem values."""
        out: list[GroundFact] = []
        for combo in itertools.product(*[[o, *self.values] for o in outs]):
            if all(c == o for c, o in zip(combo, outs)):
                continue
            swap = {o: c for o, c in zip(outs, combo) if c != o}
            new = [tuple(swap.get(x, x) for x in f) for f in facts]
            if not any(f in self.false for f in new):
                out.extend(new)
        return out


def optimistic_closure(runtime: StreamRuntime, stand_ins: StandIns, limit: float,
                       polarity: dict[str, set[bool]], shallow: bool = False,
                       proof: ProofValues | None = None) -> Closure:
    """All optimistic facts reachable within complexity ``limit``; ``shallow``: only of samplers
    whose inputs are all real (one call away from the values known), tests on any. ``proof``
    (with :class:`MergedStandIns` and no limit): every test assumed true wherever its domain
    holds, no cost function evaluated, each sampler's outputs also taken as each of the
    :class:`ProofValues` (see :func:`tamp.algorithms.proof.relaxed_proof`)."""
    if stand_ins.chained is None:
        stand_ins.chained = chained_samplers(runtime.decls)
        stand_ins.paired = paired_positions(runtime.decls, stand_ins.chained)
    index = runtime.facts.copy()
    facts: set[GroundFact] = set()
    values: dict[tuple[str, ...], float] = {}
    levels: dict[str, int] = dict(runtime.complexity)  # each object's complexity, stand-ins' in this closure
    high = {x for x, level in levels.items() if level >= limit}  # a sampler on one of these is over the limit
    done: set[tuple[str, tuple[str, ...]]] = set()
    test_origin: dict[GroundFact, tuple[str, tuple[str, ...]]] = {}
    pruned = False
    incomplete = False
    shared = False  # a stand-in shared along a chain: an empty closure proves nothing

    # tests used only negated are never assumed (negated.py): not even enumerated
    decls: list[Decl] = [d for d in runtime.decls if not (
        isinstance(d, StreamDecl) and d.is_test and runtime.negated
        and all(a.predicate in runtime.negated for a in d.certified))]
    if proof is not None:  # costs do not matter to what can be reached
        decls = [d for d in decls if not isinstance(d, FunctionDecl)]
    once = [d for d in decls if _enumerated_once(d)]
    decls = [d for d in decls if d not in once]
    # what each sampler certifies about its outputs: a test of the same predicate on such a
    # stand-in is not assumed (the sampler says where its outputs lie; others would need luck)
    certifies = {d.name: {a.predicate for a in d.certified} for d in decls if isinstance(d, StreamDecl) and d.outputs}
    # per declaration, once: does it make objects, and which predicates does a test certify
    makes = {d.name: isinstance(d, StreamDecl) and bool(d.outputs) for d in decls}
    tested = {d.name: {a.predicate for a in d.certified} for d in decls
              if isinstance(d, StreamDecl) and d.is_test}
    # untyped: each binding is its own only completion (runtime.typed_completions returns [b])
    untyped_decls = {d.name: all(t == ("object",) for t in d.param_types) for d in decls}
    # untyped, over independent domain atoms binding exactly its inputs ((Conf ?q1) (Conf ?q2)):
    # its inputs are made as a product of each atom's facts, in the generic join's order, without
    # a binding dict per pair (on a cupboard solve, 1.7 million such pairs in 72 closures)
    product = {d.name for d in decls if untyped_decls[d.name] and _independent(d.domain)
               and {x for a in d.domain for x in a.args} == set(d.params)}
    instances, is_stand_in, origin = runtime.instances, stand_ins.is_stand_in, stand_ins.origin
    blamed, any_fluent_failure = runtime.blame.counts, bool(runtime.fluent_failures)
    assumed = stand_ins.assumed
    delta: FactIndex | None = None  # facts new since the previous pass (None: the first pass)
    # shallow: a sampler's inputs must all be real, so its domain is matched against the facts
    # over real objects only (in the same order: the same bindings as matching every fact and
    # passing over those with a stand-in, without enumerating them; on a random layout a shallow
    # closure met 2.4 million such bindings, every pair of IK stand-in confs, in 7.5 s)
    real_index = runtime.facts.copy() if shallow else None
    real_delta: FactIndex | None = None
    changed = True
    while changed:
        changed = False
        fresh = FactIndex()
        real_fresh = FactIndex()
        for decl in decls:
            name, params = decl.name, decl.params
            creates_objects, test_preds = makes[name], tested.get(name)
            types = decl.param_types
            untyped = untyped_decls[name]
            blamed_here = blamed.get(name)
            if shallow and creates_objects:
                assert real_index is not None
                source, since = real_index, real_delta
            else:
                source, since = index, delta
            matched: list[tuple[tuple[str, ...], dict[str, str] | None]]
            if name in product:  # the binding of each, made only for an instance it assumes
                # a sampler's inputs at the limit already give it a complexity over the limit
                # (its backoff only adds): facts on such objects are left out of its product
                # (on a cupboard solve, most of a million pairs of configurations per search)
                keep = None
                if creates_objects:
                    def keep(f, _levels=levels, _limit=limit):
                        for x in f[1:]:
                            if _levels.get(x, 0) >= _limit:
                                return False
                        return True
                dropped = [False]
                matched = [(inputs, None) for inputs in
                           _product_inputs(decl.domain, params, source, since, keep, dropped)]
                pruned = pruned or dropped[0]
            else:
                skip = None
                if creates_objects and high:
                    # a sampler on an object at the limit is over it: such bindings are not made
                    # (PDDLStream's-style typed domains met them by the million: rooms `across`,
                    # 936,313 of 966,812 candidates in one solve), only noted as left out
                    def accept(b, _name=name, _params=params, _types=types, _untyped=untyped):
                        for full in ((b,) if _untyped else runtime.typed_completions(_params, _types, b)):
                            key = (_name, tuple([full[p] for p in _params]))
                            real = instances.get(key)
                            if key not in done and (real is None or not real.exhausted):
                                return True
                        return False
                    skip = Skip(high, accept)
                matched = [(tuple([full[p] for p in params]), full) for b in list(new_bindings(decl.domain, source, since, skip))
                           for full in ((b,) if untyped else runtime.typed_completions(params, types, b))]
                if skip is not None and skip.hit:
                    pruned = True
            for inputs, full in matched:
                key = (name, inputs)
                if key in done:
                    continue
                real = instances.get(key)
                if real is not None and real.exhausted:
                    done.add(key)
                    continue  # evaluated, or out of outputs: its real facts are known already
                if creates_objects:  # only new objects are limited; tests and costs follow them
                    if real is not None:
                        backoff = real.calls + real.penalty
                    else:
                        backoff = runtime.fluent_backoff(key) if any_fluent_failure else 0
                    if (real is None or not real.calls) and blamed_here:  # runtime.blame.backoff
                        backoff += worst(blamed_here, inputs)
                    c = max([levels.get(n, 0) for n in inputs], default=0) + 1 + backoff
                    if c > limit or shallow and any(map(is_stand_in, inputs)):
                        pruned = True
                        continue
                elif test_preds is not None and proof is None and any(
                        is_stand_in(x) and certifies.get(origin[x][0], set()) & test_preds for x in inputs):
                    done.add(key)
                    incomplete = True  # not assumed: a plan needing this answer is not in the closure
                    continue
                done.add(key)
                changed = True
                if creates_objects or test_preds is not None:
                    new = assumed.get(key)
                    if new is None:
                        new = assumed[key] = assume(decl, inputs, full or dict(zip(params, inputs)),
                                                    stand_ins, polarity, values)
                else:  # a function writes its stand-in value into this closure's `values`
                    new = assume(decl, inputs, full or dict(zip(params, inputs)), stand_ins, polarity, values)
                for out in new[1]:
                    if out in stand_ins.keys:  # shared along a chain: its least complexity here
                        shared = True
                        if levels.get(out, c) < c:
                            continue
                        if c < limit:
                            high.discard(out)
                    levels[out] = c
                    if c >= limit:
                        high.add(out)
                made = new[0]
                if proof is not None and new[1]:
                    made = made + proof.variants(new[0], new[1])
                    if len(facts) + len(made) > proof.max_facts:
                        proof.overflow = True
                        return Closure(facts, values, True, test_origin, True)
                for f in made:
                    if index.add(f):
                        fresh.add(f)
                        facts.add(f)
                        if not new[1]:
                            test_origin[f] = key
                        if real_index is not None and not any(map(is_stand_in, f[1:])):
                            real_index.add(f)
                            real_fresh.add(f)
        delta = fresh
        real_delta = real_fresh
    for decl in once:  # their values, after the facts (a function makes none)
        memo = stand_ins.functions.setdefault(decl.name, FunctionValues())
        memo.update(decl, index, is_stand_in)
        values.update(memo.values)
        for key, inputs in list(memo.real.items()):
            real = instances.get((decl.name, inputs))
            if real is not None and real.exhausted:
                del memo.real[key]  # evaluated: its real value is known
            else:
                values[key] = 0.0
    # a shallow closure leaves out every sampler on a stand-in: it never proves anything
    return Closure(facts, values, pruned or (shallow and bool(stand_ins.origin)), test_origin, incomplete or shared)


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

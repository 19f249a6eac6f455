"""Stream plans (skeletons) of optimistic plans, and the adaptive algorithm's queue of them.

An optimistic plan uses stand-ins for stream outputs; its *skeleton* is the stream
instances that create those stand-ins (inputs before outputs), the tests the plan assumed
true, and how far the skeleton is bound to real values. :func:`skeleton_of` extracts one;
:class:`SkeletonQueue` holds the skeletons the adaptive algorithm alternates between.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Iterator

from tamp.algorithms.calls import ground_atoms
from tamp.algorithms.task import relied_atoms
from tamp.planners.task import Operator

if TYPE_CHECKING:  # pragma: no cover
    from tamp.algorithms.focused import Optimistic

Step = tuple[str, tuple[str, ...]]  # (declaration name, inputs: real objects and stand-ins)


@dataclass
class Skeleton:
    """A candidate plan's stream plan and how far it is bound to real values."""

    key: tuple
    steps: list[Step]                       # stream instances creating the stand-ins, dependency order
    tests: list[Step] = field(default_factory=list)  # tests the plan (or a step's :domain) assumed true
    binding: dict[str, str] = field(default_factory=dict)  # stand-in -> real object
    attempts: int = 0
    allowance: int = 0  # binding attempts granted so far (grows with every optimistic search)
    created: int = 0
    failures: dict[str, int] = field(default_factory=dict)  # reason -> how often a binding failed for it
    ops: tuple[Operator, ...] = ()  # the optimistic plan (fluent streams are bound in its states)
    fluent_steps: frozenset[Step] = frozenset()  # steps of streams with :fluents
    # step or test -> the other steps whose assumed facts its :domain needs (see certifier_needs)
    certifiers: dict[Step, set[Step]] = field(default_factory=dict)
    fluent_instances: dict[Step, Any] = field(default_factory=dict)  # bound fluent step -> its instance
    used: dict[tuple, int] = field(default_factory=dict)  # (stream, real inputs, state) -> its outputs tried here
    # kept across resets: (stream, real inputs, state) -> (the index where taking its outputs again
    # goes on, the solve's stream calls then, the rounds since with none), and the (step, output)
    # pairs this skeleton bound
    wrapped: dict[tuple, tuple[int, int, int]] = field(default_factory=dict)
    tried: set[tuple] = field(default_factory=set)

    def reset(self) -> None:
        """Forget every bound value (the next attempt samples afresh)."""
        self.binding.clear()
        self.fluent_instances.clear()
        self.used.clear()

    def local_facts(self) -> set[tuple[str, ...]]:
        """The facts the bound fluent-stream instances certified: valid in this plan's states only."""
        return {f for inst in self.fluent_instances.values() for f in inst.local}

    def describe(self) -> str:
        """The stream plan, one instance after another (tests after the samplers)."""
        parts = [f"{d}({', '.join(i)})" for d, i in self.steps] + [f"{d}?({', '.join(i)})" for d, i in self.tests]
        return " ".join(parts) or "(no streams)"


def skeleton_of(state: "Optimistic", ops: tuple[Operator, ...], closure: Any, problem: Any) -> Skeleton | None:
    """The stream plan of an optimistic plan: the creators of the stand-ins it uses (inputs before
    outputs) and the unevaluated tests it assumed true, including the tests that only a step's
    :domain needs; None if it relies on real facts only."""
    stand_ins = state.stand_ins
    with state.runtime.timers.phase("validate"):
        relied = relied_atoms(state.problem.domain, problem, ops)
    needed: list[str] = []
    for o in ops:
        needed += [a for a in o.args if stand_ins.is_stand_in(a)]
    creator = Creators(stand_ins, ops, relied)
    used = ancestors(state, needed, creator)
    tests: list[Step] = []
    for atom, value in relied.items():
        if value and atom in closure.facts:
            # stand-ins that only an existential's failed candidates mention (another object's
            # hypothetical pose, say) are not part of the plan: do not sample them
            extra = [a for a in atom[1:] if stand_ins.is_stand_in(a) and a not in used]
            if extra and used:
                continue
            needed += extra
            origin = closure.test_origin.get(atom)
            if origin is not None and origin not in tests:
                tests.append(origin)
        elif not value and atom[0] in state.negated_tests:
            # the plan relies on a compiled negated test not having come back false
            if any(stand_ins.is_stand_in(a) and a not in used for a in atom[1:]):
                continue
            for origin in state.negated_origins(atom):
                if origin not in tests:
                    tests.append(origin)
    if not needed and not tests:
        return None
    steps: list[Step] = []
    seen: set[Step] = set()

    def visit(name: str) -> None:
        decl, inputs = creator(name)
        if (decl, inputs) in seen:
            return
        for x in inputs:
            if stand_ins.is_stand_in(x):
                visit(x)
        seen.add((decl, inputs))
        steps.append((decl, inputs))
        require_domain(decl, inputs)

    def require_domain(decl_name: str, inputs: tuple[str, ...]) -> None:
        """Plan for the instance's :domain facts that only an assumed test gives (a test whose
        fact no action uses but another stream's domain does): evaluate it in the binding."""
        decl = state.decls[decl_name]
        for fact in ground_atoms(decl.domain, dict(zip(decl.params, inputs))):
            origin = closure.test_origin.get(fact)
            if origin is None or origin in tests or fact in state.runtime.facts:
                continue
            tests.append(origin)
            for x in origin[1]:
                if stand_ins.is_stand_in(x):
                    visit(x)
            require_domain(*origin)

    for name in needed:
        visit(name)
    for test in list(tests):
        require_domain(*test)
    certifiers = certifier_needs(state, steps + tests)
    steps = after_certifiers(steps, certifiers, creator)
    fluent = frozenset(s for s in steps if getattr(state.decls[s[0]], "fluents", ()))
    if fluent:  # bind fluent streams last: their state needs the other values (a stable topological order)
        late = set(fluent)
        for step in steps:
            if any(stand_ins.is_stand_in(x) and creator(x) in late for x in step[1]):
                late.add(step)
        steps = [s for s in steps if s not in late] + [s for s in steps if s in late]
    state.counts["skeletons"] += 1
    return Skeleton((tuple(steps), tuple(tests)), steps, tests, created=state.counts["skeletons"], ops=tuple(ops),
                    fluent_steps=fluent, certifiers={k: v for k, v in certifiers.items() if v})


def certifier_needs(state: "Optimistic", steps: list[Step]) -> dict[Step, set[Step]]:
    """Per step (or test) of a stream plan, the other steps whose assumed facts its :domain
    needs and that no real fact gives yet: an instance that certifies a fact of a value it takes
    and does not make (PDDLStream's pr2_belief: ``inverse-visibility`` certifies ``(BConf ?bq)``
    of the base conf it is given, which ``plan-base-motion`` then needs)."""
    real, assumed = state.runtime.facts, state.stand_ins.assumed
    certifies: dict[tuple, list[Step]] = {}
    for step in steps:
        for fact in assumed.get(step, ((), ()))[0]:
            certifies.setdefault(fact, []).append(step)
    needs: dict[Step, set[Step]] = {}
    for step in steps:
        decl = state.decls[step[0]]
        needs[step] = {other for fact in ground_atoms(decl.domain, dict(zip(decl.params, step[1])))
                       if fact not in real for other in certifies.get(fact, ()) if other != step}
    return needs


def after_certifiers(steps: list[Step], certifiers: dict[Step, set[Step]], creator: "Creators") -> list[Step]:
    """``steps`` with each one after the steps it takes stand-ins from and those whose assumed
    facts its :domain needs (``certifiers``: :func:`certifier_needs`), in the plan's order
    otherwise; unchanged if no step needs another's facts. Bound before its certifier, such a
    step failed, its domain not holding, one binding attempt after another (pr2_belief
    ``sink``: no plan in 40 s)."""
    if not any(certifiers.get(step) for step in steps):
        return steps
    present = set(steps)
    needs = {step: (certifiers.get(step, set()) | {creator(x) for x in step[1] if creator.stand_ins.is_stand_in(x)})
             & present for step in steps}
    out: list[Step] = []
    placed: set[Step] = set()
    todo = list(steps)
    while todo:  # a cycle (never seen) keeps the plan's order
        step = next((s for s in todo if needs[s] <= placed), todo[0])
        out.append(step)
        placed.add(step)
        todo.remove(step)
    return out


class Creators:
    """Which stream instance makes each stand-in of one optimistic plan.

    A stand-in of its own has one. One shared along a chain (see
    :class:`tamp.algorithms.optimistic.StandIns`) stands for the outputs of several instances,
    which differ in the stand-ins they take (or in any input at its paired positions, for a
    sampler that makes values of two kinds it takes): the plan's is the one whose stand-in
    inputs (and inputs at those positions) the plan's actions take and whose certified facts
    the plan relies on most (the first made among equals). A choice that would make a stand-in its own ancestor (a plan that gives one shared
    stand-in two values) is set back to the instance the stand-in was first made for, whose
    inputs were all made before it.
    """

    def __init__(self, stand_ins: Any, ops: tuple[Operator, ...], relied: dict[tuple[str, ...], bool]) -> None:
        self.stand_ins = stand_ins
        self.args = {a for o in ops for a in o.args}
        self.true = {atom for atom, value in relied.items() if value}
        self.chosen: dict[str, Step] = {}

    def __call__(self, name: str) -> Step:
        found = self.chosen.get(name)
        if found is None:
            keys = self.stand_ins.keys.get(name)
            if keys is None or len(keys) == 1:
                found = self.stand_ins.origin[name][:2]
            else:
                first = self.chosen[name] = self.stand_ins.origin[name][:2]  # meanwhile (no cycle)
                found = max(keys, key=self._score)[:2]  # max: the first of the best
                if self._reaches(found, name):
                    found = first
            self.chosen[name] = found
        return found

    def _score(self, key: tuple) -> tuple[bool, int]:
        is_stand_in, assumed = self.stand_ins.is_stand_in, self.stand_ins.assumed
        spots = self.stand_ins.paired.get(key[0], ())  # shared over these inputs, real ones too
        taken = all(x in self.args for i, x in enumerate(key[1]) if is_stand_in(x) or i in spots)
        return taken, sum(1 for f in assumed[key[:2]][0] if f in self.true)

    def _reaches(self, step: Step, name: str) -> bool:
        """Whether ``name`` is among the stand-ins ``step`` is made from, through the choices so far."""
        seen: set[str] = set()
        todo = [x for x in step[1] if self.stand_ins.is_stand_in(x)]
        while todo:
            x = todo.pop()
            if x == name:
                return True
            if x in seen:
                continue
            seen.add(x)
            todo += [y for y in self(x)[1] if self.stand_ins.is_stand_in(y)]
        return False


def ancestors(state: "Optimistic", names: list[str], creator: Creators) -> set[str]:
    """The stand-ins ``names`` and every stand-in their creating streams take as input."""
    seen: set[str] = set()
    todo = list(names)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo += [x for x in creator(name)[1] if state.stand_ins.is_stand_in(x)]
    return seen


class SkeletonQueue:
    """The adaptive algorithm's skeletons: each gets binding attempts granted per optimistic
    search (counted, not timed), and the least-visited eligible one is bound next."""

    def __init__(self) -> None:
        self.items: list[Skeleton] = []
        self.known: set[tuple] = set()

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self) -> Iterator[Skeleton]:
        return iter(self.items)

    def add(self, sk: Skeleton, allowance: int) -> bool:
        """Queue ``sk`` unless a skeleton with the same stream plan was queued before."""
        if sk.key in self.known:
            return False
        self.known.add(sk.key)
        sk.allowance = allowance
        self.items.append(sk)
        return True

    def grant(self, attempts: int) -> None:
        """Give every queued skeleton ``attempts`` more binding attempts."""
        for sk in self.items:
            sk.allowance += attempts

    def eligible(self) -> list[Skeleton]:
        return [sk for sk in self.items if sk.attempts < sk.allowance]

    def next(self) -> Skeleton | None:
        """The eligible skeleton visited least (the oldest among equals), or None."""
        ready = self.eligible()
        return min(ready, key=lambda s: (s.attempts, s.created)) if ready else None

    def drop(self, sk: Skeleton) -> None:
        """Remove a dead skeleton; the same stream plan may be queued again later (when a search
        proposes it again, something it depends on has changed, e.g. a fluent stream's state)."""
        self.items.remove(sk)
        self.known.discard(sk.key)

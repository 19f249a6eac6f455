"""An independent plan validator working on the lifted PDDL model.

It shares nothing with the normalizer and grounder: conditions are evaluated
directly on sets of ground atoms (quantifiers over the objects of their types),
derived predicates are evaluated on demand to their least fixpoint, and
effects are applied with PDDL semantics (conditions read the old state;
deletes first, then adds).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import AbstractSet as Set, Callable, Iterable, Sequence

from tamp.pddl.formulas import (
    And, AndEffect, Atom, Effect, Exists, ForAll, ForAllEffect, Formula, Imply, Increase, Literal,
    NEGATED_TEST_PREFIX, Not, Or, Truth, TypedVar, Visitor, When, free_variables,
)
from tamp.pddl.model import Domain, Problem

GroundAtom = tuple[str, ...]


@dataclass(frozen=True)
class Validation:
    """``valid`` with the plan's cost, or the first failure (step index, message)."""

    valid: bool
    cost: float
    failed_step: int | None = None
    message: str = ""


Observer = Callable[[GroundAtom, bool], None]


class StateIndex:
    """A state's atoms by predicate, kept up to date step by step along a plan: rebuilding it
    from the whole state for every step cost most of a plan's check on a Panda problem with
    thousands of facts. A predicate's list is sorted (the same order in every process) when it
    is first asked for: a check looks up a few predicates of the thousands of facts it is given."""

    def __init__(self, state: Set[GroundAtom]) -> None:
        self._groups: dict[str, list[GroundAtom]] = {}
        for atom in state:
            self._groups.setdefault(atom[0], []).append(atom)
        self._sorted: set[str] = set()

    def atoms(self, predicate: str) -> list[GroundAtom]:
        """The state's atoms of ``predicate``, sorted."""
        found = self._groups.get(predicate)
        if found is None:
            return []
        if predicate not in self._sorted:
            found.sort()
            self._sorted.add(predicate)
        return found

    def apply(self, adds: set[GroundAtom], dels: set[GroundAtom], state: Set[GroundAtom]) -> None:
        """Move the index to the state after a step that deleted ``dels`` and added ``adds``
        (``state``: the state before it)."""
        for pred in {a[0] for a in adds} | {a[0] for a in dels}:
            gone = {a for a in dels if a[0] == pred and a not in adds}
            new = [a for a in adds if a[0] == pred and a not in state]
            kept = [a for a in self._groups.get(pred, []) if a not in gone]
            if new:
                kept = sorted(kept + new) if pred in self._sorted else kept + new
            self._groups[pred] = kept


class _Evaluator(Visitor):
    """Evaluates conditions on one state: one rule per formula node; derived predicates on demand."""

    def __init__(self, domain: Domain, problem: Problem, state: Set[GroundAtom],
                 observe: Observer | None = None, objects_cache: dict | None = None,
                 index: StateIndex | None = None) -> None:
        self.domain = domain
        self.problem = problem
        self.state = state
        self.observe = observe
        self._objects = objects_cache if objects_cache is not None else {}
        self.axioms: dict[str, list] = {}
        for ax in domain.axioms:
            self.axioms.setdefault(ax.head, []).append(ax)
        self.final: dict[GroundAtom, bool] = {}
        self.current: dict[GroundAtom, bool] = {}
        self.previous: dict[GroundAtom, bool] = {}
        self.depth = 0
        self._index = index  # built on the first lookup when not given
        self._object_sets: dict[tuple[str, ...], set[str]] = {}

    def objects(self, types: tuple[str, ...]) -> list[str]:
        found = self._objects.get(types)
        if found is None:
            anc = self.domain.types.ancestors
            of_type: dict[str, bool] = {}  # per type of object (few), not per object (thousands)
            for t in set(self.problem.objects.values()):
                ancestors = anc(t)
                of_type[t] = any(x in ancestors for x in types)
            found = [o for o, t in self.problem.objects.items() if of_type[t]]
            self._objects[types] = found
        return found

    def holds(self, f: Formula, b: dict[str, str]) -> bool:
        """Whether ``f`` holds in the state under the binding ``b``."""
        return self.visit(f, b)

    def visit_atom(self, f: Atom, b: dict[str, str]) -> bool:
        args = tuple(b.get(a, a) for a in f.args)
        if f.predicate == "=":
            return args[0] == args[1]
        atom = (f.predicate,) + args
        if f.predicate in self.axioms:
            return self.derived(atom)
        value = atom in self.state
        if self.observe is not None:
            self.observe(atom, value)
        return value

    def visit_truth(self, f: Truth, b: dict[str, str]) -> bool:
        return True

    def visit_not(self, f: Not, b: dict[str, str]) -> bool:
        return not self.visit(f.part, b)

    def visit_and(self, f: And, b: dict[str, str]) -> bool:
        return all(self.visit(p, b) for p in self.ordered(f))

    def ordered(self, f: And) -> tuple[Formula, ...]:
        """``f``'s parts with the compiled negated tests (``~P``) last: their absence is the
        optimistic default (a test not yet evaluated), while the other parts are known in the
        state. A conjunction that is false for a known reason then relies on that reason, not on
        a test that would have to be evaluated to confirm it: PDDLStream's kuka domain writes
        ``(and (Pose ?o2 ?p2) (not (CFreeTrajPose ?t ?o2 ?p2)) (AtPose ?o2 ?p2))``, and its
        plans relied on a collision test of every trajectory with every pose known, not only
        with the poses objects stand at. The value is the same in any order."""
        key = ("and", id(f))
        found = self._objects.get(key)
        if found is None or found[0] is not f:  # (the formula itself kept: its id stays its own)
            tests = tuple(p for p in f.parts
                          if isinstance(p, Atom) and p.predicate.startswith(NEGATED_TEST_PREFIX))
            parts = tuple(p for p in f.parts if all(p is not t for t in tests)) + tests if tests else f.parts
            found = self._objects[key] = (f, parts)
        return found[1]

    def visit_or(self, f: Or, b: dict[str, str]) -> bool:
        return any(self.visit(p, b) for p in f.parts)

    def visit_imply(self, f: Imply, b: dict[str, str]) -> bool:
        return not self.visit(f.antecedent, b) or self.visit(f.consequent, b)

    def _bound(self, f: Exists | ForAll, b: dict[str, str]) -> Iterable[bool]:
        return (self.visit(f.body, {**b, **dict(zip((p.name for p in f.params), combo))})
                for combo in self.bindings(f.params))

    def visit_exists(self, f: Exists, b: dict[str, str]) -> bool:
        anchored = self.anchored(f, b)
        if anchored is not None:
            return any(self.visit(f.body, nb) for nb in anchored)
        return any(self._bound(f, b))

    def visit_forall(self, f: ForAll, b: dict[str, str]) -> bool:
        split = self.implication(f.body)
        if split is not None:
            antecedent, consequent = split
            anchored = self.anchored_imply(f.params, antecedent, b)
            if anchored is not None:
                return all(not self.visit(antecedent, nb) or self.visit(consequent, nb) for nb in anchored)
        return all(self._bound(f, b))

    def implication(self, body: Formula) -> tuple[Formula, Formula] | None:
        """A universal's body as (antecedent, consequent): an ``imply``'s own parts, or of a
        disjunction that begins with negated atoms, ``(or (not A1) ... (not An) C ...)``, the atoms'
        conjunction and the rest's disjunction (the same implication, written the other way);
        None otherwise. (Negated atoms after another part, or after a compiled negated test, stay
        where they are: the disjunction is true at its first true part, and what is looked up
        stays what it looks up.)"""
        if isinstance(body, Imply):
            return body.antecedent, body.consequent
        if not isinstance(body, Or):
            return None
        key = ("implication", id(body))
        found = self._objects.get(key)
        if found is None or found[0] is not body:  # (the formula itself kept: its id stays its own)
            k = 0
            while k < len(body.parts) and isinstance(body.parts[k], Not) and isinstance(body.parts[k].part, Atom) \
                    and not body.parts[k].part.predicate.startswith(NEGATED_TEST_PREFIX):  # (kept in place)
                k += 1
            negated = tuple(p.part for p in body.parts[:k])
            split = (And(negated), Or(body.parts[k:])) if negated else None
            found = self._objects[key] = (body, split)
        return found[1]

    def anchored_imply(self, params: Sequence[TypedVar], antecedent: Formula,
                       b: dict[str, str]) -> Iterable[dict[str, str]] | None:
        """Bindings of a universal ``(forall params (imply antecedent ...))`` drawn from the state
        facts of the antecedent's first part that mentions ``params``, when that part is a basic
        positive atom (every other binding makes the antecedent false at that part, whatever
        the consequent); None otherwise. The antecedent's parts before it are the same for every
        binding, so what is looked up is what the full enumeration looks up, but for the false
        atoms of that basic predicate (which no caller of ``observe`` needs, as in
        :meth:`gate`). PDDLStream's ``continuous_tamp/strips_domain.pddl`` moves only where
        ``(forall (?b1 ?p1 ?b2) (imply (and (Pose ?b1 ?p1) (Block ?b2)) (not (UnsafePose ?b1
        ?p1 ?b2))))``: every object for each of the three variables, 290,000 bindings per check
        of a move, 31 s of a 31 s solve on ``tight`` (profiled) that found no plan."""
        parts = self.ordered(antecedent) if isinstance(antecedent, And) else (antecedent,)
        names = {p.name for p in params}
        first = next((p for p in parts if free_variables(p) & names), None)
        if first is None or not self.can_anchor(first, names):
            return None
        return self.anchored_on(params, (first,) + tuple(p for p in parts if p is not first), b)

    def anchored(self, f: Exists, b: dict[str, str]) -> Iterable[dict[str, str]] | None:
        """Bindings of an existential's variables drawn from the state facts of one positive atom
        of its conjunction (instead of every combination of objects); None if it has none."""
        parts = f.body.parts if isinstance(f.body, And) else (f.body,)
        return self.anchored_on(f.params, parts, b)

    def can_anchor(self, part: Formula, names: set[str]) -> bool:
        """Whether ``part`` is a basic positive atom on some of the variables ``names``."""
        return (isinstance(part, Atom) and part.predicate not in self.axioms and part.predicate != "="
                and not part.predicate.startswith(NEGATED_TEST_PREFIX) and any(a in names for a in part.args))

    def anchored_on(self, params: Sequence[TypedVar], parts: Sequence[Formula],
                    b: dict[str, str]) -> Iterable[dict[str, str]] | None:
        """Bindings of ``params`` drawn from the state facts of the first of ``parts`` that
        :meth:`can_anchor` (the others over every object of their types); None if none can."""
        names = {p.name for p in params}
        anchor = next((p for p in parts if self.can_anchor(p, names)), None)
        if anchor is None:
            return None
        outer = {k: v for k, v in b.items() if k not in names}
        types = {p.name: p.types for p in params}
        rest = [p for p in params if p.name not in anchor.args]  # the same for every anchor fact
        rest_names = [p.name for p in rest]
        gate = self.gate(parts, anchor, set(rest_names))

        def generate() -> Iterable[dict[str, str]]:
            for fact in self.atoms_with(anchor.predicate):
                nb = dict(outer)
                for a, v in zip(anchor.args, fact[1:]):
                    if a in names:
                        if nb.setdefault(a, v) != v or v not in self.object_set(types[a]):
                            break
                    elif outer.get(a, a) != v:
                        break
                else:
                    first = True
                    for combo in self.bindings(rest):
                        full = {**nb, **dict(zip(rest_names, combo))}
                        if gate is not None and not first and \
                                (gate.predicate,) + tuple([full.get(a, a) for a in gate.args]) not in self.state:
                            continue
                        first = False
                        yield full
        return generate()

    def gate(self, parts: Sequence[Formula], anchor: Atom, rest: set[str]) -> Atom | None:
        """The first part of an anchored conjunction that mentions one of the variables ``rest``
        (those the anchor leaves to every object of their types), if a basic positive atom: a
        candidate for which it is false fails there, after looking up only what every candidate
        looks up (the parts before it do not mention ``rest``), so such candidates are passed
        over unvisited once the first has been visited. The lookups passed over are false ones
        of a basic predicate, which no caller of ``observe`` needs (the negated tests' atoms are
        never a gate); the true ones, and their order, are the same. On the ``rooms`` corpus
        domain a goal's ``(exists (?p ?r) (and (Target ?o ?r) (Contain ?o ?p ?r) ...))`` went
        over every object for ``?p``: 207,328 visits, 5.5 s of a 12 s solve (profiled)."""
        if not rest:
            return None
        for part in parts:
            if part is anchor:
                continue
            if isinstance(part, Atom) and any(a in rest for a in part.args):
                return part if self.can_anchor(part, rest) else None
            if not isinstance(part, Atom) and free_variables(part) & rest:
                return None
        return None

    def atoms_with(self, predicate: str) -> list[GroundAtom]:
        """The state's atoms of ``predicate``, sorted (the same order in every process)."""
        if self._index is None:
            self._index = StateIndex(self.state)
        return self._index.atoms(predicate)

    def object_rank(self, types: tuple[str, ...]) -> dict[str, int]:
        """Each object of ``types`` by its place in :meth:`objects` (kept with the objects, for
        every step of a plan)."""
        key = ("rank", types)
        found = self._objects.get(key)
        if found is None:
            found = self._objects[key] = {o: i for i, o in enumerate(self.objects(types))}
        return found

    def object_set(self, types: tuple[str, ...]) -> set[str]:
        found = self._object_sets.get(types)
        if found is None:
            found = self._object_sets[types] = set(self.objects(types))
        return found

    def bindings(self, params: Sequence[TypedVar]) -> Iterable[tuple[str, ...]]:
        if not params:
            yield ()
            return
        first, rest = params[0], params[1:]
        for o in self.objects(first.types):
            for tail in self.bindings(rest):
                yield (o,) + tail

    def derived(self, atom: GroundAtom) -> bool:
        if atom in self.final:
            return self.final[atom]
        if self.depth > 0:
            if atom in self.current:
                return self.current[atom]
            return self.evaluate(atom)
        # outermost demand: iterate to the least fixpoint of everything it touches
        while True:
            self.current = {}
            self.depth += 1
            try:
                value = self.evaluate(atom)
            finally:
                self.depth -= 1
            stable = all(self.previous.get(a, False) == v for a, v in self.current.items())
            self.previous = dict(self.current)
            if stable:
                self.final.update(self.current)
                self.previous = {}
                return value

    def evaluate(self, atom: GroundAtom) -> bool:
        self.current[atom] = self.previous.get(atom, False)
        value = False
        for ax in self.axioms[atom[0]]:
            b = {p.name: a for p, a in zip(ax.params, atom[1:])}
            if all(a in self.objects(p.types) for p, a in zip(ax.params, atom[1:])) and self.holds(ax.body, b):
                value = True
                break
        self.current[atom] = value or self.current[atom]
        return self.current[atom]


def _effects(ev: _Evaluator, e: Effect, b: dict[str, str], adds: set, dels: set, costs: list) -> None:
    """Collect the adds, deletes and cost terms of effect ``e`` under ``b`` (conditions read ``ev``'s state)."""
    _Effects(ev, adds, dels, costs).visit(e, b)


class _Effects(Visitor):
    """The rules of :func:`_effects`, one per effect node."""

    def __init__(self, ev: _Evaluator, adds: set, dels: set, costs: list) -> None:
        self.ev, self.adds, self.dels, self.costs = ev, adds, dels, costs

    def visit_and_effect(self, e: AndEffect, b: dict[str, str]) -> None:
        for p in e.parts:
            self.visit(p, b)

    def visit_literal(self, e: Literal, b: dict[str, str]) -> None:
        atom = (e.atom.predicate,) + tuple(b.get(a, a) for a in e.atom.args)
        (self.dels if e.negated else self.adds).add(atom)

    def visit_when(self, e: When, b: dict[str, str]) -> None:
        if self.ev.holds(e.condition, b):
            self.visit(e.effect, b)

    def visit_forall_effect(self, e: ForAllEffect, b: dict[str, str]) -> None:
        anchored = self._anchored(e, b)
        if anchored is not None:
            for nb in anchored:
                self.visit(e.effect, nb)
            return
        for combo in self.ev.bindings(e.params):
            self.visit(e.effect, {**b, **dict(zip((p.name for p in e.params), combo))})

    def _anchored(self, e: ForAllEffect, b: dict[str, str]) -> Iterable[dict[str, str]] | None:
        """For ``forall (?x) (when (and (P ?x ...) ...) E)`` with P a basic atom, the bindings of
        the state's P facts only: for any other object the condition's first conjunct is false,
        so E does not apply and nothing else is looked up (on panda_kitchen, each place's
        ``forall (?p2) (when (Pose ?o ?p2) ...)`` went over all 1,300 objects). Not when E
        increases a cost (the sum's order would change) or P is a compiled negated test."""
        effect = e.effect
        if not isinstance(effect, When) or _has_increase(effect.effect):
            return None
        cond = effect.condition
        first = cond.parts[0] if isinstance(cond, And) and cond.parts else cond
        if not self.ev.can_anchor(first, {p.name for p in e.params}):
            return None
        found = list(self.ev.anchored_on(e.params, (first,), b) or ())
        # in the order of the objects, as over every object: the facts the plan relies on are
        # then looked up, and listed, in the same order
        rank = [self.ev.object_rank(p.types) for p in e.params]
        found.sort(key=lambda nb: tuple(r[nb[p.name]] for r, p in zip(rank, e.params)))
        return found

    def visit_increase(self, e: Increase, b: dict[str, str]) -> None:
        if isinstance(e.amount, Atom):
            key = (e.amount.predicate,) + tuple(b.get(a, a) for a in e.amount.args)
            if key not in self.ev.problem.function_values:
                raise KeyError(key)
            self.costs.append(self.ev.problem.function_values[key])
        else:
            self.costs.append(e.amount)


def _has_increase(e: Effect) -> bool:
    if isinstance(e, Increase):
        return True
    if isinstance(e, AndEffect):
        return any(_has_increase(p) for p in e.parts)
    if isinstance(e, (When, ForAllEffect)):
        return _has_increase(e.effect)
    return False


def validate_plan(domain: Domain, problem: Problem, plan: Sequence[tuple[str, Sequence[str]]],
                  observe: Observer | None = None) -> Validation:
    """Check ``plan`` (action name and arguments per step) step by step, then the goal.

    ``observe`` is told every basic atom the check looks up and its value: the
    facts the plan relies on.
    """
    actions = {a.name: a for a in domain.actions}
    cache: dict = {}
    # one set, changed in place step by step (each step's evaluator is done with it by then):
    # a new frozenset per step copied thousands of optimistic facts for every step
    state = {(a.predicate,) + a.args for a in problem.init}
    index = StateIndex(state)
    total = 0.0
    for i, (name, args) in enumerate(plan):
        name = name.lower()
        args = tuple(a.lower() if not a.startswith(("#", "@")) else a for a in args)
        action = actions.get(name)
        if action is None:
            return Validation(False, total, i, f"step {i + 1}: unknown action '{name}'")
        if len(args) != len(action.params):
            return Validation(False, total, i, f"step {i + 1}: ({name}) takes {len(action.params)} arguments")
        ev = _Evaluator(domain, problem, state, observe, cache, index)
        for p, a in zip(action.params, args):
            if a not in ev.objects(p.types):
                return Validation(False, total, i, f"step {i + 1}: '{a}' is not an object of type {'/'.join(p.types)}")
        b = dict(zip((p.name for p in action.params), args))
        step = "(" + " ".join((name,) + args) + ")"
        if not ev.holds(action.precondition, b):
            return Validation(False, total, i, f"step {i + 1}: precondition of {step} does not hold")
        adds: set[GroundAtom] = set()
        dels: set[GroundAtom] = set()
        costs: list[float] = []
        try:
            _effects(ev, action.effect, b, adds, dels, costs)
        except KeyError as missing:
            return Validation(False, total, i, f"step {i + 1}: no value for {missing.args[0]}")
        total += sum(costs) if problem.metric else 1.0
        index.apply(adds, dels, state)
        state.difference_update(dels)
        state.update(adds)  # an atom both deleted and added stays (PDDL: add after delete)
    if not _Evaluator(domain, problem, state, observe, cache, index).holds(problem.goal, {}):
        return Validation(False, total, None, "the goal does not hold at the end of the plan")
    return Validation(True, total)


def states_along(domain: Domain, problem: Problem, plan: Sequence[tuple[str, Sequence[str]]]
                 ) -> tuple[list[frozenset[GroundAtom]], list[float]]:
    """The basic state before each step of ``plan`` and after the last, and each step's cost
    (effects applied with PDDL semantics; preconditions are not checked: :func:`validate_plan`
    does that; a cost term with no value counts 0 here)."""
    actions = {a.name: a for a in domain.actions}
    cache: dict = {}
    state = frozenset((a.predicate,) + a.args for a in problem.init)
    index = StateIndex(state)
    states = [state]
    step_costs: list[float] = []
    for name, args in plan:
        action = actions[name.lower()]
        ev = _Evaluator(domain, problem, state, None, cache, index)
        b = dict(zip((p.name for p in action.params), args))
        adds: set[GroundAtom] = set()
        dels: set[GroundAtom] = set()
        costs: list[float] = []
        try:
            _effects(ev, action.effect, b, adds, dels, costs)
        except KeyError:
            pass  # a cost with no value changes no fact
        step_costs.append(sum(costs) if problem.metric else 1.0)
        index.apply(adds, dels, state)
        state = frozenset((state - dels) | adds)
        states.append(state)
    return states, step_costs


def first_revisit(states: Sequence[frozenset[GroundAtom]]) -> tuple[int, int] | None:
    """The first ``(i, j)``, ``i < j - 1``, such that the state after ``j`` steps holds every fact
    of the state after ``i`` steps (``states`` as :func:`states_along` gives them), or None: the
    steps between only gave facts back, a detour (a box set down and picked up again, say, only
    to enable a second move in a row). A plan with none is loop-free."""
    for j in range(2, len(states)):
        for i in range(j - 1):
            if states[i] <= states[j]:
                return i, j
    return None


def first_undo(states: Sequence[frozenset[GroundAtom]], objects: Iterable[str],
               relevant: Callable[[GroundAtom], bool] = lambda fact: True) -> tuple[str, int] | None:
    """The first ``(o, k)`` such that the next step to change object ``o`` after step ``k``
    (steps counted from 0) undoes what step ``k`` did to it: it gives back a ``relevant`` fact
    of ``o`` that step ``k`` took away, and takes away one that step ``k`` gave (an object set
    down and picked up again with the same grasp, maybe after the arm moved). None if no step
    does. Unlike :func:`first_return`, facts of ``o`` that the later step adds anew do not hide
    it (a domain's record of where an object was picked from)."""
    found: list[tuple[int, str]] = []
    for o in objects:
        about, changes = _changes_of(states, o, relevant)
        for k, nxt in zip(changes, changes[1:]):
            before, after, then = about[k], about[k + 1], about[nxt + 1]
            if (before - after) & then and (after - before) - then:
                found.append((k, o))
                break
    return _earliest(found)


def _changes_of(states: Sequence[frozenset[GroundAtom]], o: str, relevant: Callable[[GroundAtom], bool]
                ) -> tuple[list[frozenset[GroundAtom]], list[int]]:
    """The ``relevant`` facts of ``o`` in each state, and the steps that change them."""
    about = [frozenset(f for f in s if o in f[1:] and relevant(f)) for s in states]
    return about, [k for k in range(len(about) - 1) if about[k + 1] != about[k]]


def _earliest(found: list[tuple[int, str]]) -> tuple[str, int] | None:
    """The ``(object, step)`` of the earliest step found (the first object among equals)."""
    if not found:
        return None
    k, o = min(found)
    return o, k


def first_double_move(states: Sequence[frozenset[GroundAtom]], objects: Iterable[str],
                      relevant: Callable[[GroundAtom], bool] = lambda fact: True) -> tuple[str, int] | None:
    """The first ``(o, k)`` such that object ``o`` is changed by four steps in a row, the first
    of them step ``k`` (counted from 0), during which nothing else changes but ``o``'s own facts
    and facts that mention none of ``objects`` (a robot's configuration, an empty gripper), and
    after the second and the fourth of them ``o`` is as it was before the first in kind (the
    same predicates over its ``relevant`` facts, other values) and differs after the second:
    ``o`` was moved twice in a row (picked, set down, picked up again with another grasp and set
    down elsewhere), which :func:`first_undo` does not see as the second pick's grasp differs.
    A change of anything else in between (another object moved, ``o`` cleaned at a sink) is a
    reason for the second move, so none is reported then. None if no object is so moved."""
    names = list(objects)
    symbols = set(names)
    diffs = [states[k] ^ states[k + 1] for k in range(len(states) - 1)]  # the facts each step changes
    found: list[tuple[int, str]] = []
    for o in names:
        about, changes = _changes_of(states, o, relevant)
        kinds = [frozenset(f[0] for f in a) for a in about]
        changing = set(changes)

        def alone(k: int) -> bool:
            """Step k changes symbol-free facts only, or (a step that changes o) o's facts too."""
            for f in diffs[k]:
                mentioned = symbols.intersection(f[1:])
                if mentioned and (mentioned != {o} or k not in changing):
                    return False
            return True

        for c0, c1, c2, c3 in zip(changes, changes[1:], changes[2:], changes[3:]):
            if kinds[c0] == kinds[c1 + 1] == kinds[c3 + 1] and kinds[c0 + 1] == kinds[c2 + 1] \
                    and about[c1 + 1] != about[c0] and all(alone(k) for k in range(c0, c3 + 1)):
                found.append((c0, o))
                break
    return _earliest(found)


def first_return(states: Sequence[frozenset[GroundAtom]], objects: Iterable[str],
                 relevant: Callable[[GroundAtom], bool] = lambda fact: True) -> tuple[str, int, int] | None:
    """The first ``(o, i, j)`` such that object ``o`` comes back to how it was after ``i`` steps:
    every ``relevant`` fact that mentions ``o`` then (there is one at least) holds again after
    ``j`` steps, though they changed in between (a box carried away and later set down where it
    stood, other boxes having moved meanwhile); None if no object of ``objects`` does."""
    for o in objects:
        about = [frozenset(f for f in s if o in f[1:] and relevant(f)) for s in states]
        for j in range(2, len(about)):
            for i in range(j - 1):
                if about[i] and about[i] <= about[j] and any(about[k] != about[i] for k in range(i + 1, j)):
                    return o, i, j
    return None

"""The stream runtime: instances of declared streams, calling the user's functions, statistics.

One :class:`StreamRuntime` per solve owns the object table, the known facts
and every stream instance; nothing is shared between solves.
"""
from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

from tamp.algorithms.blame import InputBlame
from tamp.algorithms.calls import ground_atoms, invoke
from tamp.algorithms.interrupt import PASS_THROUGH, StreamTimeout, time_limit
from tamp.algorithms.isolation import Isolation, RemoteIterator, Unpicklable
from tamp.algorithms.matching import FactIndex, GroundFact, bindings, in_join_order, new_bindings
from tamp.algorithms.timing import Timers
from tamp.grounding.incremental import IncrementalGrounder
from tamp.errors import StreamError, exception_text
from tamp.pddl.formulas import Atom, Formula, Literal, walk
from tamp.pddl.stream_parser import FunctionDecl, PredicateDecl, StreamDecl
from tamp.problem import TampProblem
from tamp.settings import TIMEOUT_SLACK
from tamp.values import ObjectTable, UnhashableValue

log = logging.getLogger("tamp.streams")

Decl = StreamDecl | FunctionDecl | PredicateDecl

#: a stream that raised or timed out on this many calls and never succeeded stops the solve
BROKEN_AFTER = 10


@dataclass
class StreamStats:
    """Per-stream counts: calls, calls that produced output, calls that did not, errors, time (s)."""

    calls: int = 0
    successes: int = 0
    failures: int = 0
    outputs: int = 0
    errors: int = 0  # calls that raised or timed out
    timeouts: int = 0  # of those, the calls stopped at their time limit
    wild_facts: int = 0  # new facts its WildOutputs gave beyond its :certified ones
    time: float = 0.0
    last_error: str = ""  # the message of the last call that raised or timed out

    def as_dict(self) -> dict[str, float]:
        return {"calls": self.calls, "successes": self.successes, "failures": self.failures,
                "outputs": self.outputs, "errors": self.errors, "timeouts": self.timeouts,
                "wild_facts": self.wild_facts, "time": round(self.time, 6)}


@dataclass
class Instance:
    """A declaration applied to input objects (PDDL names)."""

    decl: Decl
    inputs: tuple[str, ...]
    iterator: Iterator[Any] | None = None
    started: bool = False
    exhausted: bool = False
    calls: int = 0
    failures: int = 0
    penalty: int = 0  # outputs that a test the plan needed rejected (a backoff for optimistic planning)
    outputs: list[tuple[str, ...]] = field(default_factory=list)
    truth: bool = False  # a test's or predicate's answer, once evaluated
    context: tuple[GroundFact, ...] | None = None
    """For a fluent stream (``:fluents``): the state's facts over the listed predicates it is called for."""
    local: list[GroundFact] = field(default_factory=list)
    """A fluent stream's certified facts: valid in its context only, so kept out of the fact base."""
    serial: int = -1
    """Its place in the order the solve made its instances (see :meth:`StreamRuntime.add_instance`)."""

    kind: str = field(init=False, default="")
    """'function', 'predicate', 'test' or 'stream' (see :func:`decl_kind`)."""

    def __post_init__(self) -> None:
        self.kind = decl_kind(self.decl)

    def describe(self, table: ObjectTable) -> str:
        args = ", ".join(repr(table.value(n)) for n in self.inputs)
        return f"{self.decl.name}({args})"


def call_outcome(inst: Instance, outputs_before: int) -> str:
    """What one call of ``inst`` gave, for the debug log."""
    if inst.kind == "stream":
        return f"{len(inst.outputs) - outputs_before} output(s)" + (", exhausted" if inst.exhausted else "")
    return "a value" if inst.kind == "function" else ("true" if inst.truth else "false")


def decl_kind(decl: Decl) -> str:
    """'function', 'predicate', 'test' or 'stream'."""
    if isinstance(decl, FunctionDecl):
        return "function"
    if isinstance(decl, PredicateDecl):
        return "predicate"
    return "test" if decl.is_test else "stream"


class BrokenStreams(Exception):
    """A stream raised on every one of many calls: the solve stops with status 'failed'."""



class StreamRuntime:
    """Known facts, function values and stream instances of one solve."""

    def __init__(self, problem: TampProblem, strict: bool = False, deadline: float = math.inf,
                 stream_timeout: float = math.inf, isolation: str = "auto") -> None:
        from tamp.algorithms.negated import compile_negated_tests

        # `(not (P ...))` of tests used only negated becomes `(~P ...)`: facts of false answers
        self.problem, self.negated = compile_negated_tests(problem)
        #: predicate -> what makes it no static one (a wild fact cannot be of these)
        self.changing: dict[str, str] = {p: "derived" for p in problem.domain.derived}
        for action in problem.domain.actions:
            for node in walk(action.effect):
                if isinstance(node, Literal):
                    self.changing.setdefault(node.atom.predicate, f"changed by action '{action.name}'")
        self.deadline = deadline  # perf_counter time at which the solve's budget ends
        self.stream_timeout = stream_timeout
        self.strict = strict
        self.table = ObjectTable()
        self.facts = FactIndex()
        self.function_values: dict[tuple[str, ...], float] = {}
        self.instances: dict[tuple[str, tuple[str, ...]], Instance] = {}
        self.created: list[Instance] = []  # every instance, in the order it was made
        self.made: dict[str, int] = {}  # per declaration, how many instances it has
        self.stats: dict[str, StreamStats] = {name: StreamStats() for name in problem.streams.names()}
        self.decls: list[Decl] = [*problem.streams.streams, *problem.streams.functions, *problem.streams.predicates]
        self.total_calls = 0
        self.complexity: dict[str, int] = {}
        self.made_by: dict[str, str] = {}  # an object a stream made -> the first stream that made it
        #: an object a stream made -> the first instance (stream, inputs) that made it
        self.made_from: dict[str, tuple[str, tuple[str, ...]]] = {}
        #: the input patterns (see :meth:`pattern`) of the sampler instances that gave an output
        self.gave: set[tuple] = set()
        self.repeated_outputs = 0  # outputs that equalled a value known already (see tamp.algorithms.proof)
        self._typed_cache: dict[tuple, list[str]] = {}
        self._seen: dict[str, int] = {}  # declaration -> how many facts instantiate() last matched it on
        self._goal: Formula | None = None
        #: (fluent stream, inputs) -> the states in which it gave no output (an optimistic backoff)
        self.fluent_failures: dict[tuple[str, tuple[str, ...]], set] = {}
        #: the same, for the states in which it ended without any output and no value sampled for
        #: the plan decided the state (a skeleton died there): planning to use it there is futile
        self.fluent_dead: dict[tuple[str, tuple[str, ...]], set] = {}
        self.blame = InputBlame()  # samplers' inputs that their instances keep failing on
        self.timers = Timers()
        self.grounder = IncrementalGrounder()  # one reachability for every search of this solve
        self.atoms: dict[GroundFact, Atom] = {}  # fact -> its Atom, for the tasks searched (task.build_problem)
        self.real_init: tuple[int, frozenset[Atom]] = (-1, frozenset())  # the known facts as atoms, and how many
        #: which user functions run in a worker process (see isolation.py); close() ends it
        self.isolation = Isolation(isolation, dict(self.problem.implementations))
        for c in problem.domain.constants:
            self.table.name(c)
        for fact in problem.init:
            if fact[0] == "=":
                key = (fact[1][0].lower(),) + tuple(self.name_of(v, "init") for v in fact[1][1:])
                self.function_values[key] = float(fact[2])
            else:
                self.facts.add(self.ground(fact, "init"))
        for sym in problem.object_types:
            if sym not in self.table:
                self.table.name(sym)

    def goal(self) -> "Formula":
        """The goal as a formula over PDDL names, compiled like the domain's conditions."""
        from tamp.algorithms.negated import compile_condition
        from tamp.algorithms.task import goal_formula

        if self._goal is None:
            self._goal = compile_condition(goal_formula(self.problem.goal, self), self.negated)
        return self._goal

    # -- values -------------------------------------------------------------
    def name_of(self, value: Any, where: str) -> str:
        try:
            return self.table.name(value)
        except UnhashableValue as exc:
            raise StreamError(f"{where}: value {value!r} cannot be used: {exc}") from None

    def ground(self, fact: tuple[Any, ...], where: str) -> GroundFact:
        return (fact[0].lower(),) + tuple(self.name_of(v, where) for v in fact[1:])

    # -- instances ----------------------------------------------------------
    def instantiate(self, which: Callable[[Decl], bool] | None = None) -> list[Instance]:
        """Create the instances (of the declarations ``which`` accepts, default all) whose domain
        facts hold now; returns the new ones."""
        new = []
        deltas: dict[int, FactIndex] = {}
        for decl in self.decls:
            if which is not None and not which(decl):
                continue
            if getattr(decl, "fluents", ()):
                continue  # fluent streams are instantiated for a state of a plan (see get_instance)
            params = decl.params
            types = decl.param_types or tuple(("object",) for _ in params)
            for b in self._domain_bindings(decl, types, deltas):
                for full in self.typed_completions(params, types, b):
                    inputs = tuple(full[p] for p in params)
                    key = (decl.name, inputs)
                    if key not in self.instances:
                        new.append(self.add_instance(key, Instance(decl, inputs)))
        return new

    def _domain_bindings(self, decl: Decl, types: tuple[tuple[str, ...], ...],
                         deltas: dict[int, FactIndex]) -> list[dict[str, str]]:
        """The bindings of ``decl``'s domain in the known facts that the last call of
        :meth:`instantiate` for it did not see, in the order matching all facts gives them (only
        the facts added since are joined: semi-naive evaluation; a random layout's solve matched
        its domains 349 times, 3.8 of its 30 s). A declaration with a typed input its domain does
        not bind is matched in full each time."""
        seen = self._seen.get(decl.name)
        self._seen[decl.name] = len(self.facts)
        domain_vars = {x for a in decl.domain for x in a.args}
        if seen is None or any(t != ("object",) and p not in domain_vars for p, t in zip(decl.params, types)):
            return bindings(decl.domain, self.facts)
        if seen == len(self.facts):
            return []
        delta = deltas.get(seen)
        if delta is None:
            delta = deltas[seen] = self.facts.since(seen)
        return in_join_order(decl.domain, self.facts, new_bindings(decl.domain, self.facts, delta))

    def objects_of(self, types: tuple[str, ...]) -> list[str]:
        """Symbols whose type (from problem.py's ``objects`` or the domain's constants) is one of ``types``."""
        key = (types, len(self.table))
        cached = self._typed_cache.get(key)
        if cached is not None:
            return cached
        anc = self.problem.domain.types.ancestors
        out = []
        for name in self.table.names():
            if not self.table.is_symbol(name):
                continue
            t = self.problem.domain.constants.get(name) or self.problem.object_types.get(name)
            if t is not None and any(x in anc(t) for x in types):
                out.append(name)
        self._typed_cache[key] = out
        return out

    def typed_completions(self, params: tuple[str, ...], types: tuple[tuple[str, ...], ...],
                          b: dict[str, str]) -> list[dict[str, str]]:
        """``b`` extended over the typed inputs it leaves unbound; bound ones must have their type."""
        out = [b]
        for p, t in zip(params, types):
            if t == ("object",):
                continue
            allowed = self.objects_of(t)
            if p in b:
                if b[p] not in allowed:
                    return []
                continue
            out = [dict(x, **{p: o}) for x in out for o in allowed]
        return out

    def pending(self, kinds: tuple[str, ...]) -> list[Instance]:
        return [i for i in self.instances.values() if not i.exhausted and i.kind in kinds]

    # -- calls ----------------------------------------------------------------
    def call(self, inst: Instance) -> list[GroundFact]:
        """Call ``inst`` once; returns the new facts it certifies (empty on failure)."""
        if isinstance(inst.decl, StreamDecl) and inst.decl.rule:  # a rule: no callable, always true
            inst.exhausted = inst.truth = True
            return [f for f in ground_atoms(inst.decl.certified, dict(zip(inst.decl.inputs, inst.inputs)))
                    if self.facts.add(f)]
        fn: Callable[..., Any] = self.problem.implementations[inst.decl.name]
        args = [self.table.value(n) for n in inst.inputs]
        stats = self.stats[inst.decl.name]
        stats.calls += 1
        inst.calls += 1
        self.total_calls += 1
        start = time.perf_counter()
        outputs_before = len(inst.outputs)
        limit = min(self.stream_timeout, self.deadline + TIMEOUT_SLACK - start)
        # a generator started in this process before its stream was isolated goes on here, limited here
        isolated = self.isolation.isolated(inst.decl.name) and (not inst.started
                                                                 or isinstance(inst.iterator, RemoteIterator))
        if isolated:  # the worker's own deadline ends the call: no in-process limit
            fn = self.isolation.function(inst.decl.name, start + limit)
        interrupted = None
        try:
            with time_limit(math.inf if isolated else limit) as interrupted, self.timers.phase("sample"):
                produced = invoke(self, inst, fn, args)
        except StreamError:
            raise
        except Unpicklable as exc:  # not a failed sample: every call would fail the same way
            raise StreamError(f"stream '{inst.decl.name}' runs in a worker process: {exc}") from None
        except StreamTimeout:
            inst.exhausted = True  # a generator stopped mid-call cannot be resumed
            stats.timeouts += 1
            return self._failed(inst, f"stream '{inst.decl.name}' did not return within {limit:.3g}s on inputs "
                                f"{inst.describe(self.table)}", "stopped; treated as a failed sample", None)
        except PASS_THROUGH:
            raise
        except BaseException as exc:  # the user's code failed, whatever it raised: a failed sample unless strict
            inst.exhausted = True
            return self._failed(inst, f"stream '{inst.decl.name}' raised {exception_text(exc)} on inputs "
                                f"{inst.describe(self.table)}", "treated as a failed sample", exc)
        finally:
            stats.time += time.perf_counter() - start
            if interrupted is not None and interrupted.escalated:
                self.isolation.ignored_interruption(inst.decl.name, interrupted.fired)
        success = len(inst.outputs) > outputs_before if inst.kind == "stream" else bool(produced) or inst.truth
        if log.isEnabledFor(logging.DEBUG):
            log.debug("call %s -> %s", self.call_text(inst.decl.name, inst.inputs), call_outcome(inst, outputs_before))
        if success:
            stats.successes += 1
        else:
            stats.failures += 1
            inst.failures += 1
            if inst.context is not None:
                self.fluent_failed(inst)
            if inst.failures == 1 and inst.kind == "stream" and not inst.outputs and inst.context is None:
                self.blame.record(inst.decl.name, inst.inputs, lambda n: self.complexity.get(n, 0) > 0)
        if inst.kind == "stream" and len(inst.outputs) > outputs_before:
            level = self.instance_complexity(inst)
            for name in inst.outputs[-1]:
                self.complexity.setdefault(name, level)
                self.made_by.setdefault(name, inst.decl.name)
                self.made_from.setdefault(name, (inst.decl.name, inst.inputs))
            self.gave.add(self.pattern(inst.decl.name, inst.inputs))
        return produced

    def pattern(self, name: str, inputs: tuple[str, ...]) -> tuple:
        """``name`` on ``inputs`` with each value a stream made replaced by the instance that
        made it: a motion from the start conf to any conf drawn in one bay."""
        made_from = self.made_from
        return (name,) + tuple([made_from.get(x, x) for x in inputs])

    def _failed(self, inst: Instance, message: str, outcome: str, exc: BaseException | None) -> list[GroundFact]:
        """Count a call that raised or timed out; under ``strict`` it stops the solve."""
        stats = self.stats[inst.decl.name]
        stats.errors += 1
        stats.failures += 1
        inst.failures += 1
        stats.last_error = message
        if self.strict:
            raise StreamError(message) from exc
        log.warning("%s (%s)", message, outcome)
        return []

    def call_text(self, name: str, inputs: tuple[str, ...]) -> str:
        """``name(inputs)`` with short texts of the inputs' values, for messages and logs."""
        return f"{name}({', '.join(self.table.describe(x, 24) for x in inputs)})"

    def fluent_failed(self, inst: "Instance") -> None:
        """Note that a fluent stream's instance gave nothing in its state."""
        self.fluent_failures.setdefault((inst.decl.name, inst.inputs), set()).add(inst.context)

    def fluent_backoff(self, key: tuple[str, tuple[str, ...]]) -> int:
        """How many states a fluent stream instance has failed in (its optimistic backoff)."""
        return len(self.fluent_failures.get(key, ()))

    def instance_complexity(self, inst: "Instance") -> int:
        """How deep ``inst`` is: its inputs' complexity plus one, plus its calls so far (the backoff)."""
        base = max((self.complexity.get(n, 0) for n in inst.inputs), default=0)
        return base + 1 + inst.calls + inst.penalty

    def get_instance(self, decl: Decl, inputs: tuple[str, ...], extra: Any = (),
                     context: tuple[GroundFact, ...] | None = None) -> Instance | None:
        """The instance of ``decl`` on ``inputs`` if its domain facts hold now, or in ``extra`` (a
        skeleton's fluent-stream facts); created if new. A fluent stream's instance is one per
        ``context`` (the state facts it is called for)."""
        fluent = bool(getattr(decl, "fluents", ()))
        key = (decl.name, inputs, context) if fluent else (decl.name, inputs)
        inst = self.instances.get(key)
        if inst is not None:
            return inst
        b = dict(zip(decl.params, inputs))
        if not all(f in self.facts or f in extra for f in ground_atoms(decl.domain, b)):
            return None
        if not self.typed_completions(decl.params, decl.param_types, b):
            return None
        return self.add_instance(key, Instance(decl, inputs, context=context if fluent else None))

    def add_instance(self, key: tuple, inst: "Instance") -> "Instance":
        """Record a new instance under ``key``, numbered in the order of making."""
        inst.serial = len(self.created)
        self.instances[key] = inst
        self.created.append(inst)
        self.made[inst.decl.name] = self.made.get(inst.decl.name, 0) + 1
        return inst

    def evaluate_functions(self, extra: Any) -> None:
        """Cost functions whose domain holds with the facts ``extra`` (a skeleton's fluent-stream
        facts) added: evaluated, so that the plan using those facts has its costs."""
        index = FactIndex()
        for f in list(self.facts) + list(extra):
            index.add(f)
        for decl in self.decls:
            if not isinstance(decl, FunctionDecl):
                continue
            for b in list(bindings(decl.domain, index)):
                for full in self.typed_completions(decl.params, decl.param_types, b):
                    inst = self.get_instance(decl, tuple(full[p] for p in decl.params), extra)
                    if inst is not None and not inst.exhausted:
                        self.call(inst)

    def close(self) -> None:
        """End what the solve started outside itself (the worker process, if any)."""
        self.isolation.close()

    def stream_stats(self) -> dict[str, dict[str, float]]:
        return {name: s.as_dict() for name, s in self.stats.items()}


def stream_errors(runtime: StreamRuntime) -> list[str]:
    """One line per stream that raised or timed out: how often, and the last message."""
    return [f"{name} raised or timed out in {s.errors} of {s.calls} call(s); last: {s.last_error}"
            for name, s in runtime.stats.items() if s.errors]


def broken_streams(runtime: StreamRuntime) -> str | None:
    """A message if some stream raised or timed out on each of its first :data:`BROKEN_AFTER`
    calls and never succeeded (a bug in it, not bad luck), else None."""
    bad = [f"{name} raised on all {s.calls} of its calls; last: {s.last_error}"
           for name, s in runtime.stats.items() if s.errors >= BROKEN_AFTER and s.successes == 0]
    return "; ".join(bad) or None

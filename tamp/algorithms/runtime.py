"""The stream runtime: instances of declared streams, calling the user's functions, statistics.

One :class:`StreamRuntime` per solve owns the object table, the known facts
and every stream instance; nothing is shared between solves.
"""
from __future__ import annotations

import logging
import math
import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

from tamp.algorithms.matching import FactIndex, GroundFact, bindings
from tamp.algorithms.timing import Timers
from tamp.grounding.incremental import IncrementalGrounder
from tamp.errors import StreamError
from tamp.pddl.formulas import NEGATED_TEST_PREFIX, Atom, Formula
from tamp.pddl.stream_parser import FunctionDecl, PredicateDecl, StreamDecl
from tamp.problem import TampProblem
from tamp.settings import TIMEOUT_SLACK
from tamp.values import ObjectTable, UnhashableValue

log = logging.getLogger("tamp.streams")

Decl = StreamDecl | FunctionDecl | PredicateDecl

#: time limits longer than this (about 3 years) are no limit: setitimer cannot take them
MAX_TIMER = 1e8

#: a stream that raised or timed out on this many calls and never succeeded stops the solve
BROKEN_AFTER = 10


@dataclass
class StreamStats:
    """Per-stream counts: calls, calls that produced output, calls that did not, errors, time (s)."""

    calls: int = 0
    successes: int = 0
    failures: int = 0
    outputs: int = 0
    errors: int = 0
    time: float = 0.0
    last_error: str = ""  # the message of the last call that raised or timed out

    def as_dict(self) -> dict[str, float]:
        return {"calls": self.calls, "successes": self.successes, "failures": self.failures,
                "outputs": self.outputs, "errors": self.errors, "time": round(self.time, 6)}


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

    @property
    def kind(self) -> str:
        return decl_kind(self.decl)

    def describe(self, table: ObjectTable) -> str:
        args = ", ".join(repr(table.value(n)) for n in self.inputs)
        return f"{self.decl.name}({args})"


def decl_kind(decl: Decl) -> str:
    """'function', 'predicate', 'test' or 'stream'."""
    if isinstance(decl, FunctionDecl):
        return "function"
    if isinstance(decl, PredicateDecl):
        return "predicate"
    return "test" if decl.is_test else "stream"


def ground_atoms(atoms: tuple[Atom, ...], b: dict[str, str]) -> list[GroundFact]:
    return [(a.predicate,) + tuple(b.get(x, x) for x in a.args) for a in atoms]




class StreamTimeout(BaseException):
    """Raised inside a stream call that ran past its time limit (a BaseException, so that the
    user's own ``except Exception`` cannot swallow it)."""


class BrokenStreams(Exception):
    """A stream raised on every one of many calls: the solve stops with status 'failed'."""


class SolveTimeout(BaseException):
    """Raised wherever a solve is when its whole time budget (plus slack) has run out."""


@contextmanager
def time_limit(seconds: float, error: type[BaseException] = StreamTimeout) -> Iterator[None]:
    """Interrupt the block after ``seconds`` by raising ``error`` (SIGALRM; main thread only).

    Limits nest: an inner limit (one stream call) restores the outer one (the whole solve) when
    it ends. Python code is interrupted between bytecodes; a C extension that holds the
    interpreter (one OMPL solve, say) is interrupted when it returns.
    """
    seconds = min(seconds, MAX_TIMER) if math.isfinite(seconds) else seconds  # setitimer overflows beyond
    usable = (math.isfinite(seconds) and seconds < MAX_TIMER and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def expire(signum: int, frame: Any) -> None:
        raise error()

    began = time.perf_counter()
    previous = signal.signal(signal.SIGALRM, expire)
    outer, _ = signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer > 0:  # give the enclosing limit back what is left of it
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.perf_counter() - began), 1e-3))


class StreamRuntime:
    """Known facts, function values and stream instances of one solve."""

    def __init__(self, problem: TampProblem, strict: bool = False, deadline: float = math.inf,
                 stream_timeout: float = math.inf) -> None:
        from tamp.algorithms.negated import compile_negated_tests

        # `(not (P ...))` of tests used only negated becomes `(~P ...)`: facts of false answers
        self.problem, self.negated = compile_negated_tests(problem)
        self.deadline = deadline  # perf_counter time at which the solve's budget ends
        self.stream_timeout = stream_timeout
        self.strict = strict
        self.table = ObjectTable()
        self.facts = FactIndex()
        self.function_values: dict[tuple[str, ...], float] = {}
        self.instances: dict[tuple[str, tuple[str, ...]], Instance] = {}
        self.stats: dict[str, StreamStats] = {name: StreamStats() for name in problem.streams.names()}
        self.decls: list[Decl] = [*problem.streams.streams, *problem.streams.functions, *problem.streams.predicates]
        self.total_calls = 0
        self.complexity: dict[str, int] = {}
        self._typed_cache: dict[tuple, list[str]] = {}
        self._goal: Formula | None = None
        #: (fluent stream, inputs) -> the states in which it gave no output (an optimistic backoff)
        self.fluent_failures: dict[tuple[str, tuple[str, ...]], set] = {}
        self.timers = Timers()
        self.grounder = IncrementalGrounder()  # one reachability for every search of this solve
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
        for decl in self.decls:
            if which is not None and not which(decl):
                continue
            if getattr(decl, "fluents", ()):
                continue  # fluent streams are instantiated for a state of a plan (see get_instance)
            params = decl.params
            types = decl.param_types or tuple(("object",) for _ in params)
            for b in list(bindings(decl.domain, self.facts)):
                for full in self.typed_completions(params, types, b):
                    inputs = tuple(full[p] for p in params)
                    key = (decl.name, inputs)
                    if key not in self.instances:
                        inst = Instance(decl, inputs)
                        self.instances[key] = inst
                        new.append(inst)
        return new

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
        try:
            with time_limit(limit), self.timers.phase("sample"):
                produced = self._invoke(inst, fn, args)
        except StreamError:
            raise
        except StreamTimeout:
            stats.errors += 1
            stats.failures += 1
            inst.failures += 1
            inst.exhausted = True  # a generator stopped mid-call cannot be resumed
            message = (f"stream '{inst.decl.name}' did not return within {limit:.3g}s on inputs "
                       f"{inst.describe(self.table)}")
            stats.last_error = message
            if self.strict:
                raise StreamError(message) from None
            log.warning("%s (stopped; treated as a failed sample)", message)
            return []
        except (Exception, GeneratorExit, SystemExit) as exc:  # the user's code failed: a failed sample unless strict
            stats.errors += 1
            stats.failures += 1
            inst.failures += 1
            inst.exhausted = True
            message = f"stream '{inst.decl.name}' raised {type(exc).__name__}: {exc} on inputs {inst.describe(self.table)}"
            stats.last_error = message
            if self.strict:
                raise StreamError(message) from exc
            log.warning("%s (treated as a failed sample)", message)
            return []
        finally:
            stats.time += time.perf_counter() - start
        success = len(inst.outputs) > outputs_before if inst.kind == "stream" else bool(produced) or inst.truth
        if log.isEnabledFor(logging.DEBUG):
            what = {"stream": f"{len(inst.outputs) - outputs_before} output(s)" + (", exhausted" if inst.exhausted else ""),
                    "function": "a value"}.get(inst.kind, "true" if inst.truth else "false")
            log.debug("call %s -> %s", self.call_text(inst.decl.name, inst.inputs), what)
        if success:
            stats.successes += 1
        else:
            stats.failures += 1
            inst.failures += 1
            if inst.context is not None:
                self.fluent_failed(inst)
        if inst.kind == "stream" and len(inst.outputs) > outputs_before:
            level = self.instance_complexity(inst)
            for name in inst.outputs[-1]:
                self.complexity.setdefault(name, level)
        return produced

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
        inst = Instance(decl, inputs, context=context if fluent else None)
        self.instances[key] = inst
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

    def _invoke(self, inst: Instance, fn: Callable[..., Any], args: list[Any]) -> list[GroundFact]:
        decl = inst.decl
        if isinstance(decl, FunctionDecl):
            inst.exhausted = True
            try:
                value = fn(*args)
            except Exception as exc:  # a cost cannot fail like a sample: stop with the reason
                raise StreamError(f"function '{decl.name}' raised {type(exc).__name__}: {exc} on "
                                  f"{inst.describe(self.table)}") from exc
            try:
                if isinstance(value, (bool, str)) or getattr(value, "ndim", 0):
                    raise TypeError
                number = float(value)
            except (TypeError, ValueError):
                raise StreamError(f"function '{decl.name}' returned {short_repr(value)} on {inst.describe(self.table)}; "
                                  "expected a number") from None
            if not math.isfinite(number) or number < 0:
                raise StreamError(f"function '{decl.name}' returned {number} on {inst.describe(self.table)}; "
                                  "expected a finite number >= 0 (a plan's cost must not shrink)")
            self.function_values[(decl.name,) + inst.inputs] = number
            return [("=", decl.name) + inst.inputs]
        if isinstance(decl, PredicateDecl) or decl.is_test:
            inst.exhausted = True
            inst.truth = truth(fn(*args), decl.name)
            if not inst.truth:
                if isinstance(decl, PredicateDecl) or not self.negated:
                    return []
                b = dict(zip(decl.inputs, inst.inputs))
                return [(NEGATED_TEST_PREFIX + f[0],) + f[1:] for f in ground_atoms(decl.certified, b)
                        if f[0] in self.negated and self.facts.add((NEGATED_TEST_PREFIX + f[0],) + f[1:])]
            if isinstance(decl, PredicateDecl):
                fact = (decl.name,) + inst.inputs
                return [fact] if self.facts.add(fact) else []
            b = dict(zip(decl.inputs, inst.inputs))
            return [f for f in ground_atoms(decl.certified, b) if self.facts.add(f)]
        if not inst.started:
            inst.started = True
            if inst.context is not None:  # a fluent stream: also the facts of its state, as PDDLStream passes them
                fluents = [(f[0],) + tuple(self.table.value(a) for a in f[1:]) for f in inst.context]
                result = fn(*args, fluents=fluents)
            else:
                result = fn(*args)
            if result is None:
                inst.exhausted = True
                return []
            try:
                inst.iterator = iter(result)
            except TypeError:
                raise StreamError(f"stream '{decl.name}' returned {type(result).__name__} on "
                                  f"{inst.describe(self.table)}; expected an iterable of output tuples") from None
        assert inst.iterator is not None
        try:
            output = next(inst.iterator)
        except StopIteration:
            inst.exhausted = True
            return []
        if output is None:
            return []
        if not isinstance(output, (tuple, list)) or len(output) != len(decl.outputs):
            raise StreamError(
                f"stream '{decl.name}' yielded {output!r} on {inst.describe(self.table)}; expected a tuple of "
                f"{len(decl.outputs)} value(s) for {' '.join(decl.outputs)}")
        names = []
        for out, value in zip(decl.outputs, output):
            try:
                names.append(self.table.name(value))
            except UnhashableValue as exc:
                raise StreamError(f"stream '{decl.name}' yielded an unusable value for {out}: {exc} "
                                  f"(on {inst.describe(self.table)})") from None
        inst.outputs.append(tuple(names))
        self.stats[decl.name].outputs += 1
        b = dict(zip(decl.inputs, inst.inputs)) | dict(zip(decl.outputs, names))
        if inst.context is not None:  # valid in its state only: the skeleton keeps them
            facts = ground_atoms(decl.certified, b)
            inst.local.extend(facts)
            return facts
        return [f for f in ground_atoms(decl.certified, b) if self.facts.add(f)]

    def errors(self) -> list[str]:
        """One line per stream that raised or timed out: how often, and the last message."""
        return [f"{name} raised or timed out in {s.errors} of {s.calls} call(s); last: {s.last_error}"
                for name, s in self.stats.items() if s.errors]

    def broken(self) -> str | None:
        """A message if some stream raised or timed out on each of its first
        :data:`BROKEN_AFTER` calls and never succeeded (a bug in it, not bad luck), else None."""
        bad = [f"{name} raised on all {s.calls} of its calls; last: {s.last_error}"
               for name, s in self.stats.items() if s.errors >= BROKEN_AFTER and s.successes == 0]
        return "; ".join(bad) or None

    def stream_stats(self) -> dict[str, dict[str, float]]:
        return {name: s.as_dict() for name, s in self.stats.items()}


def truth(value: Any, name: str) -> bool:
    """The truth of a test's result; a generator counts as true when it yields something."""
    if value is None or isinstance(value, bool):
        return bool(value)
    if isinstance(value, str) or (isinstance(value, float) and math.isnan(value)):
        raise StreamError(f"test '{name}' returned {value!r}; expected True or False")
    if hasattr(value, "__next__"):
        return next(iter(value), None) is not None
    try:
        return bool(value)
    except Exception as exc:  # e.g. a numpy array of several values
        raise StreamError(f"test '{name}' returned {type(value).__name__}, which has no truth value: {exc}") from None


def short_repr(value: Any, width: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."

"""One call of a user's function for a stream instance: its result checked and turned into facts.

:func:`invoke` dispatches on the declaration: a cost function gives a value, a test or an
external predicate an answer, a stream its next output tuple. Each result is checked at the
door (numbers finite and >= 0, answers bool-like, outputs of the declared arity and hashable);
a bad one raises :class:`~tamp.errors.StreamError` naming the stream and its inputs.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Callable

from tamp.algorithms.interrupt import PASS_THROUGH
from tamp.algorithms.matching import GroundFact
from tamp.errors import StreamError, exception_text
from tamp.outputs import WildOutput
from tamp.pddl.formulas import NEGATED_TEST_PREFIX, Atom
from tamp.pddl.stream_parser import FunctionDecl, PredicateDecl
from tamp.values import UnhashableValue

if TYPE_CHECKING:
    from tamp.algorithms.runtime import Instance, StreamRuntime


TUPLE_ITERATOR = type(iter(()))


def ground_atoms(atoms: tuple[Atom, ...], binding: dict[str, str]) -> list[GroundFact]:
    """``atoms`` with their variables replaced by the names ``binding`` gives them."""
    return [(a.predicate,) + tuple(binding.get(x, x) for x in a.args) for a in atoms]


def invoke(runtime: "StreamRuntime", inst: "Instance", fn: Callable[..., Any], args: list[Any]) -> list[GroundFact]:
    """Call ``fn`` once for ``inst``; returns the facts it certifies that are new."""
    decl = inst.decl
    if isinstance(decl, FunctionDecl):
        return function_value(runtime, inst, fn, args)
    if isinstance(decl, PredicateDecl) or decl.is_test:
        return test_answer(runtime, inst, fn, args)
    return next_output(runtime, inst, fn, args)


def function_value(runtime: "StreamRuntime", inst: "Instance", fn: Callable[..., Any],
                   args: list[Any]) -> list[GroundFact]:
    """A cost function's value: a finite number >= 0, kept in the runtime's function values."""
    decl = inst.decl
    inst.exhausted = True
    try:
        value = fn(*args)
    except PASS_THROUGH:
        raise
    except BaseException as exc:  # a cost cannot fail like a sample: stop with the reason
        raise StreamError(f"function '{decl.name}' raised {exception_text(exc)} on "
                          f"{inst.describe(runtime.table)}") from exc
    try:
        if isinstance(value, (bool, str)) or getattr(value, "ndim", 0):
            raise TypeError
        number = float(value)
    except (TypeError, ValueError):
        raise StreamError(f"function '{decl.name}' returned {short_repr(value)} on "
                          f"{inst.describe(runtime.table)}; expected a number") from None
    if not math.isfinite(number) or number < 0:  # the inputs are described only here: it is slow on arrays
        raise StreamError(f"function '{decl.name}' returned {number} on {inst.describe(runtime.table)}; "
                          "expected a finite number >= 0 (a plan's cost must not shrink)")
    runtime.function_values[(decl.name,) + inst.inputs] = number
    return [("=", decl.name) + inst.inputs]


def test_answer(runtime: "StreamRuntime", inst: "Instance", fn: Callable[..., Any],
                args: list[Any]) -> list[GroundFact]:
    """A test's or external predicate's answer: true certifies its facts; false, for a test used
    only negated, certifies the ``~P`` facts of its false answer (see negated.py)."""
    decl = inst.decl
    inst.exhausted = True
    answer = fn(*args)
    wild: list[GroundFact] = []
    if isinstance(answer, WildOutput):
        wild = wild_facts(runtime, inst, answer.facts)
        answer = answer.values
    inst.truth = truth(answer, decl.name)
    facts = runtime.facts
    if isinstance(decl, PredicateDecl):
        fact = (decl.name,) + inst.inputs
        return wild + ([fact] if inst.truth and facts.add(fact) else [])
    certified = ground_atoms(decl.certified, dict(zip(decl.inputs, inst.inputs)))
    if inst.truth:
        return wild + [f for f in certified if facts.add(f)]
    false = [(NEGATED_TEST_PREFIX + f[0],) + f[1:] for f in certified if f[0] in runtime.negated]
    return wild + [f for f in false if facts.add(f)]


def next_output(runtime: "StreamRuntime", inst: "Instance", fn: Callable[..., Any],
                args: list[Any]) -> list[GroundFact]:
    """A stream's next output tuple (the generator is started on the first call), named in the
    object table; a fluent stream's facts stay local to its instance (valid in its state only)."""
    decl = inst.decl
    table = runtime.table
    if not inst.started:
        inst.started = True
        if inst.context is not None:  # a fluent stream: also the facts of its state, as PDDLStream passes them
            fluents = [(f[0],) + tuple(table.value(a) for a in f[1:]) for f in inst.context]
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
                              f"{inst.describe(table)}; expected an iterable of output tuples") from None
    assert inst.iterator is not None
    try:
        output = next(inst.iterator)
    except StopIteration:
        inst.exhausted = True
        return []
    wild: list[GroundFact] = []
    if isinstance(output, WildOutput):
        wild = wild_facts(runtime, inst, output.facts)
        output = output.values
    if output is None:
        return wild
    if not isinstance(output, (tuple, list)) or len(output) != len(decl.outputs):
        hint = ""
        if isinstance(inst.iterator, TUPLE_ITERATOR):  # PDDLStream's from_fn style: one tuple returned
            hint = (" (its callable returned a tuple, which tamp reads as a sequence of output tuples; for one "
                    "output, `yield (...)` it or return it in a list, `return [(...)]`)")
        raise StreamError(
            f"stream '{decl.name}' yielded {output!r} on {inst.describe(table)}; expected a tuple of "
            f"{len(decl.outputs)} value(s) for {' '.join(decl.outputs)}{hint}")
    names = []
    for out, value in zip(decl.outputs, output):
        try:
            known = len(table)
            names.append(table.name(value))
            if len(table) == known:  # a value known already (see tamp.algorithms.proof)
                runtime.repeated_outputs += 1
        except UnhashableValue as exc:
            raise StreamError(f"stream '{decl.name}' yielded an unusable value for {out}: {exc} "
                              f"(on {inst.describe(table)})") from None
    inst.outputs.append(tuple(names))
    runtime.stats[decl.name].outputs += 1
    certified = ground_atoms(decl.certified, dict(zip(decl.inputs, inst.inputs)) | dict(zip(decl.outputs, names)))
    if inst.context is not None:  # valid in its state only: the skeleton keeps them
        inst.local.extend(certified)
        return certified
    return wild + [f for f in certified if runtime.facts.add(f)]


def wild_facts(runtime: "StreamRuntime", inst: "Instance", facts: Any) -> list[GroundFact]:
    """The facts of a :class:`~tamp.outputs.WildOutput`, checked and named, added to the known
    facts (the new ones are returned). Each must be a tuple over a static predicate of the
    domain with its arity; the values new to the solve count as made by the stream (their
    complexity is the instance's, as an output's)."""
    decl, table = inst.decl, runtime.table
    where = f"stream '{decl.name}' on {inst.describe(table)}"
    if inst.context is not None:
        raise StreamError(f"{where} gave a WildOutput with facts, but it is a fluent stream: its facts would hold "
                          "in one state only (wild facts hold everywhere, as initial facts do)")
    if isinstance(facts, (str, bytes)) or not hasattr(facts, "__iter__"):
        raise StreamError(f"{where} gave WildOutput facts={short_repr(facts)}; expected a list of fact tuples")
    predicates = runtime.problem.domain.predicates
    conditional = runtime.problem.streams.conditional
    before = len(table)
    out = []
    added = 0
    for fact in facts:
        if not isinstance(fact, (tuple, list)) or not fact or not isinstance(fact[0], str):
            raise StreamError(f"{where} gave the wild fact {short_repr(fact)}; expected a tuple (Predicate, value, ...)")
        head = fact[0].lower()
        pred = predicates.get(head)
        if pred is None:
            raise StreamError(f"{where} gave the wild fact {short_repr(fact)}: predicate '{fact[0]}' is not declared "
                              "in the domain (nor used in the stream file)")
        if pred.arity != len(fact) - 1:
            raise StreamError(f"{where} gave the wild fact {short_repr(fact)}: '{fact[0]}' takes {pred.arity} "
                              f"argument(s), got {len(fact) - 1}")
        if head in runtime.changing:
            raise StreamError(f"{where} gave the wild fact {short_repr(fact)}: '{fact[0]}' is "
                              f"{runtime.changing[head]}, not a static predicate (a wild fact holds in every state)")
        try:
            ground = (head,) + tuple(table.name(v) for v in fact[1:])
        except UnhashableValue as exc:
            raise StreamError(f"{where} gave an unusable value in the wild fact {short_repr(fact)}: {exc}") from None
        copy = conditional.fixed_copy(ground) if conditional is not None else None
        if copy is not None and decl.name in conditional.streams:  # type: ignore[union-attr]
            raise StreamError(f"{where} gave the wild fact {short_repr(fact)}, but '{fact[0]}' is a conditional "
                              f"predicate and '{decl.name}' a conditional stream (a fact that actions change is in "
                              "its :domain): a wild fact holds in every state")
        if runtime.facts.add(ground):
            out.append(ground)
            added += 1
        if copy is not None and runtime.facts.add(copy):
            out.append(copy)
    runtime.stats[decl.name].wild_facts += added
    if len(table) > before:
        level = runtime.instance_complexity(inst)
        for name in table.names()[before:]:
            if not table.is_symbol(name):
                runtime.complexity.setdefault(name, level)
                runtime.made_by.setdefault(name, decl.name)
    return out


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

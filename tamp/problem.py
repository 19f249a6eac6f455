"""A TAMP problem: domain, stream declarations, initial facts, goal and stream implementations.

Built from files by :func:`tamp.loading.load` or directly in Python with
:meth:`TampProblem.from_python`. Everything is checked when the problem is
made, so that a solve starts from a consistent problem.
"""
from __future__ import annotations

import difflib
import functools
import inspect
import math
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Iterator, Mapping, Sequence

from tamp.errors import DataLocation, Diagnostic, ProblemDefinitionError
from tamp.pddl import Domain, parse_domain
from tamp.pddl.formulas import TypedVar
from tamp.pddl.model import Predicate
from tamp.pddl.stream_parser import StreamSpec, parse_streams

Fact = tuple[Any, ...]


def _mark(fn: Callable[..., Any], attribute: str) -> Callable[..., Any]:
    """Set ``attribute`` on ``fn``, or on a wrapper calling it if ``fn`` takes no attributes (a
    bound method); the wrapper keeps the marks ``fn`` already has."""
    try:
        setattr(fn, attribute, True)
        return fn
    except AttributeError:
        @functools.wraps(fn)
        def call(*args: Any, **kwargs: Any) -> Any:
            return fn(*args, **kwargs)

        for mark in MARKS:
            if getattr(fn, mark, False):
                setattr(call, mark, True)
        setattr(call, attribute, True)
        return call


MARKS = ("tamp_costly", "tamp_eager")


def costly(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Mark a stream's callable as costly to call (a motion planner): a skeleton with a step of
    such a stream is bound likeliest-to-fail first and costly steps last (see
    :meth:`tamp.algorithms.binding.Binder.order`), so that a cheap step that fails (an IK) is
    found before the costly ones are called. Use as a decorator, on a function or a method;
    given a bound method or another callable that takes no attributes, it returns a wrapper that
    calls it (with the same signature). The mark changes only the order of calls within a
    binding attempt."""
    return _mark(fn, "tamp_costly")


def eager(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Mark a stream's callable as cheap enough to call on every input of real values as soon as
    its ``:domain`` holds there (PDDLStream's ``StreamInfo(eager=True)``): the focused and
    adaptive algorithms call each such instance once when it appears, before the next optimistic
    search, as the incremental algorithm calls every instance; later outputs of a sampler are
    drawn as plans need them. A motion between two roadmap configurations, which fails for most
    pairs, is such a stream: called lazily, each optimistic search finds one more pair that
    fails (PDDLStream's pybullet ``namo``). Instances on stand-ins stay optimistic. Used as
    :func:`costly` is (a decorator; a wrapper for a bound method); the two marks combine."""
    return _mark(fn, "tamp_eager")


def is_costly(fn: Any) -> bool:
    """Whether a stream's callable (None for a rule) was marked with :func:`costly`."""
    return bool(getattr(fn, "tamp_costly", False))


def is_eager(fn: Any) -> bool:
    """Whether a stream's callable (None for a rule) was marked with :func:`eager`."""
    return bool(getattr(fn, "tamp_eager", False))


@dataclass(frozen=True)
class TampProblem:
    """The inputs of a solve. ``implementations`` maps lower-cased declared names to callables."""

    domain: Domain
    streams: StreamSpec
    init: tuple[Fact, ...]
    goal: Any
    implementations: Mapping[str, Callable[..., Any]]
    object_types: Mapping[str, str] = field(default_factory=dict)
    name: str = "problem"
    source: str = "<python>"
    hooks: Mapping[str, Callable[..., Any]] = field(default_factory=dict)
    """Optional functions from problem.py: ``check(plan) -> list[str]`` replays a plan and returns
    the problems found; ``render(plan, path) -> str`` draws it; ``statistics() -> dict``."""
    init_warnings: tuple[Diagnostic, ...] = ()

    @property
    def warnings(self) -> tuple[Diagnostic, ...]:
        """Every leniency of the domain, the stream file and problem.py, each with its location."""
        return tuple(self.domain.warnings) + tuple(self.streams.warnings) + self.init_warnings

    @staticmethod
    def from_python(domain_pddl: str, stream_pddl: str, init: Sequence[Fact], goal: Any,
                    streams: Mapping[str, Callable[..., Any]], objects: Mapping[str, str] | None = None,
                    name: str = "problem") -> "TampProblem":
        """A problem from PDDL text and Python data, without files."""
        domain = parse_domain(domain_pddl, "<domain>")
        spec = parse_streams(stream_pddl, domain, "<stream>") if stream_pddl.strip() else empty_spec()
        domain = spec.extend(domain)
        return make_problem(domain, spec, init, goal, streams, objects or {}, name, "<python>")


def empty_spec() -> StreamSpec:
    return StreamSpec("none", (), (), ())


def make_problem(domain: Domain, spec: StreamSpec, init: Any, goal: Any, streams: Any,
                 objects: Any, name: str, source: str, strict: bool = False, label: str = "") -> TampProblem:
    """Check ``init``, ``goal``, ``streams`` and ``objects`` against the declarations.

    An initial fact of a predicate that nothing declares is accepted as a static predicate with a
    warning, as PDDLStream accepts it (an error with ``strict``). ``label`` (e.g. "problem 'next'")
    starts the path of every error's :class:`~tamp.errors.DataLocation`."""
    where = DataLocation(source, label)
    if not isinstance(init, (list, tuple)):
        raise ProblemDefinitionError.at(where, f"'init' must be a list of fact tuples, got {type(init).__name__}")
    domain, init_warnings = declare_init_predicates(domain, init, where, strict)
    refuse_unevaluable(domain, spec, where)
    facts = []
    for i, fact in enumerate(init):
        facts.append(check_fact(domain, fact, where.at(f"init[{i}]"), allow_function=True))
    if spec.conditional is not None:  # conditional streams' predicates: see tamp.pddl.conditional
        goal = spec.conditional.rename_goal(goal)
        facts += [copy for f in facts if f[0] != "=" and (copy := spec.conditional.fixed_copy(f)) is not None]
    check_goal(domain, goal, where.at("goal"), set())
    if not isinstance(streams, Mapping):
        raise ProblemDefinitionError.at(where, "'streams' must be a dict from stream names to functions")
    impls: dict[str, Callable[..., Any]] = {}
    for key, fn in streams.items():
        if not isinstance(key, str):
            raise ProblemDefinitionError.at(where, f"stream names must be strings, got {key!r}")
        if not callable(fn):
            raise ProblemDefinitionError.at(where.at(f"streams[{key!r}]"), "not callable")
        impls[key.lower()] = fn
    declared = spec.names()
    missing = [n for n in declared if n not in impls]
    extra = [k for k in streams if k.lower() not in declared]
    if missing or extra:
        parts = []
        if missing:
            parts.append(f"declared in {spec.filename} but with no function in 'streams': {', '.join(missing)}")
        if extra:
            parts.append(f"functions in 'streams' with no declaration in {spec.filename}: {', '.join(extra)}")
        hints = [f"'{k}' for '{near[0]}'" for k in extra
                 for near in [difflib.get_close_matches(k.lower(), missing, n=1)] if near]
        if hints:
            parts.append("did you mean " + ", ".join(hints) + "?")
        raise ProblemDefinitionError.at(where, "streams do not match their declarations: " + "; ".join(parts),
                                     expected=f"exactly the names declared: {', '.join(declared) or '(none)'}")
    check_signatures(spec, impls, streams, where)
    check_goal_symbols(domain, facts, goal, objects, where)
    if not isinstance(objects, Mapping):
        raise ProblemDefinitionError.at(where, "'objects' must be a dict from symbol to type name")
    types: dict[str, str] = {}
    for sym, tname in objects.items():
        if not isinstance(sym, str) or not isinstance(tname, str):
            raise ProblemDefinitionError.at(where.at("objects"), f"{sym!r}: {tname!r} must map a symbol to a type name")
        if tname.lower() not in domain.types:
            raise ProblemDefinitionError.at(where.at("objects"), f"type '{tname}' of '{sym}' is not declared in the domain",
                                         expected="a type from the domain's :types")
        types[sym.lower()] = tname.lower()
    symbol_warnings = check_argument_types(domain, facts, goal, types, where)
    return TampProblem(domain, spec, tuple(facts), goal, impls, types, name, source,
                       init_warnings=init_warnings + symbol_warnings)


def _typed_arguments(domain: Domain, facts: Sequence[Any], goal: Any) -> Iterator[tuple[str, tuple, int, Any, str]]:
    """(where, fact, position, argument, declared type) of every symbol argument of the initial
    facts and the goal's atoms whose predicate declares a type other than ``object``."""
    def atoms(g: Any, path: str) -> Iterator[tuple[str, tuple]]:
        stack = [(g, path)]
        while stack:
            node, at = stack.pop()
            if not isinstance(node, tuple) or not node or not isinstance(node[0], str):
                continue
            head = node[0].lower()
            if head in ("and", "or", "not", "imply"):
                stack.extend(reversed([(part, f"{at}[{i + 1}]") for i, part in enumerate(node[1:])]))
            elif head in ("exists", "forall"):
                stack.append((node[2], f"{at}[2]"))
            elif head != "=":
                yield at, node

    found = [(f"init[{i}]", fact) for i, fact in enumerate(facts) if fact[0] != "="] + list(atoms(goal, "goal"))
    for at, fact in found:
        pred = domain.predicates.get(fact[0].lower())
        if pred is None:
            continue
        for k, (param, arg) in enumerate(zip(pred.params, fact[1:])):
            accepted = tuple(t.lower() for t in param.types)
            if "object" not in accepted and isinstance(arg, str) and not arg.startswith("?"):
                yield at, fact, k + 1, arg, accepted


def check_argument_types(domain: Domain, facts: Sequence[Any], goal: Any, types: Mapping[str, str],
                         where: DataLocation) -> tuple[Diagnostic, ...]:
    """A symbol in a typed argument of an initial fact or the goal must be an object of that type:
    one of another type is an error (the fact could never match an action); one that no 'objects'
    entry or constant declares is a warning with the nearest declared object of that type."""
    if not types:
        return ()  # no 'objects': PDDLStream's style, symbols are untyped values
    known = {**{c.lower(): t.lower() for c, t in domain.constants.items()}, **types}
    warnings = []
    for at, fact, k, arg, accepted in _typed_arguments(domain, facts, goal):
        head, tname = fact[0], " or ".join(accepted)
        own = known.get(arg.lower())
        if own is None:
            fitting = sorted(o for o, t in known.items() if set(accepted) & domain.types.ancestors(t))
            near = difflib.get_close_matches(arg.lower(), fitting, n=1)
            warnings.append(Diagnostic(f"'{arg}' (argument {k} of '{head}', a {tname}) is not a declared object"
                                       + (f"; did you mean '{near[0]}'?" if near else ""), where.at(at)))
        elif not set(accepted) & domain.types.ancestors(own):
            raise ProblemDefinitionError.at(where.at(at), f"'{arg}' is a {own}, but argument {k} of '{head}' is a {tname}",
                                         found=repr(fact),
                                         expected=f"an object of type {tname}")
    return tuple(warnings)


def check_goal_symbols(domain: Domain, facts: list, goal: Any, objects: Any, where: DataLocation) -> None:
    """Every symbol the goal names is an object of the problem: in an initial fact, in
    ``objects`` or a domain constant (else the goal can never hold, and a solve would only say
    'unsolvable')."""
    known = {c.lower() for c in domain.constants}
    known |= {k.lower() for k in objects} if isinstance(objects, Mapping) else set()
    for fact in facts:
        for part in (fact[1:] if fact[0] != "=" else fact[1][1:]):
            if isinstance(part, str):
                known.add(part.lower())

    def walk(g: Any, path: str) -> None:
        if not isinstance(g, tuple) or not g or not isinstance(g[0], str):
            return
        head = g[0].lower()
        if head in ("and", "or", "not", "imply"):
            for i, part in enumerate(g[1:]):
                walk(part, f"{path}[{i + 1}]")
        elif head in ("exists", "forall"):
            walk(g[2], f"{path}[2]")
        else:
            for arg in g[1:]:
                if isinstance(arg, str) and not arg.startswith("?") and arg.lower() not in known:
                    near = difflib.get_close_matches(arg.lower(), sorted(known), n=1)
                    raise ProblemDefinitionError.at(
                        where.at(path), f"the goal names '{arg}', which no initial fact, 'objects' entry or "
                        "constant mentions" + (f"; did you mean '{near[0]}'?" if near else ""),
                        expected="an object of the problem")

    walk(goal, "goal")


def check_signatures(spec: StreamSpec, impls: Mapping[str, Callable[..., Any]], given: Mapping[str, Any],
                     where: DataLocation) -> None:
    """Each callable must accept its declaration's inputs (and ``fluents=`` for a fluent stream):
    a mismatch is found here, not as a TypeError on every call of a solve."""
    original = {k.lower(): k for k in given}
    for decl in [*spec.streams, *spec.functions, *spec.predicates]:
        fn = impls.get(decl.name)
        if fn is None:
            continue
        try:
            signature = inspect.signature(fn)
        except (TypeError, ValueError):  # a builtin or extension function: nothing to check
            continue
        params = decl.params
        kwargs = {"fluents": []} if getattr(decl, "fluents", ()) else {}
        try:
            signature.bind(*params, **kwargs)
        except TypeError as exc:
            need = f"{len(params)} input(s) ({' '.join(params)})" + (" and fluents=" if kwargs else "")
            raise ProblemDefinitionError.at(
                where.at(f"streams[{original.get(decl.name, decl.name)!r}]"), f"cannot take what '{decl.name}' passes it: "
                f"{exc}", found=f"{getattr(fn, '__name__', 'the function')}{signature}",
                expected=f"a callable taking {need}, as declared in {spec.filename}") from None


def declare_init_predicates(domain: Domain, init: Any, where: DataLocation, strict: bool) -> tuple[Domain, tuple[Diagnostic, ...]]:
    """``domain`` with a static predicate for each undeclared predicate of an initial fact."""
    added: dict[str, int] = {}
    warnings = []
    for i, fact in enumerate(init):
        if not isinstance(fact, tuple) or not fact or not isinstance(fact[0], str) or fact[0] == "=":
            continue
        head = fact[0].lower()
        if head in domain.predicates or head in added:
            continue
        if strict:
            raise ProblemDefinitionError.at(where.at(f"init[{i}]"), f"predicate '{fact[0]}' is not declared in the domain",
                                         expected="one of " + ", ".join(sorted(domain.predicates)))
        added[head] = len(fact) - 1
        near = difflib.get_close_matches(head, list(domain.predicates), n=1)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        warnings.append(Diagnostic(f"predicate '{fact[0]}' is not declared in the domain; "
                                   f"it is a static predicate (accepted, as PDDLStream does){hint}", where.at(f"init[{i}]")))
    if not added:
        return domain, ()
    predicates = dict(domain.predicates)
    for head, arity in added.items():
        predicates[head] = Predicate(head, tuple(TypedVar(f"?x{j}") for j in range(arity)))
    return replace(domain, predicates=predicates), tuple(warnings)


def refuse_unevaluable(domain: Domain, spec: StreamSpec, where: DataLocation) -> None:
    """A predicate or function declared with no domain can never be evaluated: refuse the problem
    if the domain's conditions or costs use it (its facts would silently never hold)."""
    if not spec.unevaluable:
        return
    from tamp.algorithms.polarity import predicate_polarity

    used = set(predicate_polarity(domain)) | cost_functions(domain)
    for name in spec.unevaluable:
        if name in used:
            raise ProblemDefinitionError.at(
                where, f"'{name}' is declared in {spec.filename} with no domain, so it can never be evaluated, "
                "but the domain uses it", expected=f"a domain for '{name}' in {spec.filename}: "
                                                   f"(:predicate ({name} ?x ...) (and (Type ?x) ...))")


def cost_functions(domain: Domain) -> set[str]:
    """The functions that actions' ``increase`` effects use."""
    from tamp.pddl.formulas import Atom, Increase, walk

    return {n.amount.predicate for a in domain.actions for n in walk(a.effect)
            if isinstance(n, Increase) and isinstance(n.amount, Atom)}


def check_fact(domain: Domain, fact: Any, where: DataLocation, allow_function: bool = False, in_goal: bool = False) -> Fact:
    if not isinstance(fact, tuple) or not fact or not isinstance(fact[0], str):
        raise ProblemDefinitionError.at(where, f"a fact must be a tuple starting with a predicate name, got {fact!r}")
    head = fact[0].lower()
    if head == "=" and allow_function:
        if len(fact) != 3 or not isinstance(fact[1], tuple) or not fact[1] or not isinstance(fact[1][0], str):
            raise ProblemDefinitionError.at(where, f"expected ('=', ('Function', arg, ...), number), got {fact!r}")
        fname = fact[1][0].lower()
        if fname not in domain.functions:
            raise ProblemDefinitionError.at(where, f"function '{fact[1][0]}' is not declared in the domain")
        if len(domain.functions[fname].params) != len(fact[1]) - 1:
            raise ProblemDefinitionError.at(where, f"'{fact[1][0]}' takes {len(domain.functions[fname].params)} "
                                         f"argument(s), got {len(fact[1]) - 1}")
        if isinstance(fact[2], bool) or not isinstance(fact[2], (int, float)):
            raise ProblemDefinitionError.at(where, f"the value of {fact[1]!r} must be a number, got {fact[2]!r}")
        if not math.isfinite(fact[2]) or fact[2] < 0:
            raise ProblemDefinitionError.at(where, f"the value of {fact[1]!r} is {fact[2]}",
                                         expected="a finite number >= 0 (costs must not shrink a plan's cost)")
        return fact
    pred = domain.predicates.get(head)
    if pred is None:
        raise ProblemDefinitionError.at(where, f"predicate '{fact[0]}' is not declared in the domain",
                                     expected="one of " + ", ".join(sorted(domain.predicates)))
    if pred.arity != len(fact) - 1:
        raise ProblemDefinitionError.at(where, f"'{fact[0]}' takes {pred.arity} argument(s), got {len(fact) - 1}: {fact!r}")
    if head in domain.derived and not in_goal:
        raise ProblemDefinitionError.at(where, f"'{fact[0]}' is a derived predicate and cannot be an initial fact")
    return fact


def check_goal(domain: Domain, goal: Any, where: DataLocation, scope: set[str]) -> None:
    if not isinstance(goal, tuple) or not goal or not isinstance(goal[0], str):
        raise ProblemDefinitionError.at(where, f"expected a fact tuple or a formula such as ('and', ...), got {goal!r}")
    head = goal[0].lower()
    if head in ("and", "or"):
        for i, part in enumerate(goal[1:]):
            check_goal(domain, part, where.at(f"[{i + 1}]"), scope)
    elif head == "not":
        if len(goal) != 2:
            raise ProblemDefinitionError.at(where, "('not', f) takes one formula")
        check_goal(domain, goal[1], where.at("[1]"), scope)
    elif head == "imply":
        if len(goal) != 3:
            raise ProblemDefinitionError.at(where, "('imply', a, b) takes two formulas")
        check_goal(domain, goal[1], where.at("[1]"), scope)
        check_goal(domain, goal[2], where.at("[2]"), scope)
    elif head in ("exists", "forall"):
        if len(goal) != 3 or not isinstance(goal[1], tuple) or not all(
                isinstance(v, str) and v.startswith("?") for v in goal[1]):
            raise ProblemDefinitionError.at(where, f"expected ('{head}', ('?x', ...), formula), got {goal!r}")
        for v in goal[1]:
            tname = v.partition(" - ")[2].strip().lower()
            if tname and tname not in domain.types:
                raise ProblemDefinitionError.at(where, f"type '{tname}' of {v.split(' - ')[0].strip()} is not declared "
                                             "in the domain", expected="a type from the domain's :types")
        check_goal(domain, goal[2], where.at("[2]"), scope | {v.split(" - ")[0].strip().lower() for v in goal[1]})
    elif head == "=":
        if len(goal) != 3:
            raise ProblemDefinitionError.at(where, "('=', a, b) takes two arguments")
    else:
        check_fact(domain, goal, where, in_goal=True)
        for arg in goal[1:]:
            if isinstance(arg, str) and arg.startswith("?") and arg.lower() not in scope:
                raise ProblemDefinitionError.at(where, f"variable '{arg}' is not bound by an enclosing exists/forall")

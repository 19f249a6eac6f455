"""Parse ``stream.pddl``: stream, test, function and external-predicate declarations.

    (define (stream NAME)
      (:stream s-ik :inputs (?b ?p ?g) :domain (and (Pose ?b ?p) (Grasp ?b ?g))
                    :outputs (?q) :certified (and (Kin ?b ?q ?p ?g) (Conf ?q)))
      (:stream t-cfree :inputs (?b ?p ?b2 ?p2) :domain (and (Pose ?b ?p) (Pose ?b2 ?p2))
                       :certified (CFree ?b ?p ?b2 ?p2))          ; a test: no outputs
      (:function (Dist ?q1 ?q2) (and (Conf ?q1) (Conf ?q2)))     ; a cost term
      (:predicate (Collides ?t ?b ?p) (and (Traj ?t) (Pose ?b ?p)))) ; an external boolean test
"""
from __future__ import annotations

import difflib
from typing import Container
from dataclasses import dataclass, replace

from tamp.errors import Diagnostic, SourceLocation
from tamp.pddl.conditional import Conditional, compile_conditional, state_predicates
from tamp.pddl.domain_parser import split_define
from tamp.pddl.formulas import And, Atom, Formula, Literal, Truth, TypedVar, signed_atoms, walk
from tamp.pddl.model import Domain, Function, Predicate
from tamp.pddl.sexpr import Symbol, SExpr, SList, parse_sexprs, short
from tamp.pddl.syntax import FormulaReader, Leniency, expect_list, fail, head_name, keyword_fields, parse_typed_list


@dataclass(frozen=True)
class StreamDecl:
    """A sampler (``outputs`` non-empty) or a test (no outputs)."""

    name: str
    inputs: tuple[str, ...]
    domain: tuple[Atom, ...]
    outputs: tuple[str, ...]
    certified: tuple[Atom, ...]
    loc: SourceLocation | None = None
    input_types: tuple[tuple[str, ...], ...] = ()
    fluents: tuple[str, ...] = ()
    """``:fluents``: predicates of the state the callable also receives (``fluents=[...]``)."""
    rule: bool = False
    """A ``:rule``: no callable; the certified facts hold wherever the domain does."""

    @property
    def params(self) -> tuple[str, ...]:
        return self.inputs

    @property
    def param_types(self) -> tuple[tuple[str, ...], ...]:
        return self.input_types or tuple(("object",) for _ in self.inputs)

    @property
    def is_test(self) -> bool:
        return not self.outputs


@dataclass(frozen=True)
class HeadDecl:
    """A declaration ``(:KIND (Head ?x ...) DOMAIN)``: a head with parameters and a domain."""

    name: str
    params: tuple[str, ...]
    domain: tuple[Atom, ...]
    loc: SourceLocation | None = None
    param_types: tuple[tuple[str, ...], ...] = ()


@dataclass(frozen=True)
class FunctionDecl(HeadDecl):
    """A cost function ``(Head ?x ...)`` evaluated in Python where ``domain`` holds."""


@dataclass(frozen=True)
class PredicateDecl(HeadDecl):
    """An external boolean predicate ``(Head ?x ...)``, true where the Python test says so."""


@dataclass(frozen=True)
class StreamSpec:
    name: str
    streams: tuple[StreamDecl, ...]
    functions: tuple[FunctionDecl, ...]
    predicates: tuple[PredicateDecl, ...]
    filename: str = "<stream>"
    warnings: tuple[Diagnostic, ...] = ()
    """What was accepted leniently, as PDDLStream would (each with its location)."""
    extra_functions: tuple[str, ...] = ()
    """``:function`` names that the domain's ``:functions`` does not list (added by :meth:`extend`)."""
    extra_predicates: tuple[tuple[str, int], ...] = ()
    """Predicates this file uses that the domain does not declare: static ones (see :meth:`extend`)."""
    unevaluable: tuple[str, ...] = ()
    """Functions and predicates declared with no domain: never evaluated (a solve needing them is refused)."""
    conditional: Conditional | None = None
    """The streams with facts that actions change in their :domain, compiled (see :mod:`tamp.pddl.conditional`)."""

    def extend(self, domain: Domain) -> Domain:
        """``domain`` with the functions and (static) predicates this file declares and the domain
        does not, and with the rules of its conditional streams."""
        if self.conditional is not None:
            domain = self.conditional.extend(domain)
        if not self.extra_functions and not self.extra_predicates:
            return domain
        functions = dict(domain.functions)
        for f in self.functions:
            if f.name in self.extra_functions:
                functions[f.name] = Function(f.name, tuple(TypedVar(p, t) for p, t in zip(f.params, f.param_types)))
        predicates = dict(domain.predicates)
        for name, arity in self.extra_predicates:
            predicates.setdefault(name, Predicate(name, tuple(TypedVar(f"?x{i}") for i in range(arity))))
        return replace(domain, functions=functions, predicates=predicates)

    def names(self) -> list[str]:
        """Every name that needs a callable, in file order (rules have none)."""
        return ([s.name for s in self.streams if not s.rule] + [f.name for f in self.functions]
                + [p.name for p in self.predicates])


STREAM_KEYS = (":inputs", ":domain", ":fluents", ":outputs", ":certified")
RULE_KEYS = (":inputs", ":domain", ":certified")
#: PDDLStream declarations tamp does not support, refused by name
UNSUPPORTED_DECLARATIONS = {
    ":optimizer": "PDDLStream optimizers (:optimizer with :variable, :constraint, :objective) are not supported",
    ":wild-stream": "':wild-stream' is no declaration: declare a :stream, whose callable may yield "
                    "tamp.WildOutput(values, facts=[...]) to give facts beyond its :certified",
}


def conjunction(f: Formula, expr: SExpr, what: str) -> tuple[Atom, ...]:
    """The atoms of a conjunction of positive atoms."""
    if isinstance(f, Truth):
        return ()
    if isinstance(f, Atom):
        return (f,)
    if isinstance(f, And) and all(isinstance(p, Atom) for p in f.parts):
        return tuple(f.parts)  # type: ignore[arg-type]
    raise fail(f"{what} must be an atom or a conjunction (and ...) of atoms", expr,
               expected="(and (Pred ?x ...) ...)")


def variable_list(expr: SExpr, what: str, domain: Domain) -> tuple[tuple[str, ...], tuple[tuple[str, ...], ...]]:
    """Variables (optionally typed, ``?b - block``) and their types."""
    lst = expect_list(expr, f"a variable list for {what}, such as (?x ?y)")
    names: list[str] = []
    types: list[tuple[str, ...]] = []
    for name, vtypes, tok in parse_typed_list(lst, True, "variable", domain.types.__contains__):
        if name in names:
            raise fail(f"variable '{tok}' appears twice in {what}", tok, expected="distinct variables")
        names.append(name)
        types.append(vtypes)
    return tuple(names), tuple(types)


def parse_streams(text: str, domain: Domain, filename: str = "<stream>", strict: bool = False) -> StreamSpec:
    """Parse stream declarations for ``domain``; errors name ``filename:line:col``.

    What PDDLStream accepts and tamp reads leniently is in the result's ``warnings``;
    with ``strict`` each of them is an error instead."""
    name, top = split_define(parse_sexprs(text, filename), "stream", filename)
    reader = _StreamDeclarations(domain, strict)
    stray: list[Symbol] = []  # a run of stray words is one warning (": TODO: domain conditions")
    for section in top.items[2:]:
        if isinstance(section, Symbol):
            stray.append(section)
            continue
        reader.stray(stray)
        stray = []
        reader.read(section)
    reader.stray(stray)
    return reader.spec(name, filename)


class _StreamDeclarations:
    """The declarations of a stream file, read one at a time."""

    def __init__(self, domain: Domain, strict: bool) -> None:
        self.domain = domain
        self.preds = {n: p.arity for n, p in domain.predicates.items()}
        self.funcs = {n: len(f.params) for n, f in domain.functions.items()}
        self.reader = FormulaReader(self.preds, objects=lambda o: o in domain.constants,
                                    types=domain.types.__contains__, functions=self.funcs)
        self.reader.lenient = self.undeclared
        self.lenient = Leniency(strict)
        self.effect_preds = effect_predicates(domain)
        self.changing = state_predicates(domain)  # predicate -> what makes it depend on the state
        self.streams: list[StreamDecl] = []
        self.functions: list[FunctionDecl] = []
        self.predicates: list[PredicateDecl] = []
        self.seen: dict[str, SExpr] = {}
        self.extra_predicates: list[tuple[str, int]] = []
        self.extra_functions: list[str] = []
        self.unevaluable: list[str] = []
        self.secs: dict[str, SList] = {}

    def undeclared(self, kind: str, name: str, arity: int, tok: SExpr) -> bool:
        """The formula reader's question: accept this undeclared name (with a warning)?"""
        if kind == "empty":
            return self.lenient(f"stream '{name}' has no :certified facts, so it can never matter", tok,
                                expected=":certified (and ...)")
        if kind != "predicate":
            return False
        near = difflib.get_close_matches(name, list(self.domain.predicates), n=1)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        self.lenient(f"predicate '{tok}' is not declared in the domain; it is a static predicate{hint}", tok,
                     expected="a predicate declared in domain.pddl (:predicates ...)")
        self.extra_predicates.append((name, arity))
        return True

    def claim(self, name: str, tok: SExpr) -> None:
        if name in self.seen:
            raise fail(f"'{name}' is declared twice", tok, expected="a unique stream, function or predicate name")
        self.seen[name] = tok

    def stray(self, words: list[Symbol]) -> None:
        """Stray text between declarations (a ':' typed for ';', say): PDDLStream skips it."""
        if words:
            self.lenient(f"stray text '{' '.join(str(w) for w in words)}' between declarations is ignored", words[0],
                         expected="a declaration such as (:stream ...), or a comment after ';'")

    def read(self, section: SExpr) -> None:
        if isinstance(section, Symbol):
            self.stray([section])
            return
        sec = expect_list(section, "a declaration such as (:stream ...)")
        key = head_name(sec)
        if key == ":stream":
            decl = parse_stream(sec, self.reader, self.domain, self.changing)
            self.claim(decl.name, sec[1])
            self.streams.append(decl)
            self.state_domain(decl, sec)
        elif key == ":rule":
            self.streams.append(parse_rule(sec, self.reader, self.domain, len(self.streams), self.changing))
            self.state_domain(self.streams[-1], sec)
        elif key in UNSUPPORTED_DECLARATIONS:
            raise fail(UNSUPPORTED_DECLARATIONS[key], sec[0],
                       expected="(:stream ...), (:rule ...), (:function ...) or (:predicate ...)")
        elif key in (":function", ":predicate"):
            self.read_headed(key, sec)
        else:
            raise fail(f"unknown declaration '{short(sec[0]) if len(sec) else '()'}'", sec[0] if len(sec) else sec,
                       expected="(:stream ...), (:rule ...), (:function ...) or (:predicate ...)")

    def read_headed(self, key: str, sec: SList) -> None:
        """``(:function (Head ?x ...) DOMAIN)`` or ``(:predicate (Head ?x ...) DOMAIN)``."""
        if len(sec) not in (2, 3) or not isinstance(sec[1], SList) or not len(sec[1]) or head_name(sec[1]) is None:
            raise fail(f"expected ({key} (Head ?x ...) DOMAIN)", sec, expected=f"({key} (Head ?x ...) (and ...))")
        head = sec[1]
        hname = head_name(head)
        assert hname is not None
        params, ptypes = variable_list(SList(head.items[1:], head.loc), hname, self.domain)
        if key == ":function":
            self.check_function_head(head, hname, len(params))
        else:
            self.check_predicate_head(head, hname, len(params))
        dom = conjunction(self.reader.condition(sec[2], set(params)), sec[2], "the domain") if len(sec) == 3 else ()
        if len(sec) == 2 and params and any(t == ("object",) for t in ptypes):
            # PDDLStream never instantiates it either; a solve that needs it is refused (problem.py)
            self.lenient(f"{key} '{head[0]}' has no domain, so it can never be evaluated; a problem whose "
                         "conditions use it is refused", sec, expected=f"({key} (Head ?x ...) (and (Type ?x) ...))")
            self.unevaluable.append(hname)
        else:
            check_bound(params, ptypes, dom, hname, sec)
        self.claim(hname, head[0])
        if key == ":function":
            self.functions.append(FunctionDecl(hname, params, dom, sec.loc, ptypes))
        else:
            self.predicates.append(PredicateDecl(hname, params, dom, sec.loc, ptypes))

    def check_function_head(self, head: SList, hname: str, arity: int) -> None:
        if hname == "total-cost":
            raise fail("'total-cost' is the plan's cost, not a stream function", head[0],
                       expected="a cost function such as (Dist ?q1 ?q2)")
        if hname not in self.funcs:
            self.lenient(f"function '{head[0]}' is not declared in the domain's :functions", head[0],
                         expected="a function declared in domain.pddl (:functions ...)")
            self.extra_functions.append(hname)
        elif self.funcs[hname] != arity:
            raise fail(f"wrong arity: '{head[0]}' takes {self.funcs[hname]} argument(s), got {arity}",
                       head, expected=f"{self.funcs[hname]} argument(s)")

    def check_predicate_head(self, head: SList, hname: str, arity: int) -> None:
        if hname not in self.preds:
            raise fail(f"predicate '{head[0]}' is not declared in the domain's :predicates", head[0],
                       expected="a predicate declared in domain.pddl (:predicates ...)")
        if self.preds[hname] != arity:
            raise fail(f"wrong arity: '{head[0]}' takes {self.preds[hname]} argument(s), got {arity}",
                       head, expected=f"{self.preds[hname]} argument(s)")
        if hname in self.effect_preds or hname in self.domain.derived:
            raise fail(f"'{head[0]}' is changed by actions or derived, so it cannot be an external predicate",
                       head[0], expected="a predicate no action changes")

    def state_domain(self, decl: StreamDecl, sec: SList) -> None:
        """A fact that actions change (or a rule derives) in a :domain makes the stream conditional
        (PDDLStream's exogenous streams): a warning at the fact says what that means."""
        changing = self.changing
        state = [a for a in decl.domain if a.predicate in changing]
        self.secs[decl.name] = sec
        if not state:
            return
        facts = " ".join(str(a) for a in state)
        self.lenient(f"the :domain of {_who(decl)} has {facts}, "
                     f"{changing[state[0].predicate]}: it is called where its static domain facts hold, and "
                     f"what it certifies holds only in states where {facts} holds (PDDLStream's exogenous streams)",
                     self.domain_fact(decl.name, state[0]),
                     expected="static facts in :domain (or this fact, for facts that hold only while it does)")

    def dependent_streams(self, conditional: Conditional) -> None:
        """A warning for each stream made conditional by another's facts in its :domain."""
        certifies = {}
        for s in self.streams:
            if s.name in conditional.streams:
                for a in s.certified:
                    certifies.setdefault(a.predicate, s.name if not s.rule else "a rule")
        for s in self.streams:
            if s.name not in conditional.streams or any(a.predicate in self.changing for a in s.domain):
                continue
            read = [a for a in s.domain if a.predicate in conditional.predicates]
            self.lenient(f"the :domain of {_who(s)} has {read[0]}, which "
                         f"{certifies[read[0].predicate]!r} certifies only for the states where its :domain holds: "
                         "what this one certifies holds only in those states too (PDDLStream's exogenous streams)",
                         self.domain_fact(s.name, read[0]), expected="static facts in :domain")

    def domain_fact(self, name: str, atom: Atom) -> SExpr:
        """Where ``atom`` of declaration ``name``'s :domain stands (or the :domain, or the declaration)."""
        sec = self.secs[name]
        dom = domain_token(sec)
        return (_atom_token(dom, atom.predicate) if dom is not None else None) or dom or sec

    def spec(self, name: str, filename: str) -> StreamSpec:
        streams, conditional = compile_conditional(tuple(self.streams), self.domain, self.changing)
        if conditional is not None:
            self.dependent_streams(conditional)
        warnings = (self.lenient.warnings + typed_list_slips([*self.streams, *self.functions, *self.predicates], self.domain)
                    + action_slips(self.domain, self.streams))
        return StreamSpec(name, streams, tuple(self.functions), tuple(self.predicates), filename,
                          tuple(warnings), tuple(self.extra_functions), tuple(dict.fromkeys(self.extra_predicates)),
                          tuple(self.unevaluable), conditional)


def parse_rule(sec: SList, reader: FormulaReader, domain: Domain, index: int,
               changing: Container[str] | None = None) -> StreamDecl:
    """``(:rule :inputs (...) :domain (...) :certified (...))``: the certified facts hold wherever
    the domain does; no callable."""
    fields = keyword_fields(sec.items[1:], RULE_KEYS, "a rule")
    name = f"rule@{index}"
    inputs, itypes = variable_list(fields[":inputs"], "the inputs of a rule", domain) if ":inputs" in fields else ((), ())
    dom = conjunction(reader.condition(fields[":domain"], set(inputs)), fields[":domain"], "the domain") \
        if ":domain" in fields else ()
    if ":certified" not in fields:
        raise fail("a rule has no :certified facts", sec, expected=":certified (and ...)")
    cert = conjunction(reader.condition(fields[":certified"], set(inputs)), fields[":certified"], "the certified facts")
    static = static_part(dom, domain, changing)
    check_bound(inputs, itypes, static, "a rule", sec, tuple(a for a in dom if a not in static))
    return StreamDecl(name, inputs, dom, (), cert, sec.loc, itypes, rule=True)


def parse_stream(sec: SList, reader: FormulaReader, domain: Domain, changing: Container[str] | None = None) -> StreamDecl:
    if len(sec) < 2 or not isinstance(sec[1], Symbol) or sec[1].name.startswith((":", "?")):
        raise fail("a stream needs a name", sec[1] if len(sec) > 1 else sec, expected="(:stream NAME :inputs ...)")
    name = sec[1].name
    fields = keyword_fields(sec.items[2:], STREAM_KEYS, f"stream '{name}'")
    fluents: tuple[str, ...] = ()
    if ":fluents" in fields:
        flist = expect_list(fields[":fluents"], "a list of fluent predicates, such as (AtPose AtGrasp)")
        names = []
        for tok in flist.items:
            if not isinstance(tok, Symbol) or tok.name.startswith(("?", ":")):
                raise fail("expected a predicate name", tok, expected="(AtPose AtGrasp ...)")
            if tok.name not in domain.predicates:
                raise fail(f"undeclared predicate '{tok}' in :fluents", tok, expected="a predicate of the domain")
            names.append(tok.name)
        fluents = tuple(names)
    inputs, itypes = variable_list(fields[":inputs"], f"the inputs of '{name}'", domain) if ":inputs" in fields else ((), ())
    outputs, _ = variable_list(fields[":outputs"], f"the outputs of '{name}'", domain) if ":outputs" in fields else ((), ())
    for out in outputs:
        if out in inputs:
            tok = next(t for t in fields[":outputs"] if isinstance(t, Symbol) and t.name == out)
            raise fail(f"output '{tok}' of stream '{name}' is also an input", tok,
                       expected="outputs that are new variables")
    dom = ()
    if ":domain" in fields:
        dom = conjunction(reader.condition(fields[":domain"], set(inputs)), fields[":domain"], "the domain")
    if ":certified" not in fields and outputs:
        raise fail(f"stream '{name}' has no :certified facts", sec, expected=":certified (and ...)")
    if ":certified" not in fields:  # a test that certifies nothing: PDDLStream accepts it
        if reader.lenient is not None:
            reader.lenient("empty", name, 0, sec)
        return StreamDecl(name, inputs, dom, outputs, (), sec.loc, itypes, fluents)
    cert = conjunction(reader.condition(fields[":certified"], set(inputs) | set(outputs)), fields[":certified"],
                       "the certified facts")
    for atom in cert:
        if atom.predicate in domain.derived or atom.predicate == "=":
            raise fail(f"stream '{name}' cannot certify '{atom.predicate}'", fields[":certified"],
                       expected="facts of basic (non-derived) predicates")
    for out in outputs:
        if not any(out in a.args for a in cert):
            raise fail(f"output '{out}' of stream '{name}' appears in no certified fact", fields[":certified"],
                       expected=f"a certified fact that mentions {out}")
    static = static_part(dom, domain, changing)
    check_bound(inputs, itypes, static, name, sec, tuple(a for a in dom if a not in static))
    return StreamDecl(name, inputs, dom, outputs, cert, sec.loc, itypes, fluents)


def static_part(dom: tuple[Atom, ...], domain: Domain, changing: Container[str] | None = None) -> tuple[Atom, ...]:
    """The facts of a stream's domain that no action changes and no rule derives (what the
    stream is called on; the others make it conditional, see :mod:`tamp.pddl.conditional`).
    ``changing``: :func:`~tamp.pddl.conditional.state_predicates` of ``domain``, if known."""
    if changing is None:
        changing = state_predicates(domain)
    return tuple(a for a in dom if a.predicate not in changing)


def _who(decl: StreamDecl) -> str:
    """How a warning names a declaration."""
    return "a rule" if decl.rule else f"stream {decl.name!r}"


def domain_token(sec: SList) -> SExpr | None:
    """The ``:domain`` value of a declaration (where a warning about it points)."""
    items = sec.items
    for i, item in enumerate(items[:-1]):
        if isinstance(item, Symbol) and item.name.lower() == ":domain":
            return items[i + 1]
    return None


def _atom_token(expr: SExpr, predicate: str) -> SExpr | None:
    """The first list in ``expr`` headed by ``predicate`` (where an error points)."""
    if not isinstance(expr, SList) or not len(expr):
        return None
    head = head_name(expr)
    if head is not None and head.lower() == predicate:
        return expr
    for item in expr.items:
        found = _atom_token(item, predicate)
        if found is not None:
            return found
    return None


def typed_list_slips(decls: list, domain: Domain | None = None) -> list[Diagnostic]:
    """Inputs typed with a symbol type where the :domain puts them at a place that only holds
    sampled values (which have no type): ``(?q ?r - room)`` types ?q as a room too, and the
    declaration can then never be instantiated on the sampled ?q."""
    sampled = sampled_positions(decls, domain)
    out = []
    for d in decls:
        for p, t in zip(d.params, d.param_types):
            if t == ("object",):
                continue
            for atom in d.domain:
                hit = next(((atom.predicate, i) for i, a in enumerate(atom.args)
                            if a == p and (atom.predicate, i) in sampled), None)
                if hit is not None:
                    out.append(Diagnostic(
                        f"input '{p}' of '{d.name}' has type '{'/'.join(t)}', but its domain fact ({atom.predicate} ...) "
                        f"holds values that '{sampled[hit]}' samples there, and sampled values have no type: "
                        f"'{d.name}' can never be instantiated on them (in a typed list every name before "
                        f"'- {t[0]}' gets that type; write '{p} - object' if that was not meant)", d.loc))
                    break
    return out


def sampled_positions(streams: list, domain: Domain | None = None) -> dict[tuple[str, int], str]:
    """(predicate, argument position) -> a stream whose outputs can stand there: where it
    certifies them, and, given the ``domain``, wherever they are carried on: by a stream's input
    (``(Near ?q table)`` certified on an input ``?q`` that ``(Conf ?q)`` gives it), by an
    action's parameter into its add effects (``move`` puts a sampled conf in ``AtConf``) and by
    a derived predicate's variable into its head."""
    sampled: dict[tuple[str, int], str] = {}
    decls = [d for d in streams if isinstance(d, StreamDecl)]
    for d in decls:
        for atom in d.certified:
            for i, a in enumerate(atom.args):
                if a in d.outputs:
                    sampled.setdefault((atom.predicate, i), d.name)
    if domain is None:
        return sampled
    flows = [(d.domain, d.certified) for d in decls]  # (atoms that give values, atoms that take them)
    flows += [(tuple(a for a, positive in signed_atoms(a.precondition) if positive),
               tuple(n.atom for n in walk(a.effect) if isinstance(n, Literal) and not n.negated)) for a in domain.actions]
    flows += [(tuple(a for a, positive in signed_atoms(x.body) if positive), (Atom(x.head, tuple(v.name for v in x.params)),))
              for x in domain.axioms]
    changed = True
    while changed:
        changed = False
        for given, taken in flows:
            carried = {}
            for atom in given:
                for i, a in enumerate(atom.args):
                    if (atom.predicate, i) in sampled:
                        carried.setdefault(a, sampled[(atom.predicate, i)])
            for atom in taken:
                for j, b in enumerate(atom.args):
                    if b in carried and (atom.predicate, j) not in sampled:
                        sampled[(atom.predicate, j)] = carried[b]
                        changed = True
    return sampled


def action_slips(domain: Domain, streams: list) -> list[Diagnostic]:
    """The same slip in an action's parameters: ``:parameters (?q ?n - nozzle)`` types ?q as a
    nozzle too, and a precondition that gets ?q from a sampler then never holds (the action can
    never apply; the solve says unsolvable)."""
    sampled = sampled_positions(streams, domain)
    out = []
    for action in domain.actions:
        typed = {v.name: v.types for v in action.params if v.types != ("object",)}
        if not typed:
            continue
        for node in walk(action.precondition):
            if not isinstance(node, Atom):
                continue
            hit = next(((i, a) for i, a in enumerate(node.args) if a in typed and (node.predicate, i) in sampled), None)
            if hit is None:
                continue
            i, p = hit
            t = typed.pop(p)
            out.append(Diagnostic(
                f"parameter '{p}' of action '{action.name}' has type '{'/'.join(t)}', but its precondition "
                f"({node.predicate} ...) holds values that '{sampled[(node.predicate, i)]}' samples there, and "
                f"sampled values have no type: '{action.name}' can never apply to them (in a typed list every "
                f"name before '- {t[0]}' gets that type; write '{p} - object' if that was not meant)",
                getattr(node, "loc", None)))
    return out


def check_bound(params: tuple[str, ...], types: tuple[tuple[str, ...], ...], dom: tuple[Atom, ...],
                name: str, sec: SList, state: tuple[Atom, ...] = ()) -> None:
    """Every input is mentioned by a domain fact or has a declared type, so it can be instantiated."""
    mentioned = {a for atom in dom for a in atom.args}
    for p, t in zip(params, types):
        if p not in mentioned and t == ("object",):
            in_state = any(p in atom.args for atom in state)
            why = ("is constrained only by facts that actions change (a stream is called on the static "
                   "facts of its :domain)" if in_state else "is neither typed nor constrained by its :domain")
            raise fail(f"input '{p}' of '{name}' {why}, so it can never be instantiated", sec,
                       expected=f"a static domain fact that mentions {p}, or a type: {p} - TYPE")


def effect_predicates(domain: Domain) -> set[str]:
    """The predicates that some action adds or deletes."""
    return {n.atom.predicate for a in domain.actions for n in walk(a.effect) if isinstance(n, Literal)}


__all__ = ["FunctionDecl", "PredicateDecl", "StreamDecl", "StreamSpec", "parse_streams"]

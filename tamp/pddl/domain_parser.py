"""Parse a PDDL domain into a :class:`~tamp.pddl.model.Domain`."""
from __future__ import annotations

from tamp.errors import PDDLError, SourceLocation, UnsupportedFeatureError
from tamp.pddl.formulas import AndEffect, Exists, Truth, TypedVar, free_variables, signed_atoms
from tamp.pddl.model import Action, Axiom, Domain, Function, Predicate, TypeHierarchy
from tamp.pddl.sexpr import Symbol, SExpr, SList, parse_sexprs, short
from tamp.pddl.syntax import (
    KNOWN_UNSUPPORTED, SUPPORTED_REQUIREMENTS, FormulaReader, Leniency, expect_list,
    expect_name, fail, head_name, keyword_fields, parse_typed_list,
)

DOMAIN_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions", ":action", ":derived")
UNSUPPORTED_SECTIONS = {
    ":durative-action": ":durative-actions", ":process": ":processes", ":event": ":events",
    ":constraints": ":constraints",
}


def split_define(exprs: list[SExpr], kind: str, filename: str) -> tuple[str, SList]:
    """Check ``(define (KIND name) ...)`` and return the name and the define list."""
    if not exprs:
        raise PDDLError("empty file: no definition in it", SourceLocation(filename, 1, 1),
                        expected=f"(define ({kind} NAME) ...)")
    if len(exprs) > 1:
        raise fail("unexpected text after the end of the definition", exprs[1], expected="the end of the file")
    top = exprs[0]
    if not isinstance(top, SList) or head_name(top) != "define":
        raise fail("expected (define ...)", top, expected=f"(define ({kind} NAME) ...)")
    if len(top) < 2 or not isinstance(top[1], SList) or head_name(top[1]) != kind or len(top[1]) != 2:
        where = top[1] if len(top) > 1 else top
        raise fail(f"expected ({kind} NAME)", where, expected=f"({kind} NAME)")
    return expect_name(top[1][1], f"a {kind} name"), top


def parse_domain(text: str, filename: str = "<domain>", strict: bool = False) -> Domain:
    """Parse domain text; errors name ``filename:line:col``.

    What PDDLStream accepts is accepted with a warning (``Domain.warnings``): a predicate declared
    twice with the same arity, a cost function used in ``increase`` but not declared, a derived
    predicate missing from ``:predicates``. With ``strict`` they are errors."""
    name, top = split_define(parse_sexprs(text, filename), "domain", filename)
    sections = [expect_list(section, "a domain section such as (:predicates ...)") for section in top.items[2:]]
    reader = _DomainSections(strict)
    for sec in sections:  # types first: the other sections may name them in any order
        if head_name(sec) == ":types":
            reader.declare_types(sec)
    seen: set[str] = set()
    for sec in sections:
        key = _section_key(sec)
        if key in seen and key not in (":action", ":derived"):
            raise fail(f"duplicate section {key}", sec[0], expected="each section once")
        seen.add(key)
        reader.read(key, sec)
    return reader.domain(name, filename, sections)


def _section_key(sec: SList) -> str:
    key = head_name(sec)
    if key in UNSUPPORTED_SECTIONS:
        raise UnsupportedFeatureError(
            f"{key} is not supported ({UNSUPPORTED_SECTIONS[key]})", sec.loc, found=short(sec),
            expected="one of " + ", ".join(DOMAIN_SECTIONS))
    if key not in DOMAIN_SECTIONS:
        raise fail(f"unknown domain section '{sec[0] if len(sec) else '()'}'", sec[0] if len(sec) else sec,
                   expected="one of " + ", ".join(DOMAIN_SECTIONS))
    return key


class _DomainSections:
    """What a domain's sections declare, read one section at a time."""

    def __init__(self, strict: bool) -> None:
        self.lenient = Leniency(strict)
        self.requirements: set[str] = set()
        self.parents: dict[str, tuple[str, ...]] = {}
        self.constants: dict[str, str] = {}
        self.predicates: dict[str, Predicate] = {}
        self.functions: dict[str, Function] = {}
        self.action_exprs: list[SList] = []
        self.axiom_exprs: list[SList] = []
        self.in_axiom = False

    def declared(self, name: str) -> bool:
        """Whether ``name`` is a type (declared, a declared type's parent, or ``object``)."""
        return name == "object" or name in self.parents or any(name in ps for ps in self.parents.values())

    def declare_types(self, sec: SList) -> None:
        for tname, tparents, _ in parse_typed_list(SList(sec.items[1:], sec.loc), False, "type"):
            if tname == "object" and tparents == ("object",):
                continue
            self.parents[tname] = tuple(dict.fromkeys(self.parents.get(tname, ()) + tparents))

    def read(self, key: str, sec: SList) -> None:
        body = SList(sec.items[1:], sec.loc)
        if key == ":requirements":
            self.read_requirements(body)
        elif key == ":types":
            for _, tparents, _ in parse_typed_list(body, False, "type"):
                for parent in tparents:
                    if parent != "object" and parent not in self.parents:
                        self.parents[parent] = ("object",)  # a parent used but not listed is a type too
        elif key == ":constants":
            for cname, ctypes, _ in parse_typed_list(body, False, "constant", self.declared):
                self.constants[cname] = ctypes[0]
        elif key == ":predicates":
            for pexpr in body.items:
                self.read_predicate(pexpr)
        elif key == ":functions":
            self.read_functions(list(body.items))
        elif key == ":action":
            self.action_exprs.append(sec)
        elif key == ":derived":
            self.axiom_exprs.append(sec)

    def read_requirements(self, body: SList) -> None:
        for req in body.items:
            if not isinstance(req, Symbol) or not req.name.startswith(":"):
                raise fail("expected a requirement keyword", req, expected="a requirement such as :strips")
            if req.name in KNOWN_UNSUPPORTED:
                raise UnsupportedFeatureError(
                    f"requirement {req.name} is not supported", req.loc, found=str(req),
                    expected="a subset of " + " ".join(sorted(SUPPORTED_REQUIREMENTS)))
            if req.name not in SUPPORTED_REQUIREMENTS:
                raise fail(f"unknown requirement '{req}'", req,
                           expected="one of " + " ".join(sorted(SUPPORTED_REQUIREMENTS)))
            self.requirements.add(req.name)

    def params_of(self, expr: SList) -> tuple[TypedVar, ...]:
        return tuple(TypedVar(n, t) for n, t, _ in
                     parse_typed_list(SList(expr.items[1:], expr.loc), True, "variable", self.declared))

    def read_predicate(self, pexpr: SExpr) -> None:
        pl = expect_list(pexpr, "a predicate declaration such as (on ?x ?y)")
        pname = expect_name(pl[0], "a predicate name") if len(pl) else None
        if pname is None:
            raise fail("empty predicate declaration", pl, expected="(name ?x ...)")
        params = self.params_of(pl)
        if pname in self.predicates:
            if self.predicates[pname].arity != len(params):  # which one is meant? an error, always
                raise fail(f"predicate '{pname}' declared twice, with {self.predicates[pname].arity} and "
                           f"{len(params)} argument(s)", pl[0], expected="a new predicate name")
            self.lenient(f"predicate '{pname}' declared twice", pl[0], expected="a new predicate name")
            return
        self.predicates[pname] = Predicate(pname, params)

    def read_functions(self, items: list[SExpr]) -> None:
        i = 0
        while i < len(items):
            fexpr = expect_list(items[i], "a function declaration such as (total-cost)")
            fname = expect_name(fexpr[0], "a function name") if len(fexpr) else None
            if fname is None:
                raise fail("empty function declaration", fexpr, expected="(name ?x ...)")
            self.functions[fname] = Function(fname, self.params_of(fexpr))
            i += 1
            if i < len(items) and isinstance(items[i], Symbol) and items[i].name == "-":
                if i + 1 >= len(items) or not isinstance(items[i + 1], Symbol) or items[i + 1].name != "number":
                    raise UnsupportedFeatureError(
                        "only numeric functions are supported", items[i].loc,
                        found=short(items[i + 1]) if i + 1 < len(items) else "-", expected="- number")
                i += 2

    def undeclared(self, kind: str, what: str, arity: int, tok: SExpr) -> bool:
        """The formula reader's question: accept this undeclared name (with a warning)?"""
        if kind == "variable":  # free in a derived predicate's body: existential, as in FD's translator
            return self.in_axiom and self.lenient(f"variable '{what}' is not bound in this derived predicate",
                                                  tok, expected="a parameter of the derived predicate or quantifier")
        if kind != "function":
            return False  # an undeclared predicate in the domain is most likely a typo: an error
        self.lenient(f"cost function '{what}' is not declared in :functions", tok,
                     expected="a function declared in :functions")
        self.functions[what] = Function(what, tuple(TypedVar(f"?x{i}") for i in range(arity)))
        return True

    def declare_derived_heads(self, reader: FormulaReader) -> None:
        """Derived predicates missing from :predicates (PDDLStream declares them) become declared."""
        for aexpr in self.axiom_exprs:
            head = aexpr[1] if len(aexpr) == 3 and isinstance(aexpr[1], SList) and len(aexpr[1]) else None
            hname = head_name(head) if head is not None else None
            if hname is not None and hname not in self.predicates and not hname.startswith((":", "?")):
                self.lenient(f"derived predicate '{short(head)}' is not declared in :predicates", head,
                             expected="a predicate declared in :predicates")
                self.predicates[hname] = Predicate(hname, self.params_of(head))
                reader.predicates[hname] = self.predicates[hname].arity

    def domain(self, name: str, filename: str, sections: list[SList]) -> Domain:
        """The domain: types checked for cycles, then the actions and derived predicates read."""
        types = TypeHierarchy(self.parents)
        for tname, tparents in self.parents.items():  # a type may not be its own ancestor
            if tname in tparents or any(tname in types.ancestors(p) for p in tparents if p != tname):
                section = next(sec for sec in sections if head_name(sec) == ":types")
                raise fail(f"type '{tname}' is its own ancestor (a cycle in :types)", section,
                           expected="a type hierarchy without cycles")
        reader = FormulaReader({n: p.arity for n, p in self.predicates.items()},
                               objects=lambda o: o in self.constants, types=lambda t: t in types,
                               functions={n: len(f.params) for n, f in self.functions.items()})
        reader.lenient = self.undeclared
        self.declare_derived_heads(reader)
        actions = tuple(parse_action(a, reader) for a in self.action_exprs)
        names = [a.name for a in actions]
        for a, expr in zip(actions, self.action_exprs):
            if names.count(a.name) > 1:
                raise fail(f"action '{a.name}' defined twice", expr[1], expected="a unique action name")
        self.in_axiom = True
        axioms = tuple(parse_axiom(a, reader, self.predicates) for a in self.axiom_exprs)
        self.in_axiom = False
        check_stratified(axioms, self.axiom_exprs)
        return Domain(name, frozenset(self.requirements), types, self.constants, self.predicates, self.functions,
                      actions, axioms, filename, tuple(self.lenient.warnings))


def parse_action(expr: SList, reader: FormulaReader) -> Action:
    if len(expr) < 2:
        raise fail("an action needs a name", expr, expected="(:action NAME :parameters (...) ...)")
    name = expect_name(expr[1], "an action name")
    fields = keyword_fields(expr.items[2:], (":parameters", ":precondition", ":effect"), f"action '{name}'")
    params: tuple[TypedVar, ...] = ()
    if ":parameters" in fields:
        params = reader.params(fields[":parameters"], set())
        seen = set()
        for p in params:
            if p.name in seen:
                raise fail(f"parameter '{p.name}' appears twice", fields[":parameters"], expected="distinct parameter names")
            seen.add(p.name)
    scope = {p.name for p in params}
    pre = reader.condition(fields[":precondition"], scope) if ":precondition" in fields else Truth()
    eff = reader.effect(fields[":effect"], scope) if ":effect" in fields else AndEffect(())
    return Action(name, params, pre, eff)


def check_stratified(axioms: tuple[Axiom, ...], exprs: list[SList]) -> None:
    """A derived predicate may not depend on its own negation (through other derived ones): the
    error points at the rule with the negative dependency."""
    heads = {ax.head for ax in axioms}
    edges: dict[str, set[str]] = {}
    negative: list[tuple[str, str, SList]] = []

    for ax, expr in zip(axioms, exprs):
        for atom, positive in signed_atoms(ax.body, universal_negates=True):
            if atom.predicate in heads:
                edges.setdefault(ax.head, set()).add(atom.predicate)
                if not positive:
                    negative.append((ax.head, atom.predicate, expr))

    def reaches(start: str, goal: str) -> bool:
        seen, todo = set(), [start]
        while todo:
            p = todo.pop()
            if p == goal:
                return True
            if p not in seen:
                seen.add(p)
                todo.extend(edges.get(p, ()))
        return False

    for head, dep, expr in negative:
        if reaches(dep, head):
            raise fail(f"derived predicates are not stratified: '{head}' depends on its own negation "
                       f"(through the negation of '{dep}')", expr, expected="derived predicates whose negations do "
                       "not depend back on them")


def parse_axiom(expr: SList, reader: FormulaReader, predicates: dict[str, Predicate]) -> Axiom:
    if len(expr) != 3:
        raise fail("expected (:derived (PREDICATE ?x ...) CONDITION)", expr, expected="(:derived (p ?x) CONDITION)")
    head = expect_list(expr[1], "the derived predicate, such as (p ?x)")
    hname = expect_name(head[0], "a predicate name") if len(head) else None
    if hname is None or hname not in predicates:
        raise fail(f"undeclared derived predicate '{short(head)}'", head, expected="a predicate declared in :predicates")
    params = tuple(TypedVar(n, t) for n, t, _ in parse_typed_list(SList(head.items[1:], head.loc), True, "variable", reader.is_type))
    if len(params) != predicates[hname].arity:
        raise fail(f"wrong arity: '{hname}' takes {predicates[hname].arity} argument(s)", head,
                   expected=f"{predicates[hname].arity} argument(s)")
    if any(p.types == ("object",) for p in params):
        params = tuple(p if p.types != ("object",) else TypedVar(p.name, predicates[hname].params[i].types)
                       for i, p in enumerate(params))
    body = reader.condition(expr[2], {p.name for p in params})
    free = sorted(free_variables(body) - {p.name for p in params})
    if free:  # accepted leniently (a warning was given): they are existentially quantified
        body = Exists(tuple(TypedVar(v) for v in free), body)
    return Axiom(hname, params, body)

"""Parse a PDDL domain into a :class:`~tamp.pddl.model.Domain`."""
from __future__ import annotations

from tamp.errors import Diagnostic, PDDLError, UnsupportedFeatureError
from tamp.pddl.formulas import AndEffect, Exists, Truth, TypedVar, free_variables, signed_atoms
from tamp.pddl.model import Action, Axiom, Domain, Function, Predicate, TypeHierarchy
from tamp.pddl.sexpr import Symbol, SExpr, SList, parse_sexprs, short
from tamp.pddl.syntax import (
    KNOWN_UNSUPPORTED, SUPPORTED_REQUIREMENTS, FormulaReader, expect_list,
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
        raise PDDLError(f"{filename}: empty file", None, expected=f"(define ({kind} NAME) ...)")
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
    warnings: list[Diagnostic] = []

    def lenient(message: str, tok: SExpr, expected: str) -> bool:
        if strict:
            raise fail(message, tok, expected=expected)
        warnings.append(Diagnostic(message + " (accepted, as PDDLStream does)", tok.loc))
        return True

    requirements: set[str] = set()
    parents: dict[str, tuple[str, ...]] = {}
    constants: dict[str, str] = {}
    predicates: dict[str, Predicate] = {}
    functions: dict[str, Function] = {}
    action_exprs: list[SList] = []
    axiom_exprs: list[SList] = []
    seen_sections: set[str] = set()

    for section in top.items[2:]:
        sec = expect_list(section, "a domain section such as (:predicates ...)")
        if head_name(sec) == ":types":
            for tname, tparents, tok in parse_typed_list(SList(sec.items[1:], sec.loc), False, "type"):
                if tname == "object" and tparents == ("object",):
                    continue
                parents[tname] = tuple(dict.fromkeys(parents.get(tname, ()) + tparents))
    declared = set(parents) | {t for ps in parents.values() for t in ps} | {"object"}
    for section in top.items[2:]:
        sec = expect_list(section, "a domain section such as (:predicates ...)")
        key = head_name(sec)
        if key in UNSUPPORTED_SECTIONS:
            raise UnsupportedFeatureError(
                f"{key} is not supported ({UNSUPPORTED_SECTIONS[key]})", sec.loc, found=short(sec),
                expected="one of " + ", ".join(DOMAIN_SECTIONS))
        if key not in DOMAIN_SECTIONS:
            raise fail(f"unknown domain section '{sec[0] if len(sec) else '()'}'", sec[0] if len(sec) else sec,
                       expected="one of " + ", ".join(DOMAIN_SECTIONS))
        if key in seen_sections and key not in (":action", ":derived"):
            raise fail(f"duplicate section {key}", sec[0], expected="each section once")
        seen_sections.add(key)
        body = sec.items[1:]
        if key == ":requirements":
            for req in body:
                if not isinstance(req, Symbol) or not req.name.startswith(":"):
                    raise fail("expected a requirement keyword", req, expected="a requirement such as :strips")
                if req.name in KNOWN_UNSUPPORTED:
                    raise UnsupportedFeatureError(
                        f"requirement {req.name} is not supported", req.loc, found=str(req),
                        expected="a subset of " + " ".join(sorted(SUPPORTED_REQUIREMENTS)))
                if req.name not in SUPPORTED_REQUIREMENTS:
                    raise fail(f"unknown requirement '{req}'", req,
                               expected="one of " + " ".join(sorted(SUPPORTED_REQUIREMENTS)))
                requirements.add(req.name)
        elif key == ":types":
            for tname, tparents, tok in parse_typed_list(SList(tuple(body), sec.loc), False, "type"):
                for parent in tparents:
                    if parent != "object" and parent not in parents:
                        parents[parent] = ("object",)  # a parent used but not listed is a type too
        elif key == ":constants":
            for cname, ctypes, tok in parse_typed_list(SList(tuple(body), sec.loc), False, "constant", declared.__contains__):
                constants[cname] = ctypes[0]
        elif key == ":predicates":
            for pexpr in body:
                pl = expect_list(pexpr, "a predicate declaration such as (on ?x ?y)")
                pname = expect_name(pl[0], "a predicate name") if len(pl) else None
                if pname is None:
                    raise fail("empty predicate declaration", pl, expected="(name ?x ...)")
                params = tuple(TypedVar(n, t) for n, t, _ in
                               parse_typed_list(SList(pl.items[1:], pl.loc), True, "variable", declared.__contains__))
                if pname in predicates:
                    if predicates[pname].arity != len(params):  # which one is meant? an error, always
                        raise fail(f"predicate '{pname}' declared twice, with {predicates[pname].arity} and "
                                   f"{len(params)} argument(s)", pl[0], expected="a new predicate name")
                    lenient(f"predicate '{pname}' declared twice", pl[0], expected="a new predicate name")
                    continue
                predicates[pname] = Predicate(pname, params)
        elif key == ":functions":
            items = list(body)
            i = 0
            while i < len(items):
                fexpr = expect_list(items[i], "a function declaration such as (total-cost)")
                fname = expect_name(fexpr[0], "a function name") if len(fexpr) else None
                if fname is None:
                    raise fail("empty function declaration", fexpr, expected="(name ?x ...)")
                params = tuple(TypedVar(n, t) for n, t, _ in
                               parse_typed_list(SList(fexpr.items[1:], fexpr.loc), True, "variable", declared.__contains__))
                functions[fname] = Function(fname, params)
                i += 1
                if i < len(items) and isinstance(items[i], Symbol) and items[i].name == "-":
                    if i + 1 >= len(items) or not isinstance(items[i + 1], Symbol) or items[i + 1].name != "number":
                        raise UnsupportedFeatureError(
                            "only numeric functions are supported", items[i].loc,
                            found=short(items[i + 1]) if i + 1 < len(items) else "-", expected="- number")
                    i += 2
        elif key == ":action":
            action_exprs.append(sec)
        elif key == ":derived":
            axiom_exprs.append(sec)

    types = TypeHierarchy(parents)
    for tname in parents:  # a type may not be its own ancestor
        if any(tname in types.ancestors(p) for p in parents[tname] if p != tname) or tname in parents[tname]:
            section = next(sec for sec in top.items[2:] if isinstance(sec, SList) and head_name(sec) == ":types")
            raise fail(f"type '{tname}' is its own ancestor (a cycle in :types)", section,
                       expected="a type hierarchy without cycles")

    reader = FormulaReader(
        {n: p.arity for n, p in predicates.items()},
        objects=lambda o: o in constants,
        types=lambda t: t in types,
        functions={n: len(f.params) for n, f in functions.items()},
    )

    in_axiom: list[bool] = [False]

    def undeclared(kind: str, what: str, arity: int, tok: SExpr) -> bool:
        if kind == "variable":  # free in a derived predicate's body: existential, as in FD's translator
            return in_axiom[0] and lenient(f"variable '{what}' is not bound in this derived predicate",
                                           tok, expected="a parameter of the derived predicate or quantifier")
        if kind != "function":
            return False  # an undeclared predicate in the domain is most likely a typo: an error
        lenient(f"cost function '{what}' is not declared in :functions", tok,
                expected="a function declared in :functions")
        functions[what] = Function(what, tuple(TypedVar(f"?x{i}") for i in range(arity)))
        return True

    reader.lenient = undeclared
    for aexpr in axiom_exprs:  # derived predicates missing from :predicates (PDDLStream declares them)
        head = aexpr[1] if len(aexpr) == 3 and isinstance(aexpr[1], SList) and len(aexpr[1]) else None
        hname = head_name(head) if head is not None else None
        if hname is not None and hname not in predicates and not hname.startswith((":", "?")):
            lenient(f"derived predicate '{short(head)}' is not declared in :predicates", head,
                    expected="a predicate declared in :predicates")
            predicates[hname] = Predicate(hname, tuple(TypedVar(n, t) for n, t, _ in parse_typed_list(
                SList(head.items[1:], head.loc), True, "variable", declared.__contains__)))
            reader.predicates[hname] = predicates[hname].arity
    actions = tuple(parse_action(a, reader) for a in action_exprs)
    names = [a.name for a in actions]
    for a, expr in zip(actions, action_exprs):
        if names.count(a.name) > 1:
            raise fail(f"action '{a.name}' defined twice", expr[1], expected="a unique action name")
    in_axiom[0] = True
    axioms = tuple(parse_axiom(a, reader, predicates) for a in axiom_exprs)
    in_axiom[0] = False
    check_stratified(axioms, axiom_exprs)
    return Domain(name, frozenset(requirements), types, constants, predicates, functions,
                  actions, axioms, filename, tuple(warnings))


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

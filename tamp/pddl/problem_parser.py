"""Parse a PDDL problem against its domain into a :class:`~tamp.pddl.model.Problem`."""
from __future__ import annotations

import math

from tamp.errors import UnsupportedFeatureError
from tamp.pddl.domain_parser import split_define
from tamp.pddl.formulas import And, Atom, Truth
from tamp.pddl.model import Domain, Problem
from tamp.pddl.sexpr import Symbol, SList, parse_sexprs, short
from tamp.pddl.syntax import FormulaReader, expect_list, expect_name, fail, head_name, parse_typed_list

PROBLEM_SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric")


def parse_problem(text: str, domain: Domain, filename: str = "<problem>") -> Problem:
    """Parse problem text for ``domain``; errors name ``filename:line:col``."""
    name, top = split_define(parse_sexprs(text, filename), "problem", filename)
    sections = problem_sections(top)
    domain_name = domain.name
    if ":domain" in sections:
        sec = sections[":domain"]
        if len(sec) != 2:
            raise fail("expected (:domain NAME)", sec, expected="(:domain NAME)")
        domain_name = expect_name(sec[1], "a domain name")
        if domain_name != domain.name:
            raise fail(f"problem is for domain '{domain_name}', but the domain is '{domain.name}'", sec[1],
                       expected=f"(:domain {domain.name})")
    objects: dict[str, str] = dict(domain.constants)
    if ":objects" in sections:
        sec = sections[":objects"]
        for oname, otypes, _ in parse_typed_list(SList(sec.items[1:], sec.loc), False, "object",
                                                 domain.types.__contains__):
            objects[oname] = otypes[0]
    reader = FormulaReader(
        {n: p.arity for n, p in domain.predicates.items()},
        objects=objects.__contains__, types=domain.types.__contains__,
        functions={n: len(f.params) for n, f in domain.functions.items()})
    init: set[Atom] = set()
    values: dict[tuple[str, ...], float] = {}
    for fact in sections[":init"].items[1:] if ":init" in sections else ():
        fl = expect_list(fact, "an initial fact such as (on a b)")
        if head_name(fl) == "=":
            key, number = init_value(fl, domain, reader)
            values[key] = number
        else:
            init.add(init_fact(fl, domain, reader))
    if ":goal" not in sections:
        raise fail("problem has no :goal", top, expected="(:goal CONDITION)")
    gsec = sections[":goal"]
    if len(gsec) != 2:
        raise fail("expected (:goal CONDITION)", gsec, expected="(:goal CONDITION)")
    goal = reader.condition(gsec[1], set())
    metric = ":metric" in sections and check_metric(sections[":metric"])
    if isinstance(goal, Truth):
        goal = And(())
    return Problem(name, domain_name, objects, frozenset(init), values, goal, metric, filename)


def problem_sections(top: SList) -> dict[str, SList]:
    """The problem's sections by keyword; unknown, unsupported and repeated ones are errors."""
    sections: dict[str, SList] = {}
    for section in top.items[2:]:
        sec = expect_list(section, "a problem section such as (:init ...)")
        key = head_name(sec)
        if key not in PROBLEM_SECTIONS:
            if key in (":constraints", ":timed-initial-literals"):
                raise UnsupportedFeatureError(f"{key} is not supported", sec.loc, found=short(sec),
                                              expected="one of " + ", ".join(PROBLEM_SECTIONS))
            raise fail(f"unknown problem section '{short(sec[0]) if len(sec) else '()'}'", sec[0] if len(sec) else sec,
                       expected="one of " + ", ".join(PROBLEM_SECTIONS))
        if key in sections:
            raise fail(f"duplicate section {key}", sec[0], expected="each section once")
        sections[key] = sec
    return sections


def init_value(fl: SList, domain: Domain, reader: FormulaReader) -> tuple[tuple[str, ...], float]:
    """``(= (f a b) 3)`` in :init: the function key and its value, a finite number >= 0."""
    if len(fl) != 3 or not isinstance(fl[1], SList) or not isinstance(fl[2], Symbol):
        raise fail("expected (= (function args) NUMBER)", fl, expected="(= (f a b) 3)")
    fexpr = fl[1]
    fname = head_name(fexpr)
    if fname not in domain.functions:
        raise fail(f"undeclared function '{short(fexpr)}'", fexpr, expected="a function declared in :functions")
    arity = len(domain.functions[fname].params)
    if arity != len(fexpr) - 1:
        raise fail(f"wrong arity: '{fname}' takes {arity} argument(s)", fexpr, expected=f"{arity} argument(s)")
    args = tuple(reader.term(t, set()) for t in fexpr.items[1:])
    try:
        number = float(fl[2].name)
    except ValueError:
        raise fail("expected a number", fl[2], expected="a number") from None
    if not math.isfinite(number) or number < 0:  # a search with them may never end
        raise fail(f"the cost {fl[2].name} is not a finite number >= 0", fl[2], expected="a finite number >= 0")
    return (fname,) + args, number


def init_fact(fl: SList, domain: Domain, reader: FormulaReader) -> Atom:
    """A ground atom of :init over a basic (non-derived) predicate."""
    head = head_name(fl)
    if head == "not":
        raise fail("'not' is not allowed in :init (facts not listed are false)", fl, expected="a ground atom")
    if head == "at" and "at" not in domain.predicates:
        raise UnsupportedFeatureError("timed initial literals are not supported", fl.loc, found=short(fl),
                                      expected="a ground atom")
    if head is None or head.startswith(":"):
        raise fail("expected an initial fact", fl, expected="(predicate obj ...)")
    atom = reader.atom(fl, set())
    if atom.predicate == "=":
        raise fail("equality cannot be an initial fact", fl, expected="a ground atom")
    if atom.predicate in domain.derived:
        raise fail(f"derived predicate '{atom.predicate}' cannot be an initial fact", fl,
                   expected="a basic (non-derived) predicate")
    return atom


def check_metric(msec: SList) -> bool:
    """True for ``(:metric minimize (total-cost))``, the one metric supported; else an error."""
    ok = (len(msec) == 3 and isinstance(msec[1], Symbol) and msec[1].name == "minimize"
          and isinstance(msec[2], SList) and len(msec[2]) == 1 and head_name(msec[2]) == "total-cost")
    if not ok:
        raise UnsupportedFeatureError("only (:metric minimize (total-cost)) is supported", msec.loc,
                                      found=short(msec), expected="(:metric minimize (total-cost))")
    return True

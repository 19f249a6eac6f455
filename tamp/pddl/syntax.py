"""Shared helpers for reading PDDL constructs out of S-expressions."""
from __future__ import annotations

from typing import Callable

from tamp.errors import Diagnostic, PDDLError, SourceLocation, UnsupportedFeatureError
from tamp.pddl.formulas import (
    And, Atom, Effect, AndEffect, Exists, ForAll, ForAllEffect, Formula, Imply, Increase,
    Literal, Not, Or, Truth, TypedVar, When,
)
from tamp.pddl.sexpr import Symbol, SExpr, SList, short

SUPPORTED_REQUIREMENTS = frozenset({
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
    ":equality", ":existential-preconditions", ":universal-preconditions",
    ":quantified-preconditions", ":conditional-effects", ":adl", ":derived-predicates",
    ":action-costs",
})
KNOWN_UNSUPPORTED = frozenset({
    ":durative-actions", ":numeric-fluents", ":fluents", ":object-fluents", ":time",
    ":timed-initial-literals", ":preferences", ":constraints", ":duration-inequalities",
    ":continuous-effects", ":processes", ":events",
})


def fail(message: str, expr: SExpr | SourceLocation, expected: str | None = None) -> PDDLError:
    """A PDDLError at ``expr`` showing its text."""
    if isinstance(expr, SourceLocation):
        return PDDLError(message, expr, expected=expected)
    return PDDLError(message, expr.loc, found=short(expr), expected=expected)


class Leniency:
    """What PDDLStream accepts and tamp reads leniently: a warning each, or an error under ``strict``."""

    def __init__(self, strict: bool) -> None:
        self.strict = strict
        self.warnings: list[Diagnostic] = []

    def __call__(self, message: str, tok: SExpr, expected: str) -> bool:
        if self.strict:
            raise fail(message, tok, expected=expected)
        self.warnings.append(Diagnostic(message + " (accepted, as PDDLStream does)", tok.loc))
        return True


def expect_list(expr: SExpr, what: str) -> SList:
    if not isinstance(expr, SList):
        raise fail(f"expected {what}", expr, expected=what)
    return expr


def expect_name(expr: SExpr, what: str) -> str:
    if not isinstance(expr, Symbol) or expr.name.startswith(("?", ":")):
        raise fail(f"expected {what}", expr, expected=what)
    return expr.name


def keyword_fields(parts: tuple[SExpr, ...], allowed: tuple[str, ...], what: str) -> dict[str, SExpr]:
    """``:key value :key value ...`` as a dict; ``what`` names the construct in errors ("action 'go'")."""
    fields: dict[str, SExpr] = {}
    i = 0
    while i < len(parts):
        key = parts[i]
        if not isinstance(key, Symbol) or key.name not in allowed:
            raise fail(f"unexpected '{short(key)}' in {what}", key, expected="one of " + ", ".join(allowed))
        if key.name in fields:
            raise fail(f"duplicate {key.name} in {what}", key, expected="each keyword once")
        if i + 1 >= len(parts):
            raise fail(f"{key.name} has no value", key, expected=f"a value after {key.name}")
        fields[key.name] = parts[i + 1]
        i += 2
    return fields


def head_name(expr: SList) -> str | None:
    return expr[0].name if len(expr) and isinstance(expr[0], Symbol) else None


def parse_typed_list(
    expr: SList, variables: bool, what: str, is_type: Callable[[str], bool] | None = None,
) -> list[tuple[str, tuple[str, ...], Symbol]]:
    """``a b - t c - (either u v) d`` -> [(name, types, token)]; untyped names get ``object``.

    With ``is_type``, every type named must pass it (else an 'undeclared type' error).
    """
    out: list[tuple[str, tuple[str, ...], Symbol]] = []
    pending: list[Symbol] = []
    items = list(expr)
    i = 0
    while i < len(items):
        tok = items[i]
        if isinstance(tok, Symbol) and tok.name == "-":
            if not pending:
                raise fail(f"'-' with no {what} before it", tok, expected=f"a {what} before '-'")
            if i + 1 >= len(items):
                raise fail("'-' with no type after it", tok, expected="a type name after '-'")
            types = parse_type_ref(items[i + 1])
            if is_type is not None:
                for t in types:
                    if not is_type(t):
                        raise fail(f"undeclared type '{t}'", items[i + 1], expected="a type declared in :types")
            out.extend((p.name, types, p) for p in pending)
            pending = []
            i += 2
            continue
        if not isinstance(tok, Symbol):
            raise fail(f"expected a {what}", tok, expected=f"a {what}" + (" (?name)" if variables else ""))
        if variables and not tok.name.startswith("?"):
            raise fail(f"expected a variable, found '{tok}'", tok, expected="a variable such as ?x")
        if not variables and (tok.name.startswith("?") or tok.name.startswith(":")):
            raise fail(f"expected a {what} name, found '{tok}'", tok, expected=f"a {what} name")
        pending.append(tok)
        i += 1
    out.extend((p.name, ("object",), p) for p in pending)
    return out


def parse_type_ref(expr: SExpr) -> tuple[str, ...]:
    if isinstance(expr, Symbol):
        if expr.name.startswith(("?", ":")):
            raise fail("expected a type name", expr, expected="a type name or (either ...)")
        return (expr.name,)
    if head_name(expr) == "either" and len(expr) > 1:
        return tuple(expect_name(t, "a type name") for t in expr[1:])
    raise fail("expected a type name", expr, expected="a type name or (either t1 t2 ...)")


class FormulaReader:
    """Reads conditions and effects, checking names and arities against a signature.

    ``predicates`` maps a name to its arity; ``objects`` holds the constants
    usable in formulas.
    """

    def __init__(
        self,
        predicates: dict[str, int],
        objects: Callable[[str], bool],
        types: Callable[[str], bool],
        functions: dict[str, int] | None = None,
    ) -> None:
        self.predicates = predicates
        #: called for an undeclared predicate or function ('predicate'/'function', name, arity, token);
        #: returning True declares it (as PDDLStream would), False keeps the error
        self.lenient: Callable[[str, str, int, SExpr], bool] | None = None
        self.is_object = objects
        self.is_type = types
        self.functions = functions or {}

    # -- conditions -------------------------------------------------------
    def params(self, expr: SExpr, scope: set[str]) -> tuple[TypedVar, ...]:
        plist = expect_list(expr, "a parameter list such as (?x - type)")
        out = []
        for name, types, tok in parse_typed_list(plist, True, "variable", self.is_type):
            out.append(TypedVar(name, types))
        return tuple(out)

    def condition(self, expr: SExpr, scope: set[str]) -> Formula:
        if isinstance(expr, Symbol):
            raise fail("expected a condition in parentheses", expr, expected="(predicate ...) or (and ...)")
        if len(expr) == 0:
            return Truth()
        head = head_name(expr)
        if head is None:
            raise fail("expected a condition", expr, expected="(predicate ...), (and ...), (not ...), ...")
        rest = expr.items[1:]
        if head == "and":
            return And(tuple(self.condition(p, scope) for p in rest))
        if head == "or":
            return Or(tuple(self.condition(p, scope) for p in rest))
        if head == "not":
            if len(rest) != 1:
                raise fail("'not' takes exactly one condition", expr, expected="(not CONDITION)")
            inner = self.condition(rest[0], scope)
            return Not(inner)
        if head == "imply":
            if len(rest) != 2:
                raise fail("'imply' takes two conditions", expr, expected="(imply A B)")
            return Imply(self.condition(rest[0], scope), self.condition(rest[1], scope))
        if head in ("exists", "forall"):
            if len(rest) != 2:
                raise fail(f"'{head}' takes a variable list and a condition", expr, expected=f"({head} (?x - type) CONDITION)")
            params = self.params(rest[0], scope)
            inner_scope = scope | {p.name for p in params}
            body = self.condition(rest[1], inner_scope)
            return Exists(params, body) if head == "exists" else ForAll(params, body)
        if head in ("<", ">", "<=", ">="):
            raise UnsupportedFeatureError(
                "numeric comparisons are not supported (numeric fluents beyond action costs)",
                expr.loc, found=short(expr), expected="a logical condition")
        if head.startswith(":"):
            raise fail(f"unexpected keyword '{head}' in a condition", expr[0],
                       expected="a condition such as (predicate ...)")
        return self.atom(expr, scope)

    def atom(self, expr: SList, scope: set[str]) -> Atom:
        head = head_name(expr)
        assert head is not None
        args = []
        for tok in expr.items[1:]:
            args.append(self.term(tok, scope))
        if head == "=":
            if len(args) != 2:
                raise fail(f"'=' takes 2 arguments, got {len(args)}", expr, expected="(= a b)")
        else:
            arity = self.predicates.get(head)
            if arity is None and self.lenient is not None and self.lenient("predicate", head, len(args), expr[0]):
                arity = self.predicates[head] = len(args)
            if arity is None:
                raise fail(f"undeclared predicate '{expr[0]}'", expr[0], expected="a predicate declared in :predicates")
            if arity != len(args):
                raise fail(f"wrong arity: '{expr[0]}' takes {arity} argument(s), got {len(args)}", expr,
                           expected=f"{arity} argument(s)")
        return Atom(head, tuple(args), expr.loc)

    def term(self, tok: SExpr, scope: set[str]) -> str:
        if not isinstance(tok, Symbol):
            raise fail("expected a variable or object name", tok, expected="?var or an object name")
        name = tok.name
        if name.startswith("?"):
            if name not in scope and not (self.lenient is not None and self.lenient("variable", name, 0, tok)):
                raise fail(f"unknown variable '{tok}'", tok, expected="a parameter of the enclosing action or quantifier")
        elif name.startswith(":"):
            raise fail(f"unexpected keyword '{tok}'", tok, expected="?var or an object name")
        elif not self.is_object(name):
            raise fail(f"undeclared object or constant '{tok}'", tok, expected="a constant in :constants or an object in :objects")
        return name

    # -- effects ----------------------------------------------------------
    def effect(self, expr: SExpr, scope: set[str]) -> Effect:
        if isinstance(expr, Symbol):
            raise fail("expected an effect in parentheses", expr, expected="(predicate ...) or (and ...)")
        if len(expr) == 0:
            return AndEffect(())
        head = head_name(expr)
        if head is None:
            raise fail("expected an effect", expr, expected="(predicate ...), (not ...), (and ...), (when ...), (forall ...)")
        rest = expr.items[1:]
        if head == "and":
            return AndEffect(tuple(self.effect(p, scope) for p in rest))
        if head == "not":
            if len(rest) != 1 or not isinstance(rest[0], SList) or head_name(rest[0]) in (None, "and", "not", "when", "forall", "="):
                raise fail("'not' in an effect takes one atom", expr, expected="(not (predicate ...))")
            return Literal(self.atom(rest[0], scope), negated=True)
        if head == "when":
            if len(rest) != 2:
                raise fail("'when' takes a condition and an effect", expr, expected="(when CONDITION EFFECT)")
            return When(self.condition(rest[0], scope), self.effect(rest[1], scope))
        if head == "forall":
            if len(rest) != 2:
                raise fail("'forall' takes a variable list and an effect", expr, expected="(forall (?x - type) EFFECT)")
            params = self.params(rest[0], scope)
            return ForAllEffect(params, self.effect(rest[1], scope | {p.name for p in params}))
        if head == "increase":
            return self.increase(expr, scope)
        if head in ("decrease", "assign", "scale-up", "scale-down"):
            raise UnsupportedFeatureError(
                f"'{head}' is not supported: numeric fluents beyond action costs",
                expr.loc, found=short(expr), expected="(increase (total-cost) N)")
        if head == "=":
            raise fail("equality cannot be an effect", expr, expected="an atom of a declared predicate")
        if head.startswith(":"):
            raise fail(f"unexpected keyword '{head}' in an effect", expr[0], expected="an effect")
        return Literal(self.atom(expr, scope))

    def increase(self, expr: SList, scope: set[str]) -> Increase:
        if len(expr) != 3:
            raise fail("'increase' takes a function and an amount", expr, expected="(increase (total-cost) AMOUNT)")
        target = expr[1]
        if not (isinstance(target, SList) and len(target) == 1 and head_name(target) == "total-cost"):
            raise UnsupportedFeatureError(
                "only (increase (total-cost) ...) is supported: numeric fluents beyond action costs",
                target.loc, found=short(target), expected="(total-cost)")
        amount = expr[2]
        if isinstance(amount, Symbol):
            try:
                value = float(amount.name)
            except ValueError:
                raise fail("expected a number or a function term", amount, expected="a number or (function ...)") from None
            if value < 0:
                raise fail("action costs must not be negative", amount, expected="a number >= 0")
            return Increase(value)
        fname = head_name(amount)
        if fname in ("+", "-", "*", "/"):  # not a function a lenient reading may declare
            raise UnsupportedFeatureError(
                f"arithmetic in an action's cost ('{fname}') is not supported: :action-costs takes a number or one "
                "function term", amount.loc, found=short(amount),
                expected="(increase (total-cost) (F ?x ...)), with the arithmetic done where F is computed "
                         "(a :function in the stream file, or its value in the problem)")
        if (fname is not None and fname not in self.functions and fname != "total-cost" and self.lenient is not None
                and self.lenient("function", fname, len(amount) - 1, amount)):
            self.functions[fname] = len(amount) - 1
        if fname is None or fname not in self.functions or fname == "total-cost":
            raise fail(f"undeclared function '{short(amount)}'", amount, expected="a function declared in :functions")
        if self.functions[fname] != len(amount) - 1:
            raise fail(f"wrong arity: '{fname}' takes {self.functions[fname]} argument(s)", amount,
                       expected=f"{self.functions[fname]} argument(s)")
        args = tuple(self.term(t, scope) for t in amount.items[1:])
        return Increase(Atom(fname, args, amount.loc))

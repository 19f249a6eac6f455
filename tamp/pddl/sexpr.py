"""Tokenizer and reader for PDDL S-expressions, keeping line and column."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, Union

from tamp.errors import PDDLError, SourceLocation


@dataclass(frozen=True)
class Symbol:
    """A symbol token, lower-cased (PDDL names are case-insensitive)."""

    name: str
    loc: SourceLocation
    raw: str = ""

    def __str__(self) -> str:
        return self.raw or self.name


@dataclass(frozen=True)
class SList:
    """A parenthesised list of expressions."""

    items: tuple["SExpr", ...]
    loc: SourceLocation
    end: SourceLocation | None = None

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, index):  # type: ignore[no-untyped-def]
        return self.items[index]

    def __iter__(self) -> Iterator["SExpr"]:
        return iter(self.items)

    def __str__(self) -> str:
        return "(" + " ".join(str(i) for i in self.items) + ")"


SExpr = Union[Symbol, SList]


def short(expr: SExpr, limit: int = 60) -> str:
    """The expression's text, shortened for error messages."""
    text = str(expr)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def parse_sexprs(text: str, filename: str = "<string>") -> list[SExpr]:
    """Read all top-level S-expressions of ``text``.

    Raises :class:`PDDLError` with the location of an unbalanced parenthesis.
    """
    lines = text.splitlines()

    def loc(line: int, col: int) -> SourceLocation:
        src = lines[line - 1] if 0 < line <= len(lines) else ""
        return SourceLocation(filename, line, col, src)

    stack: list[tuple[SourceLocation, list[SExpr]]] = []
    top: list[SExpr] = []
    line, col = 1, 1
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line, col = line + 1, 1
            i += 1
            continue
        if ch in " \t\r\f\v":
            i += 1
            col += 1
            continue
        if ch == ";":
            while i < n and text[i] != "\n":
                i += 1
            continue
        if ch == "(":
            stack.append((loc(line, col), []))
            i += 1
            col += 1
            continue
        if ch == ")":
            if not stack:
                raise PDDLError(
                    "unbalanced parentheses: ')' without a matching '('",
                    loc(line, col), found="')'", expected="an expression or the end of the file")
            start, items = stack.pop()
            node = SList(tuple(items), start, loc(line, col))
            (stack[-1][1] if stack else top).append(node)
            i += 1
            col += 1
            continue
        j = i
        while j < n and text[j] not in " \t\r\n\f\v();":
            j += 1
        raw = text[i:j]
        node = Symbol(raw.lower(), loc(line, col), raw)
        (stack[-1][1] if stack else top).append(node)
        col += j - i
        i = j
    if stack:
        start, items = stack[-1]
        first = short(items[0]) if items else ""
        message = "unbalanced parentheses: '(' is never closed"
        misplaced = find_misplaced_section(stack[0][1])
        if misplaced is not None:
            parent, child = misplaced
            message += (f"; {short(child[0])} at line {child.loc.line} is inside the list opened at "
                        f"{parent.loc.line}:{parent.loc.column}, which is probably missing its ')'")
            start, first = parent.loc, short(parent[0]) if len(parent) else ""
        raise PDDLError(message, start, found=f"({first} ..." if first else "(",
                        expected="a matching ')' before the end of the file")
    return top


SECTION_KEYWORDS = frozenset({
    ":requirements", ":types", ":constants", ":predicates", ":functions", ":action", ":derived",
    ":objects", ":init", ":goal", ":metric", ":stream", ":function", ":predicate",
})


def find_misplaced_section(items: list[SExpr]) -> tuple[SList, SList] | None:
    """A section such as (:action ...) nested inside another section, the usual sign of a missing ')'."""
    todo = [x for x in items if isinstance(x, SList)]
    while todo:
        parent = todo.pop(0)
        for child in parent.items[1:]:
            if isinstance(child, SList):
                if child.items and isinstance(child[0], Symbol) and child[0].name in SECTION_KEYWORDS:
                    return parent, child
                todo.append(child)
    return None

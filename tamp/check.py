"""``tamp check``: parse and validate a problem's files without solving, reporting every error.

The parsers stop at the first error. To find the others, the top-level section
holding an error (an action, a derived predicate, a stream declaration, ...)
is blanked out (its characters replaced by spaces, so every other position is
unchanged) and the file is parsed again, until it parses or an error sits in a
section whose removal would cause spurious errors (declarations of types,
predicates, constants, functions or requirements, or a broken parenthesis
structure).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from tamp.errors import Diagnostic, PDDLError, TampError

MAX_ERRORS = 50
DECLARATIONS = (":requirements", ":types", ":constants", ":predicates", ":functions", ":objects", ":domain")


@dataclass
class CheckReport:
    """Every error found, and a one-line summary of each file that parsed."""

    errors: list[TampError] = field(default_factory=list)
    summary: list[str] = field(default_factory=list)
    warnings: list[Diagnostic] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.errors


def sections(text: str) -> list[tuple[int, int, str]]:
    """(start, end, head) of each list directly inside the top-level (define ...); [] if unbalanced."""
    out: list[tuple[int, int, str]] = []
    depth, i, start = 0, 0, -1
    n = len(text)
    while i < n:
        c = text[i]
        if c == ";":
            while i < n and text[i] != "\n":
                i += 1
            continue
        if c == "(":
            depth += 1
            if depth == 2:
                start = i
        elif c == ")":
            if depth == 2:
                head = text[start + 1:i + 1].split(None, 1)[0].rstrip(")").lower() if text[start + 1:i].strip() else ""
                out.append((start, i + 1, head))
            depth -= 1
            if depth < 0:
                return []
        i += 1
    return out if depth == 0 else []


def offset_of(text: str, line: int, column: int) -> int:
    starts = [0]
    for i, c in enumerate(text):
        if c == "\n":
            starts.append(i + 1)
    return starts[min(line, len(starts)) - 1] + column - 1


def all_errors(parse: Callable[[str], Any], text: str) -> tuple[list[TampError], Any]:
    """Every error ``parse`` finds in ``text`` (blanking each failed section), and the last result."""
    errors: list[TampError] = []
    current = text
    def ordered() -> list[TampError]:
        return sorted(errors, key=lambda e: (e.location.line, e.location.column) if e.location else (0, 0))

    while len(errors) < MAX_ERRORS:
        try:
            result = parse(current)
            return ordered(), result
        except PDDLError as err:
            errors.append(err)
            loc = err.location
            if loc is None:
                return ordered(), None
            at = offset_of(current, loc.line, loc.column)
            span = next(((s, e, h) for s, e, h in sections(current) if s <= at < e), None)
            if span is None or span[2] in DECLARATIONS:
                return ordered(), None
            s, e, _ = span
            current = current[:s] + "".join(c if c == "\n" else " " for c in current[s:e]) + current[e:]
    return ordered(), None


def check_files(roles: dict[str, Path], strict_pddl: bool = False, only: str | None = None) -> CheckReport:
    """Check a domain, its stream file, and a PDDL problem or a problem.py (each optional but the
    domain); warnings (leniencies PDDLStream shares) are listed apart, errors with ``strict_pddl``.
    Every problem of a problem.py is loaded and checked, or only the one named ``only``."""
    from tamp.loading import load, read_text
    from tamp.pddl import parse_domain
    from tamp.pddl.problem_parser import parse_problem
    from tamp.pddl.stream_parser import parse_streams

    report = CheckReport()
    dpath = roles["domain"]
    errors, domain = all_errors(lambda t: parse_domain(t, str(dpath), strict=strict_pddl),
                                read_text(dpath, "domain file"))
    report.errors += errors
    if domain is not None:
        report.warnings += domain.warnings
    if domain is not None and not errors:
        report.summary.append(f"{dpath}: domain {domain.name}: {len(domain.actions)} action(s), "
                              f"{len(domain.axioms)} derived predicate rule(s), {len(domain.predicates)} predicate(s)")
    if domain is None:
        return report
    spath = roles.get("stream")
    if spath is not None:
        serrors, spec = all_errors(lambda t: parse_streams(t, domain, str(spath), strict=strict_pddl),
                                   read_text(spath, "stream file"))
        report.errors += serrors
        if spec is not None:
            report.warnings += spec.warnings
            domain = spec.extend(domain)
        if spec is not None and not serrors:
            conditional = (f" ({len(spec.conditional.streams)} conditional: {', '.join(spec.conditional.streams)})"
                           if spec.conditional is not None else "")
            report.summary.append(f"{spath}: {len(spec.streams)} stream(s){conditional}, {len(spec.functions)} "
                                  f"function(s), {len(spec.predicates)} predicate(s)")
    if "problem" in roles:
        ppath = roles["problem"]
        perrors, problem = all_errors(lambda t: parse_problem(t, domain, str(ppath)),
                                      read_text(ppath, "problem file"))
        report.errors += perrors
        if problem is not None and not perrors:
            report.summary.append(f"{ppath}: problem {problem.name}: {len(problem.objects)} object(s), "
                                  f"{len(problem.init)} initial fact(s)")
    elif "python" in roles and not report.errors:
        from tamp.loading import list_problems

        try:
            names = [only] if only is not None else [n or None for n, _ in list_problems(roles["python"])]
        except TampError as err:
            report.errors.append(err)
            names = []
        for name in names:  # every problem of the file (or the one asked for)
            try:
                tp = load(domain=dpath, stream=spath, problem=roles["python"], name=name, strict_pddl=strict_pddl)
                report.warnings += [w for w in tp.warnings if w not in report.warnings]
                label = f" problem '{name}':" if name else ""
                report.summary.append(f"{roles['python']}:{label} {len(tp.init)} initial fact(s), "
                                      f"{len(tp.implementations)} implementation(s)")
            except TampError as err:
                report.errors.append(err)
    return report

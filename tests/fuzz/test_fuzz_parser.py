"""Property-based fuzzing of the PDDL and stream parsers: mutated files parse or raise a located error."""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tamp.errors import PDDLError, TampError
from tamp.pddl import parse_domain, parse_problem
from tamp.pddl.stream_parser import parse_streams
from tests.conftest import BENCHMARKS

ROOT = Path(__file__).resolve().parents[2]
BENCH = BENCHMARKS
SOURCES = [p for p in [BENCH / "blocks" / "domain.pddl", BENCH / "airport-adl" / "domain.pddl",
                       BENCH / "psr-middle" / "domain.pddl", BENCH / "elevators-opt08" / "p01-domain.pddl",
                       ROOT / "domains" / "blocks2d" / "domain.pddl"] if p.exists()]
STREAM = ROOT / "domains" / "blocks2d" / "stream.pddl"
TOKEN = re.compile(r"\(|\)|[^\s()]+")


def mutate(text: str, ops: list[tuple[int, int, int]]) -> str:
    tokens = TOKEN.findall(text)
    for kind, i, j in ops:
        if not tokens:
            break
        i %= len(tokens)
        j %= len(tokens)
        if kind == 0:
            del tokens[i]
        elif kind == 1:
            tokens.insert(i, tokens[j])
        else:
            tokens[i], tokens[j] = tokens[j], tokens[i]
    return " ".join(tokens)


OPS = st.lists(st.tuples(st.integers(0, 2), st.integers(0, 10 ** 6), st.integers(0, 10 ** 6)), min_size=1, max_size=4)


def check(call, filename: str = "fuzz.pddl") -> None:  # type: ignore[no-untyped-def]
    try:
        call()
    except PDDLError as err:
        # a PDDL error points at the text: file:line:col, and the line itself with a caret
        assert err.location is not None and err.location.file in (filename, "p.pddl"), err.format()
        assert err.location.line >= 1 and err.location.column >= 1 and err.message
        assert err.format().startswith(f"{err.location}: error: ")
    except TampError as err:
        assert err.message and err.format()


@pytest.mark.skipif(not SOURCES, reason="benchmark files not present")
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 100), OPS)
def test_mutated_domains(which: int, ops) -> None:
    text = mutate(SOURCES[which % len(SOURCES)].read_text(), ops)
    check(lambda: parse_domain(text, "fuzz.pddl"))


@settings(max_examples=150, deadline=None)
@given(OPS)
def test_mutated_stream_files(ops) -> None:
    domain = parse_domain((ROOT / "domains" / "blocks2d" / "domain.pddl").read_text())
    text = mutate(STREAM.read_text(), ops)
    check(lambda: parse_streams(text, domain, "stream.pddl"), "stream.pddl")


@pytest.mark.skipif(not (BENCH / "blocks").exists(), reason="benchmark files not present")
@settings(max_examples=150, deadline=None)
@given(OPS)
def test_mutated_problems(ops) -> None:
    domain = parse_domain((BENCH / "blocks" / "domain.pddl").read_text())
    text = mutate((BENCH / "blocks" / "task04.pddl").read_text(), ops)
    check(lambda: parse_problem(text, domain, "fuzz.pddl"))


@pytest.mark.skipif(not (BENCH / "miconic-simpleadl").exists(), reason="benchmark files not present")
@settings(max_examples=100, deadline=None)
@given(OPS)
def test_mutated_domains_ground_or_fail_cleanly(ops) -> None:
    """Past the parser: a mutated ADL domain that parses also normalizes and grounds, or raises a TampError."""
    from tamp.grounding import ground, normalize

    text = mutate((BENCH / "miconic-simpleadl" / "domain.pddl").read_text(), ops)
    problem_text = (BENCH / "miconic-simpleadl" / "s2-0.pddl").read_text()

    def run() -> None:
        d = parse_domain(text, "fuzz.pddl")
        ground(normalize(d, parse_problem(problem_text, d, "p.pddl")))

    check(run)


KITCHEN = ROOT / "domains" / "panda_kitchen"


@settings(max_examples=120, deadline=None)
@given(st.sampled_from(["blocks2d", "panda_kitchen"]), OPS)
def test_mutated_stream_files_of_every_domain(name, ops) -> None:
    folder = ROOT / "domains" / name
    domain = parse_domain((folder / "domain.pddl").read_text())
    text = mutate((folder / "stream.pddl").read_text(), ops)
    check(lambda: parse_streams(text, domain, "stream.pddl"), "stream.pddl")


@settings(max_examples=120, deadline=None)
@given(OPS)
def test_check_collects_errors_of_mutated_files_and_ends(ops) -> None:
    """`tamp check`'s error collection: only located project errors, never a crash or a loop."""
    from tamp.check import MAX_ERRORS, all_errors

    text = mutate((KITCHEN / "domain.pddl").read_text(), ops)
    errors, result = all_errors(lambda t: parse_domain(t, "fuzz.pddl"), text)
    assert len(errors) <= MAX_ERRORS
    assert all(isinstance(e, TampError) and e.format() for e in errors)
    assert errors or result is not None  # no error means the file parsed

"""Every broken file of tests/data/broken gives its exact location and message."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.errors import PDDLError, UnsupportedFeatureError
from tamp.planning import load_pddl

DATA = Path(__file__).resolve().parent.parent / "data"
GOOD_DOMAIN = DATA / "good" / "domain.pddl"
GOOD_PROBLEM = DATA / "good" / "problem.pddl"

# file, line, column, message fragment, text found
CASES = [
    ("unclosed.pddl", 3, 3, "'(' is never closed; :action at line 4 is inside the list opened at 3:3", "(:predicates ..."),
    ("extra_paren.pddl", 4, 3, "')' without a matching '('", "')'"),
    ("unknown_section.pddl", 3, 4, "unknown domain section ':predicate'", ":predicate"),
    ("durative.pddl", 2, 26, "requirement :durative-actions is not supported", ":durative-actions"),
    ("unknown_requirement.pddl", 2, 26, "unknown requirement ':teleportation'", ":teleportation"),
    ("undeclared_predicate.pddl", 6, 33, "undeclared predicate 'door'", "door"),
    ("wrong_arity.pddl", 7, 23, "wrong arity: 'at' takes 1 argument(s), got 2", "(at ?a ?b)"),
    ("undeclared_type.pddl", 4, 25, "undeclared type 'location'", "location"),
    ("unknown_variable.pddl", 7, 17, "unknown variable '?b'", "?b"),
    ("numeric_fluent.pddl", 8, 13, "'decrease' is not supported: numeric fluents beyond action costs", "(decrease (fuel) 1)"),
    ("cost_arithmetic.pddl", 8, 36, "arithmetic in an action's cost ('*') is not supported", "(* 2 (dist ?a))"),
    ("bad_keyword.pddl", 6, 5, "unexpected ':pre' in action 'go'", ":pre"),
    ("undeclared_constant.pddl", 6, 23, "undeclared object or constant 'kitchen'", "kitchen"),
    ("problem_undeclared_object.pddl", 5, 14, "undeclared object or constant 'r9'", "r9"),
    ("problem_wrong_domain.pddl", 2, 12, "problem is for domain 'huge', but the domain is 'tiny'", "huge"),
    ("problem_bad_type.pddl", 3, 18, "undeclared type 'hall'", "hall"),
    ("problem_arity.pddl", 4, 18, "wrong arity: 'door' takes 2 argument(s), got 1", "(door r1)"),
    ("problem_metric.pddl", 6, 3, "only (:metric minimize (total-cost)) is supported", "(:metric maximize (total-cost))"),
    ("problem_no_goal.pddl", 1, 1, "problem has no :goal", None),
]


def test_corpus_is_complete() -> None:
    files = sorted(p.name for p in (DATA / "broken").glob("*.pddl"))
    assert files == sorted(c[0] for c in CASES)


@pytest.mark.parametrize("name,line,col,message,found", CASES, ids=[c[0] for c in CASES])
def test_broken_file(name: str, line: int, col: int, message: str, found: str | None) -> None:
    path = DATA / "broken" / name
    args = (GOOD_DOMAIN, path) if name.startswith("problem_") else (path, GOOD_PROBLEM)
    with pytest.raises(PDDLError) as info:
        load_pddl(*args)
    err = info.value
    assert err.location is not None
    assert (err.location.file, err.location.line, err.location.column) == (str(path), line, col)
    assert message in err.message
    if found is not None:
        assert err.found == found
    text = err.format()
    assert text.startswith(f"{path}:{line}:{col}: error: ")
    assert err.expected and f"expected: {err.expected}" in text


def test_unsupported_is_its_own_class() -> None:
    with pytest.raises(UnsupportedFeatureError):
        load_pddl(DATA / "broken" / "durative.pddl", GOOD_PROBLEM)

"""The stream language, problem.py checks and faults in user code."""
from __future__ import annotations

import re

import pytest

from tamp.api import solve
from tamp.errors import PDDLError, ProblemDefinitionError, StreamError
from tamp.pddl import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tamp.problem import TampProblem
from tamp.status import Status

from .tiny import DOMAIN, STREAMS, init_facts, successor


def make(streams=None, goal=("At", 5), init=None, stream_text=STREAMS):
    impl = {"next": successor, "Bad": lambda x: x == 3, "len": lambda x, y: float(y - x)}
    impl.update(streams or {})
    return TampProblem.from_python(DOMAIN, stream_text, init or init_facts(), goal, impl)


def test_solves_avoiding_the_bad_number() -> None:
    s = solve(make(), algorithm="incremental")
    assert s.status is Status.SOLVED
    visited = [0] + [st.args[1] for st in s.plan]
    assert visited[-1] == 5 and 3 not in visited
    assert all(b - a in (1, 2) for a, b in zip(visited, visited[1:]))
    assert s.cost == 5.0
    assert all(isinstance(v, int) for v in visited)


def test_case_insensitive_names() -> None:
    s = solve(make(goal=("at", 4), init=[("NUM", 0), ("at", 0)]), algorithm="incremental")
    assert s.status is Status.SOLVED


def test_unsolvable_when_streams_run_dry() -> None:
    def finite(x):
        if x < 2:
            yield (x + 1,)

    s = solve(make({"next": finite}), algorithm="incremental")
    assert s.status is Status.UNSOLVABLE
    assert "exhausted" in s.message


def test_budgets_are_honoured() -> None:
    def forever(x):
        while True:
            yield (x + 1000,)  # never reaches the goal

    s = solve(make({"next": forever}), algorithm="incremental", max_iterations=3)
    assert s.status is Status.TIMEOUT and s.stats["iterations"] == 3
    s = solve(make({"next": forever}), algorithm="incremental", max_stream_calls=10)
    assert s.status is Status.TIMEOUT and s.stats["stream_calls"] <= 12


def test_a_raising_stream_is_a_failed_sample(caplog) -> None:
    def flaky(x):
        if x == 1:
            raise ValueError("no luck")
        yield (x + 1,)
        yield (x + 2,)

    s = solve(make({"next": flaky}), algorithm="incremental")
    assert s.status is Status.SOLVED
    assert s.stats["streams"]["next"]["errors"] == 1
    assert "stream 'next' raised ValueError: no luck on inputs next(1)" in caplog.text


def test_strict_turns_a_raise_into_an_error() -> None:
    def broken(x):
        raise RuntimeError("boom")

    with pytest.raises(StreamError, match=r"stream 'next' raised RuntimeError: boom on inputs next\(0\)"):
        solve(make({"next": broken}), algorithm="incremental", strict=True)


@pytest.mark.parametrize("output,fragment", [
    ((1, 2), "yielded (1, 2) on next(0); expected a tuple of 1 value(s) for ?y"),
    (7, "yielded 7 on next(0); expected a tuple of 1 value(s) for ?y"),
    (({"x": 1},), "yielded an unusable value for ?y: a dict is not a usable value"),
    ((float("nan"),), "yielded an unusable value for ?y: NaN"),
])
def test_bad_outputs_name_the_stream(output, fragment) -> None:
    def bad(x):
        yield output

    with pytest.raises(StreamError) as info:
        solve(make({"next": bad}), algorithm="incremental")
    assert fragment in info.value.message


def test_a_returned_output_tuple_is_explained() -> None:
    """PDDLStream's ``from_fn`` style, ``return (x + 1,)``: tamp iterates the tuple and finds a
    bare number; the message says why."""
    with pytest.raises(StreamError) as info:
        solve(make({"next": lambda x: (x + 1,)}), algorithm="incremental")
    assert "yielded 1 on next(0); expected a tuple of 1 value(s) for ?y (its callable returned a tuple" \
        in info.value.message
    assert "`return [(...)]`" in info.value.message
    s = solve(make({"next": lambda x: [(x + 1,), (x + 2,)]}), algorithm="incremental")  # a list of them is fine
    assert s.status is Status.SOLVED


def test_function_must_return_a_number() -> None:
    with pytest.raises(StreamError, match="function 'len' returned 'far'"):
        solve(make({"len": lambda x, y: "far"}), algorithm="incremental")


def test_a_raising_function_is_an_error() -> None:
    def bad_len(x, y):
        raise ZeroDivisionError("division by zero")

    with pytest.raises(StreamError, match=r"function 'len' raised ZeroDivisionError: division by zero on len\(0, 1\)"):
        solve(make({"len": bad_len}), algorithm="incremental")


def test_missing_and_extra_stream_functions_are_listed() -> None:
    with pytest.raises(ProblemDefinitionError) as info:
        TampProblem.from_python(DOMAIN, STREAMS, init_facts(), ("At", 5),
                                {"next": successor, "lenght": lambda x, y: 1.0, "bad": lambda x: False})
    text = info.value.format()
    assert "with no function in 'streams': len" in text
    assert "with no declaration in <stream>: lenght" in text
    assert "did you mean 'lenght' for 'len'?" in text


def test_undeclared_init_predicate_is_static_with_a_hint() -> None:
    """PDDLStream takes an initial fact of an undeclared predicate as a static fact: so does tamp,
    with a warning that suggests the near-miss name."""
    problem = make(init=init_facts() + [("Numb", 0)])
    [warning] = problem.warnings
    assert "init[2]: warning: predicate 'Numb' is not declared in the domain" in warning.format()
    assert "did you mean 'num'?" in warning.message
    assert "numb" in problem.domain.predicates


@pytest.mark.parametrize("fact,fragment", [
    (("Num", 0, 1), "'Num' takes 1 argument(s), got 2"),
    ("Num", "a fact must be a tuple"),
])
def test_bad_init_facts(fact, fragment) -> None:
    with pytest.raises(ProblemDefinitionError, match=re.escape(fragment)):
        make(init=[fact])


def test_undeclared_function_is_a_warning_or_a_strict_error() -> None:
    """PDDLStream accepts a stream-file :function that the domain does not list: so does tamp, with
    a warning at its location; ``strict`` makes it the error it was."""
    domain = parse_domain(DOMAIN)
    text = "(define (stream s) (:function (Length ?x) (Num ?x)))"
    spec = parse_streams(text, domain, "stream.pddl")
    [warning] = spec.warnings
    assert "function 'Length' is not declared" in warning.message
    assert (warning.location.line, warning.location.column) == (1, 32)
    assert warning.format().startswith("stream.pddl:1:32: warning:")
    assert "length" in spec.extend(domain).functions and "length" not in domain.functions
    with pytest.raises(PDDLError, match="function 'Length' is not declared"):
        parse_streams(text, domain, "stream.pddl", strict=True)


@pytest.mark.parametrize("text,fragment,line,col", [
    ("(define (stream s) (:stream a :inputs (?x) :domain (Num ?x) :outputs (?x) :certified (Num ?x)))",
     "output '?x' of stream 'a' is also an input", 1, 71),
    ("(define (stream s) (:stream a :inputs (?x) :domain (Num ?x) :outputs (?y ?y) :certified (Num ?y)))",
     "variable '?y' appears twice", 1, 74),
    ("(define (stream s)\n (:stream a :inputs (?x) :domain (Number ?x) :outputs (?y) :certified (Num ?y)))",
     "predicate 'Number' is not declared in the domain", 2, 35),
    ("(define (stream s) (:stream a :inputs (?x) :domain (Num ?x) :outputs (?y) :certified (Step ?y)))",
     "wrong arity: 'Step' takes 2 argument(s), got 1", 1, 86),
    ("(define (stream s) (:stream a :inputs (?x) :domain (Num ?x) :outputs (?y) :certified (Step ?x ?z)))",
     "unknown variable '?z'", 1, 95),
    ("(define (stream s) (:stream a :inputs (?x ?w) :domain (Num ?x) :outputs (?y) :certified (Step ?x ?y)))",
     "input '?w' of 'a' is neither typed nor constrained", 1, 20),
    ("(define (stream s) (:predicate (At ?x) (Num ?x)))", "'At' is changed by actions", 1, 33),
    ("(define (stream s) (:strem a))", "unknown declaration ':strem'", 1, 21),
])
def test_stream_file_errors(text, fragment, line, col) -> None:
    domain = parse_domain(DOMAIN)
    with pytest.raises(PDDLError) as info:
        parse_streams(text, domain, "stream.pddl", strict=True)  # leniencies are errors when strict
    err = info.value
    assert fragment in err.message
    assert (err.location.file, err.location.line, err.location.column) == ("stream.pddl", line, col)


NEGATED_TEST_STREAMS = """
(define (stream walk)
  (:stream next :inputs (?x) :domain (Num ?x) :outputs (?y) :certified (and (Num ?y) (Step ?x ?y)))
  (:stream t-bad :inputs (?x) :domain (Num ?x) :certified (Bad ?x))
  (:function (Len ?x ?y) (Step ?x ?y)))
"""


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_negated_test_stream_in_every_algorithm(algorithm: str) -> None:
    """(not (Bad ?y)) in a precondition, with Bad certified by a test stream: 3 must be avoided."""
    problem = TampProblem.from_python(DOMAIN, NEGATED_TEST_STREAMS, init_facts(), ("At", 5),
                                      {"next": successor, "t-bad": lambda x: x == 3, "len": lambda x, y: 1.0})
    s = solve(problem, algorithm=algorithm, max_time=60)
    assert s.status is Status.SOLVED, s.message
    visited = [0] + [st.args[1] for st in s.plan]
    assert visited[-1] == 5 and 3 not in visited


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_goal_on_a_specific_value_is_reached_by_optimistic_algorithms(algorithm: str) -> None:
    """No stand-in can equal the value 5 the goal names: incremental levels keep them complete."""
    s = solve(make(), algorithm=algorithm, max_time=60)
    assert s.status is Status.SOLVED and s.plan[-1].args[1] == 5


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_finite_unsolvable_problem_is_proven(algorithm: str) -> None:
    def finite(x):
        if x < 2:
            yield (x + 1,)

    goal = ("exists", ("?x",), ("and", ("At", "?x"), ("Goal", "?x")))  # nothing produces Goal
    s = solve(make({"next": finite}, goal=goal), algorithm=algorithm, max_time=60)
    assert s.status is Status.UNSOLVABLE
    if algorithm != "incremental":
        assert "no action, stream or initial fact produces: goal" in s.message


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_a_raising_stream_gives_failed_not_unsolvable(algorithm: str) -> None:
    """A stream that raises TypeError on every call: what it would have produced is unknown, so
    no plan is 'failed' (naming it), never 'unsolvable'."""
    def broken(x):
        raise TypeError(f"cannot step from {x}")
        yield  # a generator

    s = solve(make({"next": broken}), algorithm=algorithm, max_time=30)
    assert s.status is Status.FAILED, (s.status, s.message)
    assert "next raised or timed out" in s.message and "TypeError" in s.message
    assert Status.FAILED.exit_code == 4


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_time_statistics_add_up(algorithm: str) -> None:
    """stats split the solve's time into grounding, search, closure, stream calls, validation and
    the rest; the parts add up to total_time (within 5%, rounding aside)."""
    s = solve(make(), algorithm=algorithm, max_time=60)
    assert s.status is Status.SOLVED
    parts = [s.stats[k] for k in ("ground_time", "search_time", "closure_time", "sample_time",
                                  "validate_time", "other_time")]
    assert all(p >= 0 for p in parts)
    assert sum(parts) == pytest.approx(s.stats["total_time"], rel=0.05, abs=1e-4)
    assert s.stats["ground_time"] > 0 and s.stats["search_time"] > 0 and s.stats["sample_time"] > 0
    if algorithm != "incremental":
        assert s.stats["closure_time"] > 0


def test_a_callable_that_cannot_take_its_inputs_is_refused_at_load() -> None:
    def wrong_arity(x, y):  # `next` takes one input
        yield (x + 1,)

    with pytest.raises(ProblemDefinitionError, match=r"streams\['next'\]: error: cannot take what 'next' passes it") as info:
        make({"next": wrong_arity})
    assert "a callable taking 1 input(s) (?x)" in info.value.format()

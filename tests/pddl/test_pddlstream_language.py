"""PDDLStream's language as PDDLStream accepts it: its example files read unchanged, each
leniency a warning with file:line:col (an error with --strict-pddl), rules, stream options."""
from __future__ import annotations

import pytest

from tamp.api import solve
from tamp.cli import main
from tamp.errors import PDDLError, ProblemDefinitionError
from tamp.pddl import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tamp.problem import TampProblem
from tamp.status import Status
from tests.conftest import PDDLSTREAM

PAIRS = sorted(p.parent.name for p in PDDLSTREAM.glob("*/stream.pddl")) if PDDLSTREAM.exists() else []


@pytest.mark.skipif(not PAIRS, reason="shared/pddlstream not present")
@pytest.mark.parametrize("name", PAIRS)
def test_tamp_check_accepts_every_pddlstream_example(name: str, capsys) -> None:
    folder = PDDLSTREAM / name
    code = main(["check", str(folder / "domain.pddl"), str(folder / "stream.pddl")])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "tamp check: no errors" in out
    for line in err.splitlines():  # every warning names its place
        if "warning:" in line:
            assert line.startswith(str(folder)) and ":" in line.split("warning:")[0]


@pytest.mark.skipif(not PAIRS, reason="shared/pddlstream not present")
def test_strict_pddl_turns_the_warnings_into_errors(capsys) -> None:
    folder = PDDLSTREAM / "pybullet_kuka"
    assert main(["check", str(folder / "domain.pddl"), str(folder / "stream.pddl")]) == 0
    capsys.readouterr()
    assert main(["check", "--strict-pddl", str(folder / "domain.pddl"), str(folder / "stream.pddl")]) == 2
    _, err = capsys.readouterr()
    assert "is not declared in the domain" in err and "error:" in err


def test_check_takes_a_lone_domain(tmp_path, capsys) -> None:
    (tmp_path / "d.pddl").write_text("(define (domain d) (:predicates (p ?x) (p ?y)) (:action a :parameters (?x) "
                                     ":precondition (p ?x) :effect (not (p ?x))))")
    assert main(["check", str(tmp_path / "d.pddl")]) == 0
    out, err = capsys.readouterr()
    assert f"{tmp_path / 'd.pddl'}:1:41: warning: predicate 'p' declared twice" in err
    assert "no errors, 1 warning(s)" in out


DOMAIN = """(define (domain d) (:requirements :strips)
  (:predicates (Kin ?q ?p) (At ?q) (Conf ?q) (Pose ?p) (Done ?p) (Safe ?p))
  (:action go :parameters (?q1 ?q2) :precondition (and (At ?q1) (Conf ?q2)) :effect (and (At ?q2) (not (At ?q1))))
  (:action work :parameters (?q ?p) :precondition (and (At ?q) (Kin ?q ?p) (Pose ?p)) :effect (Done ?p)))"""


@pytest.mark.parametrize("text,fragment,line,col", [
    ("(define (domain d) (:predicates (p ?x) (p ?y)))", "predicate 'p' declared twice", 1, 41),
    ("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (p ?x) "
     ":effect (increase (total-cost) (Dist ?x))))", "cost function 'dist' is not declared in :functions", 1, 121),
    ("(define (domain d) (:predicates (p ?x)) (:derived (q ?x) (p ?x)))",
     "derived predicate '(q ?x)' is not declared in :predicates", 1, 51),
    ("(define (domain d) (:predicates (p ?x) (q ?x)) (:derived (q ?x) (and (p ?x) (p ?y))))",
     "variable '?y' is not bound in this derived predicate", 1, 80),
])
def test_domain_leniencies_warn_or_fail_when_strict(text, fragment, line, col) -> None:
    domain = parse_domain(text, "d.pddl")
    [warning] = domain.warnings
    assert fragment in warning.message and "as PDDLStream does" in warning.message
    assert (warning.location.line, warning.location.column) == (line, col)
    with pytest.raises(PDDLError, match=fragment.replace("(", r"\(").replace(")", r"\)").replace("?", r"\?")):
        parse_domain(text, "d.pddl", strict=True)


def test_free_variable_of_a_derived_predicate_is_existential() -> None:
    domain = parse_domain("(define (domain d) (:predicates (p ?x) (q ?x)) (:derived (q ?x) (and (p ?x) (p ?y))))")
    assert type(domain.axioms[0].body).__name__ == "Exists"


@pytest.mark.parametrize("text,fragment", [
    ("(define (stream s) (:stream a :inputs (?p) :domain (Graspable ?p) :outputs (?q) :certified (Kin ?q ?p)))",
     "predicate 'Graspable' is not declared in the domain; it is a static predicate"),
    ("(define (stream s) (:function (Duration ?t) (Conf ?t)))", "function 'Duration' is not declared"),
    ("(define (stream s) (:stream t :inputs (?q) :domain (Conf ?q)))", "stream 't' has no :certified facts"),
    ("(define (stream s) (:predicate (Safe ?a)) : a comment typed with a colon)", ":predicate 'Safe' has no domain"),
    ("(define (stream s) (:predicate (Safe ?a) (Pose ?a)) : a comment typed with a colon)",
     "stray text ': a comment typed with a colon' between declarations is ignored"),  # one warning, not six
])
def test_stream_leniencies_warn_or_fail_when_strict(text, fragment) -> None:
    domain = parse_domain(DOMAIN)
    spec = parse_streams(text, domain, "s.pddl")
    assert any(fragment in w.message and w.location is not None for w in spec.warnings), spec.warnings
    assert sum("stray text" in w.message for w in spec.warnings) <= 1
    with pytest.raises(PDDLError, match=fragment.split(";")[0].replace("(", r"\(").replace(")", r"\)")):
        parse_streams(text, domain, "s.pddl", strict=True)


def test_unsupported_pddlstream_declarations_are_refused_by_name() -> None:
    with pytest.raises(PDDLError, match="PDDLStream optimizers .* are not supported") as info:
        parse_streams("(define (stream s)\n  (:optimizer gurobi (:variable ?p)))", parse_domain(DOMAIN), "s.pddl")
    assert (info.value.location.line, info.value.location.column) == (2, 4)


RULES = """(define (stream s)
  (:rule :inputs (?q ?p) :domain (Kin ?q ?p) :certified (and (Conf ?q) (Pose ?p)))
  (:stream ik :inputs (?p) :domain (Safe ?p) :outputs (?q) :certified (Kin ?q ?p)))"""


@pytest.mark.parametrize("algorithm", ["adaptive", "focused", "incremental"])
def test_rules_derive_static_facts_without_a_callable(algorithm: str) -> None:
    """The rule says every IK output is a Conf and its input a Pose: `go` and `work` need both,
    and only the rule certifies them. Rules need no entry in 'streams'."""
    calls = []

    def ik(p):
        calls.append(p)
        yield (p * 10,)

    problem = TampProblem.from_python(DOMAIN, RULES, [("At", 0), ("Safe", 3)], ("Done", 3), {"ik": ik})
    s = solve(problem, algorithm=algorithm, max_time=30)
    assert s.status is Status.SOLVED, s.message
    assert [(st.action, st.args) for st in s.plan] == [("go", (0, 30)), ("work", (30, 3))]
    assert calls == [3]


def test_a_solve_that_needs_an_unevaluable_predicate_is_refused() -> None:
    domain = DOMAIN.replace("(Pose ?p) (Done ?p) (Safe ?p))", "(Pose ?p) (Done ?p) (Safe ?p) (Blocked ?q))").replace(
        ":precondition (and (At ?q1) (Conf ?q2))", ":precondition (and (At ?q1) (Conf ?q2) (not (Blocked ?q2)))")
    stream = "(define (stream s) (:predicate (Blocked ?q)))"
    with pytest.raises(ProblemDefinitionError, match="'blocked' is declared in <stream> with no domain"):
        TampProblem.from_python(domain, stream, [("At", 0)], ("At", 1), {"Blocked": lambda q: False})


def test_a_typed_list_slip_in_an_action_is_named_at_its_precondition(tmp_path, capsys) -> None:
    """``:parameters (?q ?n - nozzle)`` types ?q as a nozzle too; ?q comes from s-aim's output, a
    sampled value with no type, so spray could never apply (a solve said unsolvable, silently)."""
    from pathlib import Path

    spray = Path(__file__).resolve().parents[1] / "corpus" / "spray"
    text = (spray / "domain.pddl").read_text()
    assert ":parameters (?q - object ?n - nozzle)" in text
    (tmp_path / "domain.pddl").write_text(text.replace(":parameters (?q - object ?n - nozzle)",
                                                       ":parameters (?q ?n - nozzle)"))
    assert main(["check", str(tmp_path / "domain.pddl"), str(spray / "stream.pddl")]) == 0
    _, err = capsys.readouterr()
    assert f"{tmp_path / 'domain.pddl'}:32:24: warning: parameter '?q' of action 'spray' has type 'nozzle', " \
           "but its precondition (atconf ...) holds values that 's-aim' samples there" in err  # travel puts them there
    assert main(["check", str(spray / "domain.pddl"), str(spray / "stream.pddl")]) == 0
    _, err = capsys.readouterr()
    assert "warning" not in err


CARRIED_DOMAIN = """(define (domain probe)
  (:requirements :strips :typing)
  (:types surface)
  (:constants table - surface)
  (:predicates (Conf ?q) (AtConf ?q) (Near ?q ?s) (Visited ?s - surface))
  (:action move :parameters (?a ?b) :precondition (and (AtConf ?a) (Conf ?b))
     :effect (and (AtConf ?b) (not (AtConf ?a))))
  (:action visit :parameters (?q ?s - surface) :precondition (and (AtConf ?q) (Near ?q ?s))
     :effect (Visited ?s)))"""
CARRIED_STREAMS = """(define (stream probe)
  (:stream s-conf :inputs (?x) :domain (Conf ?x) :outputs (?q) :certified (Conf ?q))
  (:stream t-near :inputs (?q) :domain (Conf ?q) :certified (Near ?q table)))"""


def test_a_typed_list_slip_is_found_where_sampled_values_are_carried_to(tmp_path, capsys) -> None:
    """No stream certifies an output in ``visit``'s preconditions: ``AtConf`` gets a sampled conf
    from ``move``'s effect, ``Near`` from t-near's input. The solve said "unsolvable" and
    ``tamp check`` said nothing; the slip is now named, and the same domain typed as meant is not."""
    from tamp.api import solve
    from tamp.problem import TampProblem
    from tamp.status import Status

    (tmp_path / "domain.pddl").write_text(CARRIED_DOMAIN)
    (tmp_path / "stream.pddl").write_text(CARRIED_STREAMS)
    assert main(["check", str(tmp_path / "domain.pddl"), str(tmp_path / "stream.pddl")]) == 0
    _, err = capsys.readouterr()
    assert f"{tmp_path / 'domain.pddl'}:8:67: warning: parameter '?q' of action 'visit' has type 'surface', " \
           "but its precondition (atconf ...) holds values that 's-conf' samples there" in err

    def s_conf(x):
        yield (x + 3,)

    streams = {"s-conf": s_conf, "t-near": lambda q: q > 7}
    meant = CARRIED_DOMAIN.replace(":parameters (?q ?s - surface)", ":parameters (?q - object ?s - surface)")
    (tmp_path / "domain.pddl").write_text(meant)
    assert main(["check", str(tmp_path / "domain.pddl"), str(tmp_path / "stream.pddl")]) == 0
    _, err = capsys.readouterr()
    assert "warning" not in err
    s = solve(TampProblem.from_python(meant, CARRIED_STREAMS, [("Conf", 0), ("AtConf", 0)], ("Visited", "table"),
                                      streams), algorithm="adaptive", max_time=20, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [st.action for st in s.plan] == ["move", "visit"] and s.plan[-1].args == (9, "table")


def test_negated_derived_needs_are_found_in_pr2_rel_only() -> None:
    """``not Unsafe`` rests on ``AtWorldPose``, which needs ``compose-poses``' ``TForm`` facts:
    the optimistic algorithms call that stream on every real input. No other pair of PDDLStream's
    (nor tamp's own domains with a stream file) has such a need: a sampler's ``Pose``
    beside ``AtPose`` in an ``Unsafe`` body is none."""
    from tamp.algorithms.polarity import negated_derived_needs, predicate_polarity

    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    folders = {name: PDDLSTREAM / name for name in PAIRS}
    folders.update({p.parent.name: p.parent for p in [*root.glob("domains/*/stream.pddl"),
                                                      *root.glob("tests/corpus/*/stream.pddl")]})
    assert {"blocks2d", "panda_kitchen", "rooms", "spray"} <= set(folders)
    found = {}
    for name, folder in folders.items():
        domain = parse_domain((folder / "domain.pddl").read_text(), "domain.pddl")
        spec = parse_streams((folder / "stream.pddl").read_text(), domain, "stream.pddl")
        found[name] = [(n.outer, n.inner, n.predicate, n.streams) for n in negated_derived_needs(domain, spec.streams, predicate_polarity(domain))]
    assert {k: v for k, v in found.items() if v} == {
        "pybullet_retired_pr2_rel": [("unsafe", "atworldpose", "tform", ("compose-poses",))]}

"""Conditional streams (PDDLStream's exogenous streams): a fact that actions change, or a derived
one, in a stream's :domain. The stream is called on the static facts of its domain; what it
certifies holds only in the states where the rest of the domain holds.

The domain is written for these tests: a robot walks between spots of a room, along paths it can
plan only while the room is lit (a lamp or daylight, a derived predicate), or along a corridor
known in any light; it naps only in the dark, by the door; a spot is visible only while lit."""
from __future__ import annotations

import pytest

from tamp import WildOutput
from tamp.api import solve
from tamp.cli import main
from tamp.errors import PDDLError, StreamError
from tamp.pddl import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tamp.problem import TampProblem
from tamp.status import Status
from tests.conftest import PDDLSTREAM

DOMAIN = """(define (domain darkroom)
  (:requirements :strips :negative-preconditions :derived-predicates :equality)
  (:constants home)
  (:predicates (Room ?r) (Conf ?r ?q) (Corridor ?r ?q1 ?q2) (Path ?r ?q1 ?t ?q2) (At ?q) (LampOn ?r)
               (Day) (Lit ?r) (Visible ?r ?q) (Napped) (Bed ?q))
  (:derived (Lit ?r) (and (Room ?r) (or (LampOn ?r) (Day))))
  (:action switch-on :parameters (?r) :precondition (and (Room ?r) (not (LampOn ?r))) :effect (LampOn ?r))
  (:action switch-off :parameters (?r) :precondition (LampOn ?r) :effect (not (LampOn ?r)))
  (:action walk :parameters (?r ?q1 ?t ?q2) :precondition (and (Path ?r ?q1 ?t ?q2) (At ?q1))
    :effect (and (At ?q2) (not (At ?q1))))
  (:action nap :parameters (?r ?q) :precondition (and (Conf ?r ?q) (Bed ?q) (At ?q) (not (Lit ?r))) :effect (Napped)))"""
STREAMS = """(define (stream darkroom)
  (:stream s-path :inputs (?r ?q1 ?q2) :domain (and (Conf ?r ?q1) (Conf ?r ?q2) (Lit ?r))
    :outputs (?t) :certified (Path ?r ?q1 ?t ?q2))
  (:stream s-home :inputs (?r ?q) :domain (and (Conf ?r ?q) (Conf ?r home) (LampOn ?r))
    :outputs (?t) :certified (Path ?r ?q ?t home))
  (:stream s-corridor :inputs (?r ?q1 ?q2) :domain (Corridor ?r ?q1 ?q2)
    :outputs (?t) :certified (Path ?r ?q1 ?t ?q2))
  (:stream t-visible :inputs (?r ?q) :domain (and (Conf ?r ?q) (Lit ?r)) :certified (Visible ?r ?q)))"""
SPOTS = ("door", "desk", "bed", "home")


def streams(calls: list | None = None):
    def s_path(r, q1, q2):
        if q1 != q2:
            yield (("lit", q1, q2),)

    def s_home(r, q):
        if q != "home":
            yield (("lamp", q, "home"),)

    def s_corridor(r, q1, q2):
        yield (("corridor", q1, q2),)

    def t_visible(r, q):
        if calls is not None:
            calls.append(q)
        return q != "bed"

    return {"s-path": s_path, "s-home": s_home, "s-corridor": s_corridor, "t-visible": t_visible}


def problem(start="door", goal=("At", "desk"), lamp=False, day=False, corridor=(), calls=None):
    init = [("Room", "room"), ("At", start), ("Bed", "door")] + [("Conf", "room", q) for q in SPOTS]
    init += [("LampOn", "room")] * lamp + [("Day",)] * day + [("Corridor", "room", a, b) for a, b in corridor]
    return TampProblem.from_python(DOMAIN, STREAMS, init, goal, streams(calls))


def replay(plan, start="door", lamp=False, day=False) -> dict:
    """The domain's rules, read from its text: a path of kind 'lit' needs the room lit, 'lamp'
    (s-home) the lamp on, when it is walked; a 'corridor' one any light."""
    state = {"at": start, "lamp": lamp, "napped": False, "seen": set()}
    for i, step in enumerate(plan):
        lit = state["lamp"] or day
        if step.action == "switch-on":
            assert not state["lamp"], f"step {i}: the lamp is on already"
            state["lamp"] = True
        elif step.action == "switch-off":
            assert state["lamp"], f"step {i}: the lamp is off"
            state["lamp"] = False
        elif step.action == "walk":
            _, q1, t, q2 = step.args
            kind, a, b = t
            assert (a, b) == (q1, q2) == (state["at"], q2), f"step {i}: {t} does not go from {state['at']}"
            assert kind != "lit" or lit, f"step {i}: walked a path planned in the light, in the dark"
            assert kind != "lamp" or state["lamp"], f"step {i}: walked a lamp path with the lamp off"
            state["at"] = q2
        elif step.action == "nap":
            assert not lit and step.args[1] == state["at"] == "door", f"step {i}: napped in the light or elsewhere"
            state["napped"] = True
        else:
            raise AssertionError(f"step {i}: unknown action {step.action}")
    return state


ALGORITHMS = ["adaptive", "focused", "incremental"]


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_path_planned_in_the_light_is_walked_in_the_light(algorithm: str) -> None:
    s = solve(problem(goal=("and", ("At", "desk"), ("not", ("LampOn", "room")))), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["switch-on", "walk", "switch-off"]
    end = replay(s.plan)
    assert end["at"] == "desk" and not end["lamp"]


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_fact_that_held_holds_again_when_its_condition_does(algorithm: str) -> None:
    """Lamp on at the start: nap (in the dark) first, then light the room again to walk."""
    s = solve(problem(goal=("and", ("Napped",), ("At", "desk")), lamp=True), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["switch-off", "nap", "switch-on", "walk"]
    end = replay(s.plan, lamp=True)
    assert end["napped"] and end["at"] == "desk"


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_unconditional_facts_of_a_conditional_predicate_hold_in_the_dark(algorithm: str) -> None:
    """s-corridor certifies Path too, on a static domain: its paths need no light."""
    s = solve(problem(corridor=[("door", "desk")]), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [(step.action, step.args[2]) for step in s.plan] == [("walk", ("corridor", "door", "desk"))]
    assert replay(s.plan)["at"] == "desk"


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_derived_fact_in_a_domain_is_read_in_each_state(algorithm: str) -> None:
    s = solve(problem(day=True), algorithm=algorithm, max_time=30, seed=0)  # daylight: Lit with the lamp off
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["walk"]
    replay(s.plan, day=True)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_goal_on_a_conditional_test_needs_its_condition_at_the_end(algorithm: str) -> None:
    calls: list = []
    s = solve(problem(goal=("Visible", "room", "desk"), calls=calls), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["switch-on"]
    assert "desk" in calls
    s = solve(problem(goal=("Visible", "room", "bed")), algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.UNSOLVABLE  # t-visible refuses the bed
    assert "t-visible failed 1 of 1" in s.message if algorithm != "incremental" else \
        "the goal facts (visible room bed) cannot be reached" in s.message


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_constant_in_a_conditional_fact(algorithm: str) -> None:
    """s-home certifies (Path ?r ?q ?t home) while the lamp is on (not by daylight)."""
    s = solve(problem(goal=("and", ("At", "home"), ("not", ("LampOn", "room"))), day=True), algorithm=algorithm,
              max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    end = replay(s.plan, day=True)
    assert end["at"] == "home" and not end["lamp"]


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("lamp,spot", [(False, "desk"), (True, "desk"), (True, "bed")])
def test_a_conditional_test_under_not_is_read_in_the_state(algorithm: str, lamp: bool, spot: str) -> None:
    """sneak needs (not (Visible ?r ?q)): a spot is visible only while lit (t-visible says the bed
    never is). With the lamp on at the desk, a plan walks to the bed or puts the lamp out first."""
    text = DOMAIN.replace("(:action nap", "(:action sneak :parameters (?r ?q) :precondition (and (Conf ?r ?q) (At ?q) "
                                           "(not (Visible ?r ?q))) :effect (Napped))\n  (:action nap")
    init = [("Room", "room"), ("At", spot), ("Bed", "door")] + [("Conf", "room", q) for q in SPOTS]
    s = solve(TampProblem.from_python(text, STREAMS, init + [("LampOn", "room")] * lamp, ("Napped",), streams()),
              algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    at, on = spot, lamp
    for step in s.plan:
        if step.action == "walk":
            assert step.args[1] == at and (step.args[2][0] != "lit" or on)
            at = step.args[3]
        elif step.action == "switch-off":
            on = False
        else:
            assert step.action == "sneak" and step.args[1] == at
            assert not (on and at != "bed"), f"sneaked at the {at}, visible in the light"
    assert s.plan[-1].action == "sneak" and len(s.plan) == (2 if lamp and spot == "desk" else 1)


def test_the_compiled_domain_reads_conditional_predicates_in_the_state() -> None:
    domain = parse_domain(DOMAIN)
    spec = parse_streams(STREAMS, domain)
    cond = spec.conditional
    assert cond is not None
    assert cond.streams == ("s-path", "s-home", "t-visible") and cond.predicates == ("path", "visible")
    s_path = next(s for s in spec.streams if s.name == "s-path")
    assert [str(a) for a in s_path.domain] == ["(conf ?r ?q1)", "(conf ?r ?q2)"]  # called on the static facts
    assert "(s-path@result ?r ?q1 ?q2 ?t)" in [str(a) for a in s_path.certified]
    corridor = next(s for s in spec.streams if s.name == "s-corridor")
    assert [str(a) for a in corridor.certified] == ["(path ?r ?q1 ?t ?q2)", "(path@fixed ?r ?q1 ?t ?q2)"]
    extended = spec.extend(domain)
    walk = next(a for a in extended.actions if a.name == "walk")
    assert "path@now" in str(walk.precondition) and {"path@now", "visible@now"} <= extended.derived
    assert len(spec.warnings) == 3  # s-path and t-visible (Lit, derived), s-home (LampOn, a fluent)
    assert "a fluent (action 'switch-on' changes it)" in spec.warnings[1].message


def test_no_stream_file_without_a_state_fact_changes() -> None:
    domain = parse_domain(DOMAIN)
    text = STREAMS.replace("(Lit ?r)", "").replace("(LampOn ?r)", "")
    spec = parse_streams(text, domain)
    assert spec.conditional is None and spec.extend(domain) == domain


def test_an_input_bound_only_by_a_state_fact_is_refused() -> None:
    text = """(define (stream s) (:stream s-at :inputs (?q) :domain (At ?q) :outputs (?t)
      :certified (Path home ?q ?t ?q)))"""
    with pytest.raises(PDDLError) as err:
        parse_streams(text, parse_domain(DOMAIN), "s.pddl")
    assert "input '?q' of 's-at' is constrained only by facts that actions change" in str(err.value)
    assert "s.pddl:1:" in str(err.value)


def test_strict_pddl_refuses_a_state_fact_in_a_domain() -> None:
    with pytest.raises(PDDLError) as err:
        parse_streams(STREAMS, parse_domain(DOMAIN), "s.pddl", strict=True)
    assert "s.pddl:2:81: error: the :domain of stream 's-path' has (lit ?r), a derived predicate" in str(err.value)
    assert "PDDLStream's exogenous streams" in str(err.value)


def test_a_conditional_stream_cannot_give_wild_facts_of_a_conditional_predicate() -> None:
    base = streams()

    def s_path(r, q1, q2):
        yield WildOutput(facts=[("Path", r, q1, ("lit", q1, q2), q2)])

    p = TampProblem.from_python(DOMAIN, STREAMS, [("Room", "room"), ("At", "door"), ("Conf", "room", "door"),
                                                  ("Conf", "room", "desk")], ("At", "desk"), {**base, "s-path": s_path})
    with pytest.raises(StreamError, match="'Path' is a conditional predicate and 's-path' a conditional stream"):
        solve(p, algorithm="incremental", max_time=30, seed=0)


def test_wild_facts_of_an_unconditional_stream_hold_in_the_dark() -> None:
    def nothing(*inputs):
        return iter(())

    def s_corridor(r, q1, q2):
        yield WildOutput(facts=[("Path", r, q2, ("corridor", q2, "bed"), "bed")])
        yield (("corridor", q1, q2),)

    p = TampProblem.from_python(DOMAIN, STREAMS, [("Room", "room"), ("At", "door"), ("Corridor", "room", "door", "desk")]
                                + [("Conf", "room", q) for q in SPOTS], ("At", "bed"),
                                {**streams(), "s-corridor": s_corridor, "s-path": nothing, "s-home": nothing})
    s = solve(p, algorithm="incremental", max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.args[2][0] for step in s.plan] == ["corridor", "corridor"]
    assert s.stats["streams"]["s-corridor"]["wild_facts"] == 1
    replay(s.plan)


# -- PDDLStream's advanced/exogenous, its files unchanged ------------------------------------
@pytest.mark.skipif(not PDDLSTREAM.exists(), reason="shared/pddlstream not present")
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_pddlstream_exogenous_phones_before_it_moves_and_picks(algorithm: str, capsys) -> None:
    folder = PDDLSTREAM / "advanced_exogenous"
    from tests.corpus.advanced_exogenous import problem as module  # noqa: F401  (the folder is importable)
    from tamp.loading import load

    for name, plan in (("latent", ["phone", "move", "pick"]), ("seen", ["move", "pick"])):
        p = load(domain=folder / "domain.pddl", stream=folder / "stream.pddl",
                 problem="tests/corpus/advanced_exogenous/problem.py", name=name)
        s = solve(p, algorithm=algorithm, max_time=30, seed=0)
        assert s.status is Status.SOLVED, s.message
        assert [step.action for step in s.plan] == plan
        q = s.plan[-1].args[2]  # the pick's conf: inv-kin's answer on the block's pose
        assert s.plan[-2].args[2] == q and s.plan[-2].args[0] == (0.0, 1.0)
        heads = {f[0] for f in s.certificate}  # the stream file's facts, not their compiled names
        assert ("kin", q, s.plan[-1].args[1]) in s.certificate and {"motion", "conf"} <= heads
        assert not any("@" in h for h in heads), heads
        if name == "latent":
            assert repr(q) == "inv_kin(L(None))" and s.plan[0].args == ("block1", s.plan[-1].args[1])
        else:
            assert q == (1.0, 1.0)


def test_tamp_check_reports_pddlstream_exogenous_streams(capsys) -> None:
    if not PDDLSTREAM.exists():
        pytest.skip("shared/pddlstream not present")
    folder = PDDLSTREAM / "advanced_exogenous"
    assert main(["check", str(folder / "domain.pddl"), str(folder / "stream.pddl")]) == 0
    out, err = capsys.readouterr()
    assert f"{folder / 'stream.pddl'}:4:28: warning: the :domain of stream 'inv-kin' has (observable ?p), " \
           "a fluent (action 'phone' changes it)" in err
    assert f"{folder / 'stream.pddl'}:10:18: warning: the :domain of stream 'motion' has (conf ?q1)" in err
    assert "2 stream(s) (2 conditional: inv-kin, motion), 0 function(s)" in out


@pytest.mark.parametrize("algorithm", ["adaptive", "focused"])
def test_a_conditional_stream_may_also_be_a_fluent_one(algorithm: str) -> None:
    """s-path with :fluents (At) as well: it is given the robot's spot in the plan's state, and
    its paths still hold only while the room is lit."""
    text = STREAMS.replace(":domain (and (Conf ?r ?q1) (Conf ?r ?q2) (Lit ?r))\n    :outputs (?t)",
                           ":domain (and (Conf ?r ?q1) (Conf ?r ?q2) (Lit ?r)) :fluents (At)\n    :outputs (?t)")
    assert ":fluents (At)" in text
    seen = []

    def s_path(r, q1, q2, fluents=()):
        seen.append(tuple(fluents))
        if q1 != q2:
            yield (("lit", q1, q2),)

    init = [("Room", "room"), ("At", "door"), ("Bed", "door")] + [("Conf", "room", q) for q in SPOTS]
    p = TampProblem.from_python(DOMAIN, text, init, ("and", ("At", "desk"), ("not", ("LampOn", "room"))),
                                {**streams(), "s-path": s_path})
    s = solve(p, algorithm=algorithm, max_time=30, seed=0)
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan] == ["switch-on", "walk", "switch-off"]
    assert (("at", "door"),) in seen
    replay(s.plan)

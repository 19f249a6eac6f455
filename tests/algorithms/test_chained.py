"""Samplers that feed themselves (a pose on a pose) share their stand-ins along the chain; every
other sampler keeps one stand-in per instance."""
from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from tamp.algorithms.optimistic import StandIns, chained_samplers, paired_positions
from tamp.algorithms.skeletons import Creators
from tamp.loading import load
from tamp.pddl.domain_parser import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tests.conftest import PDDLSTREAM

CORPUS = Path(__file__).resolve().parents[1] / "corpus"
STACKER = CORPUS / "stacker"

DOMAIN = """
(define (domain relay)
  (:requirements :strips)
  (:predicates (Red ?x) (Blue ?x) (Conf ?q) (Grasp ?g) (Kin ?g ?q) (At ?x))
  (:action go :parameters (?x) :precondition (Red ?x) :effect (At ?x)))
"""

STREAMS = """
(define (stream relay)
  (:stream to-blue :inputs (?x) :domain (Red ?x) :outputs (?y) :certified (Blue ?y))
  (:stream to-red :inputs (?y) :domain (Blue ?y) :outputs (?z) :certified (Red ?z))
  (:stream ik :inputs (?g) :domain (Grasp ?g) :outputs (?q) :certified (and (Conf ?q) (Kin ?g ?q)))
  (:stream retract :inputs (?q) :domain (Conf ?q) :outputs (?g) :certified (Blue ?g)))
"""


def decls_of(problem) -> list:
    return list(problem.streams.streams)


def test_a_sampler_on_its_own_outputs_is_chained_and_one_on_another_s_is_not() -> None:
    """stacker's s-stack (a pose on a pose) is chained; s-table (a pose on the table) is not."""
    problem = load(STACKER, name="tower", seed=0)
    assert chained_samplers(decls_of(problem)) == {"s-stack": frozenset({"s-stack"})}


def test_samplers_that_feed_each_other_are_one_chain() -> None:
    """to-blue feeds to-red and to-red feeds to-blue: one chain; ik feeds retract, which feeds
    to-red, but nothing feeds ik back: not chained."""
    spec = parse_streams(STREAMS, parse_domain(DOMAIN))
    assert chained_samplers(spec.streams) == {"to-blue": frozenset({"to-blue", "to-red"}),
                                                   "to-red": frozenset({"to-blue", "to-red"})}


@pytest.mark.skipif(not PDDLSTREAM.exists(), reason="PDDLStream's example files are not beside the checkout")
def test_pddlstreams_tamp_domains_have_no_chain_but_its_kitchen_pushes_do() -> None:
    """continuous_tamp's samplers (a pose in a region, a grasp, an IK, a motion) keep a stand-in
    per instance; in PDDLStream's kitchen a push gives a pose from a pose."""
    for name, chained in (("continuous_tamp", set()), ("kitchen", {"sample-push"})):
        problem = load(domain=PDDLSTREAM / name / "domain.pddl", stream=PDDLSTREAM / name / "stream.pddl",
                       problem=CORPUS / name / "problem.py")
        assert chained <= set(chained_samplers(decls_of(problem))), name
        if not chained:
            assert chained_samplers(decls_of(problem)) == {}


def test_a_chained_instance_on_a_stand_in_shares_its_output_remembering_one_link() -> None:
    """On a real pose, or on a stand-in from outside the chain, each instance has its own
    stand-in; on a stand-in of the chain it shares with every instance on a stand-in made by
    the same sampler from the same real inputs (whatever stand-in that one stood on), and not
    with one on a stand-in made from other real inputs."""
    s = StandIns(chained={"s-stack": frozenset({"s-stack"})})
    table_b, table_b2 = s.name(("s-table", ("b",), 0)), s.name(("s-table", ("b", "again"), 0))
    on_b = s.name(("s-stack", ("c", "b", table_b), 0))      # c on b at one table pose of b
    on_b2 = s.name(("s-stack", ("c", "b", table_b2), 0))    # ... at another: s-table is no link
    assert len({table_b, table_b2, on_b, on_b2}) == 4
    d_on_c = s.name(("s-stack", ("d", "c", on_b), 0))
    d_on_c2 = s.name(("s-stack", ("d", "c", on_b2), 0))     # c on b again: shared
    assert d_on_c == d_on_c2
    on_a = s.name(("s-stack", ("c", "a", "q2"), 0))         # c on a, at a real pose of a
    d_on_c_on_a = s.name(("s-stack", ("d", "c", on_a), 0))  # not on b: not shared
    assert d_on_c_on_a not in (d_on_c, on_a)
    assert s.keys[d_on_c] == [("s-stack", ("d", "c", on_b), 0), ("s-stack", ("d", "c", on_b2), 0)]
    assert s.origin[d_on_c] == ("s-stack", ("d", "c", on_b), 0)
    # a sampler that is not chained keeps one stand-in per instance, even on chained stand-ins
    assert s.name(("ik", ("d", d_on_c), 0)) != s.name(("ik", ("d", d_on_c_on_a), 0))
    assert s.name(("ik", ("d", d_on_c), 0)) == s.name(("ik", ("d", d_on_c), 0))


def test_a_sampler_making_two_kinds_it_takes_is_paired_at_those_inputs() -> None:
    """refuel's pour makes a tank level and a pump stock and takes both (not the amount, which
    s-amount makes): paired at positions 1 and 2; stacker's s-stack makes and takes poses only."""
    for folder, name, expected in ((STACKER, "tower", {}), (CORPUS / "refuel", "small", {"pour": frozenset({1, 2})})):
        decls = decls_of(load(folder, name=name, seed=0))
        assert paired_positions(decls, chained_samplers(decls)) == expected


@pytest.mark.skipif(not PDDLSTREAM.exists(), reason="PDDLStream's example files are not beside the checkout")
def test_pddlstreams_kitchen_and_rmmp_chains_are_not_paired() -> None:
    """kitchen's sample-push takes two poses of a block and makes gripper poses (one kind);
    rmmp's s-forward makes a mode from a mode."""
    for name, folder in (("kitchen", "kitchen"), ("continuous_tamp_rmmp", "continuous_tamp_rmmp")):
        problem = load(domain=PDDLSTREAM / name / "domain.pddl", stream=PDDLSTREAM / name / "stream.pddl",
                       problem=CORPUS / folder / "problem.py")
        decls = decls_of(problem)
        assert chained_samplers(decls) and paired_positions(decls, chained_samplers(decls)) == {}


def pour_stand_ins() -> StandIns:
    return StandIns(chained={"pour": frozenset({"pour"})}, paired={"pour": frozenset({1, 2})})


def test_a_sampler_on_two_inputs_of_its_chain_shares_its_outputs_over_them() -> None:
    """pour(amount, level, stock) -> (level, stock): every pour of one amount shares its two
    outputs, whatever level and stock it pours from (real values or stand-ins of the chain); a
    pour of another amount has its own. A sampler on one input of its chain (s-stack) keeps one
    stand-in per instance on real values."""
    s = pour_stand_ins()
    level, stock = s.name(("pour", ("a", "0", "100"), 0)), s.name(("pour", ("a", "0", "100"), 1))
    assert level != stock
    assert s.name(("pour", ("a", "10", "90"), 0)) == level and s.name(("pour", ("a", "10", "90"), 1)) == stock
    assert s.name(("pour", ("a", level, stock), 0)) == level  # a pour from its own outputs: shared
    other = s.name(("pour", ("b", level, "100"), 0))
    assert other not in (level, stock) and s.name(("pour", ("b", "0", stock), 0)) == other
    assert s.keys[level] == [("pour", ("a", "0", "100"), 0), ("pour", ("a", "10", "90"), 0),
                             ("pour", ("a", level, stock), 0)]
    one = StandIns(chained={"s-stack": frozenset({"s-stack"})})
    assert one.name(("s-stack", ("c", "b", "q1"), 0)) != one.name(("s-stack", ("c", "b", "q2"), 0))


def test_a_shared_output_of_a_sampler_on_two_chain_inputs_is_made_by_the_instance_the_plan_pours_from() -> None:
    """Two pours of one amount share their outputs; the plan fills from 20 in the tank and 80 in
    the pump, so that pour makes them in the stream plan, though the other was first."""
    s = pour_stand_ins()
    for l1, s1 in (("10", "90"), ("20", "80")):
        outs = [s.name(("pour", ("a", l1, s1), i)) for i in (0, 1)]
        s.assumed[("pour", ("a", l1, s1))] = ([("Fill", "a", l1, outs[0], s1, outs[1])], outs)
    level = s.name(("pour", ("a", "10", "90"), 0))
    plan = (SimpleNamespace(args=("tanker", "pump1", "a", "20", level, "80", s.name(("pour", ("a", "20", "80"), 1)))),)
    relied = {f: True for key in (("pour", ("a", "10", "90")), ("pour", ("a", "20", "80"))) for f in s.assumed[key][0]}
    assert s.origin[level][1] == ("a", "10", "90")
    assert Creators(s, plan, relied)(level) == ("pour", ("a", "20", "80"))


def test_without_chains_stand_ins_are_numbered_as_before() -> None:
    s = StandIns(chained={})
    names = [s.name(("ik", (str(i),), 0)) for i in range(3)] + [s.name(("ik", ("0",), 0))]
    assert names == ["@0", "@1", "@2", "@0"] and not s.keys


def shared_pose() -> tuple[StandIns, str, str, str]:
    """d's pose on c, shared by c on b at two table poses of b: (stand-ins, the shared one, the
    two poses of c), each instance assuming its Pose and Rests facts."""
    s = StandIns(chained={"s-stack": frozenset({"s-stack"})})
    on_b = s.name(("s-stack", ("c", "b", s.name(("s-table", ("b",), 0))), 0))
    on_b2 = s.name(("s-stack", ("c", "b", s.name(("s-table", ("b", "again"), 0))), 0))
    for support in (on_b, on_b2):
        out = s.name(("s-stack", ("d", "c", support), 0))
        s.assumed[("s-stack", ("d", "c", support))] = ([("Pose", "d", out), ("Rests", "d", out, "c", support)], [out])
    return s, out, on_b, on_b2


def test_a_plan_s_shared_stand_in_is_made_by_the_instance_on_the_values_the_plan_takes() -> None:
    """d goes onto c where the plan put c (its second pose): that instance makes d's pose in
    the stream plan, though the first made the stand-in, and though the validator also looked
    up the Rests fact over c's other pose (an existential's candidate that failed)."""
    s, d_pose, on_b, on_b2 = shared_pose()
    plan = (SimpleNamespace(args=("c", on_b2, "b")), SimpleNamespace(args=("d", d_pose, "c")))
    relied = {("Rests", "d", d_pose, "c", on_b): True, ("AtPose", "c", on_b): False,
              ("Rests", "d", d_pose, "c", on_b2): True, ("AtPose", "c", on_b2): True}
    assert s.origin[d_pose][1] == ("d", "c", on_b)
    assert Creators(s, plan, relied)(d_pose) == ("s-stack", ("d", "c", on_b2))
    # a plan that takes neither of c's poses: the instance whose facts it relies on more
    plan = (SimpleNamespace(args=("d", d_pose, "c")),)
    assert Creators(s, plan, {("Rests", "d", d_pose, "c", on_b2): True})(d_pose) == ("s-stack", ("d", "c", on_b2))
    assert Creators(s, plan, {})(d_pose) == ("s-stack", ("d", "c", on_b))  # neither: the first


def test_a_choice_that_would_make_a_stand_in_its_own_ancestor_falls_back_to_its_first_instance() -> None:
    """c's pose on c (a plan that gives one shared stand-in two values): the instance on the
    shared stand-in itself is not taken; the one it was first made for is."""
    s = StandIns(chained={"s-stack": frozenset({"s-stack"})})
    below = s.name(("s-stack", ("c", "c", s.name(("s-stack", ("c", "c", "q0"), 0))), 0))
    x = s.name(("s-stack", ("c", "c", below), 0))
    assert s.name(("s-stack", ("c", "c", x), 0)) == x  # the same link on itself: shared
    for key in s.keys[x]:
        s.assumed[key[:2]] = ([("Rests", "c", x, "c", key[1][2])], [x])
    plan = (SimpleNamespace(args=("c", x, "c")),)
    assert Creators(s, plan, {("Rests", "c", x, "c", x): True})(x) == ("s-stack", ("c", "c", below))

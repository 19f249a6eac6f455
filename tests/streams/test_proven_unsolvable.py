"""Panda problems that no plan can solve end `unsolvable` at once, by the relaxed proof
(tamp/algorithms/proof.py), not at their time budget: pose samplers never run out, but no plan
can pick an object no grasp fits, nor one whose every grasp the IK finds out of reach."""
from __future__ import annotations

import random

import pytest

from tamp.api import solve
from tamp.problem import TampProblem
from tamp.status import Status
from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World
from tamp.streams.kitchen import kitchen_streams
from tests.conftest import ROOT

READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))
DOMAIN = ROOT / "domains" / "panda_kitchen" / "domain.pddl"
STREAM = ROOT / "domains" / "panda_kitchen" / "stream.pddl"


def build(world: World, shape: tuple[float, float, float], x: float) -> TampProblem:
    world.add_box("table", (1.6, 1.2, 0.04), Pose.of((0.8, 0.0, -0.02)), movable=False)
    robot = Panda(world, "panda", Pose())
    world.add_region("top", "table", (0.2, -0.58), (1.58, 0.58))
    world.add_region("bin", "table", (0.30, 0.22), (0.52, 0.44))
    world.add_box("obj", shape, Pose.of((x, -0.2, shape[2] / 2 + 0.001)))
    robot.set_conf(READY)
    pose = world.pose("obj")
    init = [("Conf", READY), ("AtConf", READY), ("HandEmpty",), ("CanMove",), ("Pose", "obj", pose),
            ("AtPose", "obj", pose), ("Stackable", "obj", "top"), ("Stackable", "obj", "bin")]
    streams = PickPlaceStreams(world, robot, seed=random.Random(0).randrange(2 ** 31), start=READY)
    return TampProblem.from_python(DOMAIN.read_text(), STREAM.read_text(), init, ("On", "obj", "bin"),
                                   kitchen_streams(streams), {"obj": "item", "top": "region", "bin": "region"})


@pytest.mark.parametrize("case,shape,x,named", [
    ("no grasp fits", (0.12, 0.12, 0.02), 0.5, "streams that gave nothing at all: sample-grasp('obj')"),
    ("out of reach", (0.05, 0.05, 0.10), 1.05, "inverse-kinematics failed"),
])
def test_an_object_no_plan_can_pick_is_proven_unsolvable(case: str, shape, x: float, named: str) -> None:
    world = World()
    try:
        s = solve(build(world, shape, x), max_time=60, seed=0)
    finally:
        world.close()
    assert s.status is Status.UNSOLVABLE, s.message
    assert "the goal facts (on obj bin) cannot be reached" in s.message and named in s.message
    assert s.stats["relaxed_proofs"] >= 1 and s.stats["total_time"] < 20
    ik = s.stats["streams"]["inverse-kinematics"]
    if case == "no grasp fits":
        assert ik["calls"] == 0  # no grasp: never called
    else:  # every grasp's IK at the object's pose failed (at poses drawn in the regions some succeed:
        # the plan is given up after 8 failures at a pose of the problem's own, see Binder._never_gave)
        assert ik["failures"] >= 8


def test_the_same_object_within_reach_is_solved() -> None:
    world = World()
    try:
        s = solve(build(world, (0.05, 0.05, 0.10), 0.6), max_time=60, seed=0)
    finally:
        world.close()
    assert s.status is Status.SOLVED, s.message
    assert [step.action for step in s.plan if step.action in ("pick", "place")] == ["pick", "place"]

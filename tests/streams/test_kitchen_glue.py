"""tamp.streams.kitchen: PickPlaceStreams behind panda_kitchen's stream names and actions."""
from __future__ import annotations

from pathlib import Path

import pytest

from tamp.pddl import parse_domain
from tamp.pddl.stream_parser import parse_streams
from tamp.solution import PlanStep
from tamp.streams import Conf, Move, Panda, Pick, PickPlaceStreams, Place, Pose, World
from tamp.streams.kitchen import kitchen_command, kitchen_commands, kitchen_streams, replay_check

KITCHEN = Path(__file__).resolve().parents[2] / "domains" / "panda_kitchen"
READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))


def test_every_name_of_panda_kitchens_stream_file_has_its_callable_and_no_other() -> None:
    domain = parse_domain((KITCHEN / "domain.pddl").read_text())
    spec = parse_streams((KITCHEN / "stream.pddl").read_text(), domain)
    declared = {d.name for d in spec.streams + spec.functions + spec.predicates}
    world = World()
    try:
        world.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.6, 0.0, -0.025)), movable=False)
        streams = PickPlaceStreams(world, Panda(world), seed=0, start=READY)
        functions = kitchen_streams(streams)
        assert {n.lower() for n in functions} == declared  # PDDL names are case-insensitive
        assert functions["sample-pose"].__func__ is PickPlaceStreams.sample_pose
    finally:
        world.close()


def test_each_action_gives_its_command_with_the_arguments_in_place() -> None:
    q1, traj, q2, grasp, pose = "q1", "traj", "q2", "grasp", "pose"
    assert kitchen_command(PlanStep("move_free", (q1, traj, q2))) == Move(traj)
    assert kitchen_command(PlanStep("move_holding", (q1, traj, q2, "box", grasp))) == Move(traj)
    assert kitchen_command(PlanStep("pick", ("box", pose, grasp, q1, traj))) == Pick("box", grasp, traj)
    assert kitchen_command(PlanStep("place", ("box", pose, grasp, q1, traj))) == Place("box", pose, grasp, traj)
    assert kitchen_commands([PlanStep("move_free", (q1, traj, q2))]) == [Move(traj)]
    with pytest.raises(ValueError, match="not an action of panda_kitchen's domain: clean"):
        kitchen_command(PlanStep("clean", ("cabbage", "sink")))


def test_the_replay_check_of_an_empty_plan_names_the_goal_that_does_not_hold() -> None:
    world = World()
    try:
        world.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.6, 0.0, -0.025)), movable=False)
        robot = Panda(world)
        check = replay_check(world, robot, READY, lambda w: False)
        assert check([]) == ["the goal does not hold after the plan"]
        assert replay_check(world, robot, READY, lambda w: True)([]) == []
    finally:
        world.close()

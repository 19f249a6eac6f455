"""A start no plan can leave is an error that says what is wrong, not motions or picks that
silently never come: a conf outside the arm's joint limits, an arm in the scene, an object in
another body."""
from __future__ import annotations

import pytest

from tamp.errors import TampError
from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World

READY = Conf((0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785))
ZERO = Conf((0.0,) * 7)  # q4 = 0 is outside the Panda's datasheet range [-3.0718, -0.0698]


@pytest.fixture()
def world():
    w = World()
    w.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.6, 0.0, -0.025)), movable=False)
    yield w
    w.close()


def test_a_start_conf_outside_the_limits_is_refused_when_the_streams_are_made(world) -> None:
    robot = Panda(world)
    with pytest.raises(TampError, match=r"the start conf conf\(0\.00 .*\) is outside the arm's joint limits: "
                                        r"q4 = 0\.0000 outside \[-3\.0718, -0\.0698\]"):
        PickPlaceStreams(world, robot, seed=0, start=ZERO)
    robot.set_conf(ZERO)  # the robot's own conf is the start when none is given
    with pytest.raises(TampError, match="q4 = 0.0000 outside"):
        PickPlaceStreams(world, robot, seed=0)


def test_a_motion_from_a_conf_outside_the_limits_raises_and_one_inside_is_planned(world) -> None:
    robot = Panda(world)
    streams = PickPlaceStreams(world, robot, seed=0, start=READY)
    with pytest.raises(TampError, match=r"cannot plan a motion from conf\(0\.00 .*q4 = 0\.0000 outside"):
        next(streams.plan_free_motion(ZERO, READY))
    with pytest.raises(TampError, match=r"cannot plan a motion to conf"):
        next(streams.plan_free_motion(READY, ZERO))
    other = Conf((0.3, -0.5, 0.0, -2.0, 0.0, 1.6, 0.785))
    (trajectory,) = next(streams.plan_free_motion(READY, other))
    assert trajectory.path[0] == READY and trajectory.path[-1] == other


def test_an_arm_that_starts_in_a_body_is_refused_naming_it(world) -> None:
    robot = Panda(world)
    robot.set_conf(READY)
    hand = robot.tool_pose().position
    world.add_box("shelf", (0.1, 0.1, 0.02), Pose.of(hand), movable=False)  # right through the hand
    with pytest.raises(TampError, match=r"the arm at the start conf conf\(0\.00 -0\.79 .*\) collides with 'shelf'"):
        PickPlaceStreams(world, robot, seed=0, start=READY)


def test_an_object_that_starts_in_the_counter_is_refused_and_one_resting_on_it_is_not(world) -> None:
    robot = Panda(world)
    world.add_box("box", (0.05, 0.05, 0.1), Pose.of((0.5, 0.0, 0.05)))  # its base exactly on the top
    world.add_box("sunk", (0.05, 0.05, 0.1), Pose.of((0.5, 0.3, 0.0)))  # its centre at the top: 5 cm in
    with pytest.raises(TampError, match=r"'sunk' starts 50\.0 mm into 'counter' \(at pose\(0\.500 0\.300 0\.000"):
        PickPlaceStreams(world, robot, seed=0, start=READY)
    world.set_pose("sunk", Pose.of((0.5, 0.3, 0.05)))
    streams = PickPlaceStreams(world, robot, seed=0, start=READY)
    assert streams.start == READY


def test_an_object_that_starts_on_a_movable_one_is_refused(world) -> None:
    """Nothing in the streams keeps a box from being picked from under a cube: a stacked start
    is refused rather than planned into a cube left in the air. Side by side is fine."""
    robot = Panda(world)
    world.add_box("box", (0.1, 0.1, 0.1), Pose.of((0.5, 0.0, 0.05)))
    world.add_box("cube", (0.05, 0.05, 0.05), Pose.of((0.5, 0.0, 0.126)))  # 1 mm over the box
    world.add_box("beside", (0.05, 0.05, 0.05), Pose.of((0.5, 0.2, 0.025)))
    with pytest.raises(TampError, match="'cube' starts on 'box', which can move"):
        PickPlaceStreams(world, robot, seed=0, start=READY)
    world.set_pose("cube", Pose.of((0.5, -0.2, 0.025)))
    assert PickPlaceStreams(world, robot, seed=0, start=READY).start == READY


def test_an_arm_folded_into_itself_at_the_start_is_refused(world) -> None:
    robot = Panda(world)
    folded = Conf((0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.785))  # within the limits: the wrist folds onto the forearm
    assert not robot.limits.violations(folded.values)
    with pytest.raises(TampError, match=r"the arm at the start conf conf\(0\.00 0\.00 0\.00 -3\.00 .*\) collides with "
                                        r"itself \(links 4 and 6\)"):
        PickPlaceStreams(world, robot, seed=0, start=folded)

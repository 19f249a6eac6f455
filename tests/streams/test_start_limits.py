"""A configuration outside the arm's joint limits that a problem gives is an error naming the
joint, not motions that silently never come."""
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

"""The IK stream of PickPlaceStreams: when it gives up at once, and when it tries again."""
from __future__ import annotations

import numpy as np

from tamp.streams import Panda, PickPlaceStreams, Pose, World, side_grasps, top_grasps


def test_an_object_out_of_reach_ends_the_ik_stream_after_one_call_and_a_reachable_one_is_reached() -> None:
    """A box 1.3 m from the base: every top grasp's stream ends on its first call, with nothing
    (one IK call each, not ``ik_attempts``). A box at 0.5 m: a grasp is reached, with the tool at
    the approach pose and the approach ending at the grasp."""
    world = World()
    world.add_box("counter", (1.6, 1.4, 0.05), Pose.of((0.6, 0.0, -0.025)), movable=False)
    robot = Panda(world)
    world.add_box("near", (0.05, 0.05, 0.1), Pose.of((0.5, 0.0, 0.05)))
    world.add_box("far", (0.05, 0.05, 0.1), Pose.of((1.3, 0.0, 0.05)))
    streams = PickPlaceStreams(world, robot, seed=0, ik_attempts=3)
    try:
        far, near = world.pose("far"), world.pose("near")
        for grasp in top_grasps("far", (0.05, 0.05, 0.1)):
            before = streams.ik_stats.calls
            assert list(streams.inverse_kinematics("far", far, grasp)) == []
            assert streams.ik_stats.calls == before + 1
        reached = [(g, r) for g in top_grasps("near", (0.05, 0.05, 0.1))
                   for r in streams.inverse_kinematics("near", near, g) if r is not None]
        assert len(reached) >= 4  # of 4 grasps x 3 attempts
        for grasp, (conf, traj) in reached:
            assert traj.path[0] == conf
            assert np.allclose(streams.ik.forward(conf).position, grasp.approach_pose(near).position, atol=1e-3)
            assert np.allclose(streams.ik.forward(traj.path[-1]).position, grasp.tool_pose(near).position, atol=1e-3)
    finally:
        world.close()


def _approach_direction(grasp, pose: Pose) -> np.ndarray:
    """Where the hand comes from, horizontally: from the grasp's tool point towards its palm."""
    tool = grasp.tool_pose(pose)
    return np.asarray(tool.matrix())[:3, 2] * -1.0


def test_a_side_grasp_whose_hand_enters_a_wall_ends_at_once_without_solving_ik() -> None:
    """A tall box 3 cm in front of a wall: the side grasps from the wall's side put the hand
    (10 cm deep behind the tool point) into the wall, whatever the arm does. Their stream ends
    on its first call and the IK solver is not called at all; the grasps from the robot's side
    are solved."""
    world = World()
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    world.add_box("wall", (0.04, 1.4, 0.5), Pose.of((0.62, 0.0, 0.25)), movable=False)
    robot = Panda(world)
    size = (0.05, 0.05, 0.2)
    world.add_box("tall", size, Pose.of((0.545, 0.0, 0.1)))  # its far face 3 cm from the wall's
    streams = PickPlaceStreams(world, robot, seed=0, ik_attempts=3)
    try:
        pose = world.pose("tall")
        blocked, solved = 0, 0
        for grasp in side_grasps("tall", size):
            from_wall = _approach_direction(grasp, pose)[0] > 0.9  # the palm is on the wall's side
            solver_calls = streams.ik.calls
            results = list(streams.inverse_kinematics("tall", pose, grasp))
            if from_wall:
                blocked += 1
                assert results == [] and streams.ik.calls == solver_calls
            elif _approach_direction(grasp, pose)[0] < -0.9:  # from the robot's side
                solved += any(r is not None for r in results)
        assert blocked == 2 and solved == 2  # two wrist rolls each
    finally:
        world.close()


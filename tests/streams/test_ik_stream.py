"""The IK stream of PickPlaceStreams: when it gives up at once, and when it tries again."""
from __future__ import annotations

import numpy as np

from tamp.streams import Panda, PickPlaceStreams, Pose, World, top_grasps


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

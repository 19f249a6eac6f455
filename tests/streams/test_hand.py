"""The hand probe and the approach test: the hand's collisions without an arm configuration."""
from __future__ import annotations

import numpy as np
import pybullet as p

from tamp.streams import Conf, Panda, PickPlaceStreams, Pose, World, cylinder_side_grasps
from tamp.streams.hand import PARKED, HandProbe
from tamp.streams.robot import HAND_LINKS


def test_the_probe_at_the_tool_pose_is_as_far_from_a_box_as_the_robot_s_hand() -> None:
    """At 100 random confs, a box dropped near the tool is as far from the probe placed at the
    tool pose as from the robot's own link7, hand and fingers (to 0.01 mm); parked, the probe
    is far from everything."""
    world = World()
    robot = Panda(world)
    probe = HandProbe(robot)
    world.add_box("box", (0.04, 0.06, 0.05), Pose.of((0.5, 0.0, 0.3)))
    box = world.uid("box")
    rng = np.random.default_rng(3)
    hand = (6,) + HAND_LINKS
    compared = 0
    try:
        for _ in range(100):
            robot.set_conf(Conf.of(rng.uniform(robot.lower, robot.upper)))
            tool = robot.tool_pose()
            world.set_pose("box", Pose.of(np.asarray(tool.position) + rng.uniform(-0.1, 0.1, 3)))
            arm = [pt[8] for link in hand for pt in p.getClosestPoints(
                robot.uid, box, 0.2, linkIndexA=link, physicsClientId=world.client)]
            probe.place(tool)
            ghost = [pt[8] for pt in p.getClosestPoints(probe.uid, box, 0.2, physicsClientId=world.client)]
            probe.park()
            assert abs(min(arm, default=0.2) - min(ghost, default=0.2)) < 1e-5
            compared += bool(arm)
        assert compared > 50  # most boxes were within 20 cm of the hand: the distances were compared
        assert p.getBasePositionAndOrientation(probe.uid, physicsClientId=world.client)[0] == PARKED
        assert [b["name"] for b in world.describe()["bodies"]] == ["panda", "box"]  # not one of the world's bodies
        copy = world.clone()
        assert list(copy.bodies) == ["panda", "box"]
        copy.close()
    finally:
        world.close()


def test_a_side_grasp_towards_a_box_fails_the_approach_test_and_every_ik_solution_agrees() -> None:
    """A bottle with a box 6 cm in front of it: the side grasps from the box's side fail the
    approach test, those from behind pass; for each grasp that fails it, no IK solution's
    approach trajectory is clear of the box (the test is what every IK solution would say)."""
    world = World()
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    robot = Panda(world)
    world.add_cylinder("bottle", 0.03, 0.18, Pose.of((0.55, 0.0, 0.09)))
    world.add_box("front", (0.06, 0.16, 0.2), Pose.of((0.43, 0.0, 0.1)))
    streams = PickPlaceStreams(world, robot, seed=0, grasp_kinds={"bottle": "side"})
    bottle, front = world.pose("bottle"), world.pose("front")
    grasps = cylinder_side_grasps("bottle", 0.06)
    try:
        verdicts = {}
        for grasp in grasps:
            towards = grasp.tool_pose(bottle).position[0] < bottle.position[0] - 0.02  # hand on the box's side
            clear = streams.cfree_approach_pose("bottle", bottle, grasp, "front", front)
            verdicts[grasp] = clear
            if towards:
                assert not clear
            if not clear:
                reached = [r for r in streams.inverse_kinematics("bottle", bottle, grasp) if r is not None]
                assert not any(streams.cfree_traj_pose(t, "front", front) for _, t in reached)
        assert 0 < sum(verdicts.values()) < len(grasps)
        assert streams.cfree_approach_pose("bottle", bottle, grasps[0], "bottle", bottle)  # never with itself
        far = Pose.of((0.3, -0.45, 0.1))
        assert all(streams.cfree_approach_pose("bottle", bottle, g, "front", far) for g in grasps)
    finally:
        world.close()


def test_motions_given_the_state_s_poses_plan_around_the_objects_there() -> None:
    """A box stands in the middle of the straight path between two confs in the plan's state but
    started elsewhere: the motion given the state's AtPose facts goes around it; the one guessing
    the start poses takes the straight path through it."""
    world = World()
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    robot = Panda(world)
    world.add_box("box", (0.06, 0.06, 0.06), Pose.of((0.3, -0.5, 0.03)))
    streams = PickPlaceStreams(world, robot, seed=0)
    q1 = Conf((0.0, -0.6, 0.0, -2.4, 0.0, 1.9, 0.785))
    q2 = Conf((1.2, 0.3, 0.0, -1.8, 0.0, 2.1, 0.785))
    try:
        robot.set_conf(Conf.of((q1.array() + q2.array()) / 2))
        there = Pose.of(robot.tool_pose().position)  # where the middle of the straight path reaches
        with world.saved():
            world.set_pose("box", there)
            assert streams.checker.robot_touches(Conf.of((q1.array() + q2.array()) / 2), "box")
        (guessed,) = next(streams.plan_free_motion(q1, q2))
        assert not streams.cfree_traj_pose(guessed, "box", there)
        (planned,) = next(streams.plan_free_motion(q1, q2, fluents=[("atpose", "box", there)]))
        assert streams.cfree_traj_pose(planned, "box", there)
        assert planned.length() > guessed.length()
    finally:
        world.close()

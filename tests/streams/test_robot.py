"""The world, the Panda, IK, collisions, motion, replay: each against PyBullet's own answers."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tamp import TampError
from tamp.streams import (Attachment, CollisionChecker, Conf, Move, MotionPlanner, Panda, PandaIK, Pose,
                          PickPlaceStreams, Trajectory, World, replay, side_grasps, top_grasps)
from tamp.streams.collision import interpolate
from tamp.streams.motion import state_conf
from tamp.streams.robot import HOME


@pytest.fixture()
def scene():
    world = World()
    world.add_box("table", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    world.add_box("wall", (0.05, 0.5, 0.5), Pose.of((0.5, 0.0, 0.25)), movable=False)
    robot = Panda(world)
    world.add_box("box", (0.05, 0.05, 0.1), Pose.of((0.4, 0.4, 0.051)))
    yield world, robot
    world.close()


def test_pose_algebra() -> None:
    a = Pose.from_xyz_yaw(0.1, 0.2, 0.3, 0.7)
    b = Pose.of((0.3, -0.1, 0.05), (0.1, 0.2, 0.3, 0.9))
    ab = a * b
    assert np.allclose(ab.matrix(), a.matrix() @ b.matrix())
    assert np.allclose((a * a.inverse()).matrix(), np.eye(4), atol=1e-12)
    assert math.isclose(a.yaw(), 0.7)


def test_two_worlds_do_not_interfere(scene) -> None:
    world, _ = scene
    other = World()
    other.add_box("box", (0.05, 0.05, 0.1), Pose.of((0.0, 0.0, 1.0)))
    world.set_pose("box", Pose.of((0.2, 0.2, 0.051)))
    assert other.pose("box").position == pytest.approx((0.0, 0.0, 1.0))
    assert world.pose("box").position == pytest.approx((0.2, 0.2, 0.051))
    other.close()


def test_save_restore_and_clone(scene) -> None:
    world, robot = scene
    state = world.save()
    world.set_pose("box", Pose.of((0.6, -0.3, 0.051)))
    robot.set_conf(Conf((0.3,) * 7))
    world.restore(state)
    assert world.pose("box").position == pytest.approx((0.4, 0.4, 0.051))
    assert robot.conf().values == pytest.approx(HOME)
    copy = world.clone()
    assert copy.client != world.client and sorted(copy.bodies) == sorted(world.bodies)
    assert copy.pose("box").position == pytest.approx((0.4, 0.4, 0.051), abs=1e-6)
    copy.close()


def test_pinocchio_forward_kinematics_matches_pybullet(scene) -> None:
    _, robot = scene
    ik = PandaIK(robot.urdf, robot.base)
    rng = np.random.default_rng(3)
    for _ in range(25):
        q = Conf.of(rng.uniform(robot.lower, robot.upper))
        robot.set_conf(q)
        d, angle = robot.tool_pose().distance(ik.forward(q))
        assert d < 1e-6 and angle < 1e-5


def test_ik_reaches_reachable_targets_within_limits(scene) -> None:
    _, robot = scene
    ik = PandaIK(robot.urdf, robot.base, rng=np.random.default_rng(0), limits=robot.limits)
    rng = np.random.default_rng(1)
    solved = 0
    for _ in range(40):
        target = ik.forward(Conf.of(rng.uniform(robot.lower, robot.upper)))
        q = ik.solve(target)
        if q is None:
            continue
        solved += 1
        assert robot.within_limits(q)
        d, angle = ik.forward(q).distance(target)
        assert d < 1e-3 and angle < 1e-2
    assert solved >= 38
    assert ik.solve(Pose.of((3.0, 0.0, 0.5))) is None  # out of reach


def test_grasps_geometry() -> None:
    tops = top_grasps("b", (0.05, 0.12, 0.1))
    assert len(tops) == 2  # fingers across the 5 cm side only: 12 cm exceeds the opening
    for g in tops:
        tool = g.tool_pose(Pose.of((0.5, 0.0, 0.05)))
        z_axis = tool.matrix()[:3, 2]
        assert np.allclose(z_axis, (0, 0, -1), atol=1e-9)  # pointing down into the box
        assert tool.position[2] == pytest.approx(0.05 + 0.05 - 0.03)
        assert g.approach_pose(Pose.of((0.5, 0.0, 0.05))).position[2] == pytest.approx(tool.position[2] + 0.1)
    sides = side_grasps("b", (0.07, 0.07, 0.19))
    assert len(sides) == 8
    assert all(abs(g.tool_pose(Pose()).matrix()[2, 2]) < 1e-9 for g in sides)  # horizontal approach


def test_cylinder_side_grasps_come_from_every_direction_around_the_axis() -> None:
    from tamp.streams import cylinder_side_grasps

    grasps = cylinder_side_grasps("c", 0.06, yaws=8)
    assert len(grasps) == 16  # 8 directions x 2 wrist rolls
    directions = set()
    for g in grasps:
        tool = g.tool_pose(Pose())  # the cylinder's frame at the origin
        z_axis = tool.matrix()[:3, 2]
        assert abs(z_axis[2]) < 1e-9  # horizontal approach
        # the approach points at the axis, and the fingers (tool y) close across the diameter
        radial = tool.position[:2] / np.linalg.norm(tool.position[:2])
        assert np.allclose(z_axis[:2], -radial, atol=1e-9)
        assert abs(tool.matrix()[:3, 1] @ np.append(radial, 0.0)) < 1e-9
        assert np.linalg.norm(tool.position[:2]) == pytest.approx(0.03 - 0.02)  # 2 cm deep into the body
        directions.add(round(math.degrees(math.atan2(-z_axis[1], -z_axis[0]))) % 360)
    assert directions == {0, 45, 90, 135, 180, 225, 270, 315}
    assert cylinder_side_grasps("c", 0.09) == []  # wider than the gripper opens


def test_collision_checker_scene_self_and_attachment(scene) -> None:
    world, robot = scene
    checker = CollisionChecker(robot)
    checker.mount = {world.uid("table")}
    fixed = checker.ids(["table", "wall"])
    assert not checker.colliding(Conf(HOME), fixed)
    ik = PandaIK(robot.urdf, robot.base)
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))
    into_wall = ik.solve(Pose.of((0.5, 0.0, 0.25)) * down)
    assert into_wall is not None and checker.colliding(into_wall, fixed)
    folded = Conf((0.0, 1.5, 0.0, -0.1, 0.0, 0.5, 0.0))  # the hand down into the table
    assert checker.colliding(folded, fixed)
    # holding the box 20 cm below the tool pushes it into the table at a low conf
    low = ik.solve(Pose.of((0.3, -0.4, 0.12)) * down)
    assert low is not None and not checker.colliding(low, fixed)
    assert checker.colliding(low, fixed, Attachment("box", Pose.of((0.0, 0.0, 0.2))))
    assert not checker.colliding(low, fixed, Attachment("box", Pose.of((0.0, 0.0, 0.055))))


def _wall_gap(world: World, robot: Panda, conf: Conf) -> float:
    """PyBullet's own smallest distance from the arm at ``conf`` to the wall."""
    import pybullet as p

    robot.set_conf(conf)
    points = p.getClosestPoints(robot.uid, world.uid("wall"), 0.2, physicsClientId=world.client)
    return min(pt[8] for pt in points)


def test_the_margin_is_kept_from_obstacles_and_only_contact_from_near_bodies(scene) -> None:
    world, robot = scene
    ik = PandaIK(robot.urdf, robot.base)
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))
    q = ik.solve(Pose.of((0.41, 0.0, 0.25)) * down, seed=Conf(HOME))  # the hand a few cm before the wall
    wall = CollisionChecker(robot).ids(["wall"])
    gap = _wall_gap(world, robot, q)
    assert 0.005 < gap < 0.05
    assert CollisionChecker(robot, margin=0.0).clearance(q, wall) == pytest.approx(gap, abs=1e-6)
    assert CollisionChecker(robot, margin=gap + 0.002).colliding(q, wall)
    assert not CollisionChecker(robot, margin=gap - 0.002).colliding(q, wall)
    strict = CollisionChecker(robot, margin=gap + 0.002)
    assert not strict.colliding(q, wall, near=wall)  # near: the margin does not apply...
    into_wall = ik.solve(Pose.of((0.5, 0.0, 0.25)) * down)
    assert strict.colliding(into_wall, wall, near=wall)  # ...contact still does
    # the zone: what the arm is within margin + HANDLING of at a trajectory's ends
    from tamp.streams.collision import HANDLING

    assert strict.zone([Conf(HOME), q], wall) == wall
    assert gap > HANDLING and CollisionChecker(robot, margin=0.0).zone([q], wall) == frozenset()
    assert strict.zone([Conf(HOME)], wall) == frozenset()
    with pytest.raises(TampError, match="margin"):
        CollisionChecker(robot, margin=-0.001)


def test_a_held_object_may_rest_on_a_near_body_within_a_hair_but_not_sink_into_it(scene) -> None:
    """The box held 0.2 mm into the table (what IK's residual does to a box that a problem set
    exactly on the table) is no collision when the table is near (a trajectory's end), and is
    one when it is not; 2 mm into it is a collision either way. The arm itself gets no such
    allowance."""
    from tamp.streams.collision import RESTING

    world, robot = scene
    checker = CollisionChecker(robot)
    checker.mount = {world.uid("table")}
    table = checker.ids(["table"])
    ik = PandaIK(robot.urdf, robot.base)
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))
    held = Attachment("box", Pose.of((0.0, 0.0, 0.03)))  # the tool 3 cm below the box's top (5 cm up)
    for sunk, near_ok in ((0.0002, True), (0.002, False)):
        assert (sunk < RESTING) == near_ok
        tool = Pose.of((0.3, -0.3, 0.05 - sunk + 0.03)) * down  # the box's centre 5 cm up, less `sunk`
        q = ik.solve(tool, seed=Conf(HOME))
        assert q is not None
        assert checker.colliding(q, table, held)  # not near: any contact is a collision
        assert checker.colliding(q, table, held, near=table) is not near_ok
    fingers_in = ik.solve(Pose.of((0.3, -0.3, 0.005)) * down, seed=Conf(HOME))  # fingertips 8 mm into it
    assert fingers_in is not None and checker.colliding(fingers_in, table, near=table)


def test_replay_reports_a_path_that_passes_closer_than_the_margin(scene) -> None:
    world, robot = scene
    ik = PandaIK(robot.urdf, robot.base)
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))
    a = ik.solve(Pose.of((0.25, -0.3, 0.3)) * down, seed=Conf(HOME))
    b = ik.solve(Pose.of((0.25, 0.3, 0.3)) * down, seed=a)
    close = ik.solve(Pose.of((0.40, 0.0, 0.3)) * down, seed=a)
    assert _wall_gap(world, robot, a) > 0.05 and _wall_gap(world, robot, b) > 0.05  # ends far from the wall
    commands = [Move(Trajectory((Conf(HOME), a))), Move(Trajectory((a, close, b)))]
    measured = replay(world, "panda", Conf(HOME), commands, margin=0.0)
    assert measured.ok and 0.0 < measured.clearance <= _wall_gap(world, robot, close) + 1e-9
    tight = replay(world, "panda", Conf(HOME), commands, margin=measured.clearance + 0.002)
    assert not tight.ok and all(p.startswith("command 1: clearance") for p in tight.problems)
    assert "below the" in tight.problems[0] and " mm margin" in tight.problems[0]
    assert replay(world, "panda", Conf(HOME), commands, margin=measured.clearance - 0.001).ok


def test_pose_pose_and_trajectory_pose_tests(scene) -> None:
    world, robot = scene
    world.add_box("other", (0.05, 0.05, 0.1), Pose.of((0.3, -0.4, 0.051)))
    s = PickPlaceStreams(world, robot, seed=0)
    p1 = Pose.of((0.3, 0.3, 0.051))
    assert not s.cfree_pose_pose("box", p1, "other", Pose.of((0.32, 0.31, 0.051)))
    assert s.cfree_pose_pose("box", p1, "other", Pose.of((0.45, 0.3, 0.051)))
    assert s.cfree_pose_pose("box", p1, "box", p1)  # a body never collides with itself
    ik = s.ik
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))
    above = ik.solve(Pose.of((0.3, -0.4, 0.3)) * down)
    through = ik.solve(Pose.of((0.3, -0.4, 0.06)) * down)
    traj = Trajectory((above, through))
    assert not s.cfree_traj_pose(traj, "other", Pose.of((0.3, -0.4, 0.051)))
    assert s.cfree_traj_pose(traj, "other", Pose.of((0.6, 0.4, 0.051)))


def test_motion_around_a_wall_is_collision_free_at_a_fine_step(scene) -> None:
    world, robot = scene
    checker = CollisionChecker(robot)
    checker.mount = {world.uid("table")}
    fixed = checker.ids(["table", "wall"])
    ik = PandaIK(robot.urdf, robot.base, rng=np.random.default_rng(2), limits=robot.limits)
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))

    def free(target):
        for _ in range(50):
            q = ik.solve(target)
            if q is not None and not checker.colliding(q, fixed):
                return q
        raise AssertionError("no collision-free IK")

    q1, q2 = free(Pose.of((0.5, -0.4, 0.15)) * down), free(Pose.of((0.5, 0.4, 0.15)) * down)
    assert checker.path_colliding([q1, q2], fixed)  # the straight line hits the wall
    planner = MotionPlanner(checker, time_limit=5.0, seed=1)
    solved = 0
    for _ in range(3):
        t = planner.plan(q1, q2, fixed)
        if t is None:
            continue
        solved += 1
        assert t.start == q1 and t.end == q2
        assert not any(checker.colliding(q, fixed) for q in interpolate(list(t.path), 0.005))
    assert solved >= 2
    assert planner.plan(q1, Conf((0.0, 1.5, 0.0, -0.1, 0.0, 0.5, 0.0)), fixed) is None  # goal in collision


def test_replay_reports_collisions_and_broken_chains(scene) -> None:
    world, robot = scene
    ik = PandaIK(robot.urdf, robot.base)
    down = Pose.of((0, 0, 0), (1, 0, 0, 0))
    a = ik.solve(Pose.of((0.3, -0.35, 0.3)) * down, seed=Conf(HOME))
    b = ik.solve(Pose.of((0.5, 0.0, 0.25)) * down, seed=a)  # inside the wall
    ok = replay(world, "panda", Conf(HOME), [Move(Trajectory((Conf(HOME), a)))])
    assert ok.ok and ok.steps > 2
    through_wall = replay(world, "panda", Conf(HOME), [Move(Trajectory((Conf(HOME), a))), Move(Trajectory((a, b)))])
    assert not through_wall.ok and "command 1: collision" in through_wall.problems[0]
    broken = replay(world, "panda", Conf(HOME), [Move(Trajectory((a, b)))])
    assert "command 0: the move starts at" in broken.problems[0]
    failed_goal = replay(world, "panda", Conf(HOME), [], goal=lambda w: False)
    assert not failed_goal.ok and not failed_goal.problems


def around_the_wall(scene):
    """A checker of the scene, its fixed obstacles, and two confs the wall separates."""
    world, robot = scene
    checker = CollisionChecker(robot)
    checker.mount = {world.uid("table")}
    fixed = checker.ids(["table", "wall"])
    return checker, fixed, Conf((-1.2, 0.3, 0.0, -1.8, 0.0, 2.1, 0.8)), Conf((1.2, 0.3, 0.0, -1.8, 0.0, 2.1, 0.8))


def test_a_query_not_solved_within_its_first_checks_goes_on_with_the_fallback(scene) -> None:
    checker, fixed, q1, q2 = around_the_wall(scene)
    alone = MotionPlanner(checker, fallback=None, seed=4)
    assert alone.plan(q1, q2, fixed) is not None and alone.stats.fallbacks == 0
    # no checks for the first planner: it stops at once, and LBKPIECE plans the whole query
    switched = MotionPlanner(checker, fallback="lbkpiece", fallback_after=0, seed=4)
    t = switched.plan(q1, q2, fixed)
    assert switched.stats.fallbacks >= 1
    assert t is not None and t.start == q1 and t.end == q2
    assert not checker.path_colliding(list(t.path), fixed, step=0.005)
    # within the first planner's share, the fallback never runs: the default's path is RRTConnect's
    default, plain = MotionPlanner(checker, seed=4), MotionPlanner(checker, seed=4, fallback=None)
    assert default.plan(q1, q2, fixed).path == plain.plan(q1, q2, fixed).path and default.stats.fallbacks == 0
    with pytest.raises(TampError, match="unknown motion planner 'kpiece9'"):
        MotionPlanner(checker, fallback="kpiece9")
    with pytest.raises(TampError, match="not offered"):
        MotionPlanner(checker, fallback="prm")


def test_the_fallback_checks_a_repaired_segment_at_the_rechecks_own_samples(scene) -> None:
    """A repair query checks motions with the planner's segment function (SegmentValidator):
    LBKPIECE calls it too, and its path passes the fine recheck."""
    checker, fixed, q1, q2 = around_the_wall(scene)
    planner = MotionPlanner(checker, planner="lbkpiece", fallback=None, seed=2)
    calls = [0]

    def valid(state) -> bool:
        return not checker.colliding(state_conf(state), fixed)

    def segment(a, b) -> bool:
        calls[0] += 1
        return not checker.path_colliding([state_conf(a), state_conf(b)], fixed, step=planner.step)

    checks = checker.calls
    path = planner._solve("lbkpiece", q1, q2, valid, planner.resolution,
                          lambda: checker.calls - checks > 20000, segment)
    assert path is not None and path[0] == q1 and path[-1] == q2 and calls[0] > 0
    assert not checker.path_colliding(path, fixed, step=planner.step)


@pytest.mark.parametrize("name", ["rrtconnect", "rrt", "rrtstar", "bitstar", "lbkpiece"])
def test_every_named_planner_finds_a_checked_path(scene, name) -> None:
    checker, fixed, q1, q2 = around_the_wall(scene)
    assert not checker.colliding(q1, fixed) and not checker.colliding(q2, fixed)
    assert checker.path_colliding([q1, q2], fixed)  # the wall is in the way of the straight line
    # rrt and rrt* miss about 1 query in 10 within the 20000-check budget: three queries, one path
    planner = MotionPlanner(checker, planner=name, time_limit=1.0, fallback=None)
    t = next((t for t in (planner.plan(q1, q2, fixed) for _ in range(3)) if t is not None), None)
    assert t is not None and t.start == q1 and t.end == q2
    assert not checker.path_colliding(list(t.path), fixed, step=0.005)


def test_a_contact_between_evenly_spaced_samples_is_planned_around(scene) -> None:
    """A contact a millirad wide (here a made-up one: joint 1 within 0.5 mrad of -0.01 while
    joint 2 is near 0.3) lies on the straight line between two confs. The fine recheck's samples
    (every 0.01 rad in the widest joint) hit it; OMPL's evenly spaced ones, at any resolution
    that is not a multiple of them, step over it. The failing segment is planned again with the
    recheck's own samples, so the planner goes around it rather than finding the straight line
    again (it used to find it again at each repair and then give up)."""
    world, robot = scene
    checker = CollisionChecker(robot)
    checker.mount = {world.uid("table")}
    fixed = checker.ids(["table"])
    real = checker.colliding

    def sliver(conf: Conf) -> bool:
        return abs(conf.values[0] + 0.01) < 0.0005 and abs(conf.values[1] - 0.3) < 0.05

    checker.colliding = lambda conf, *args, **kwargs: sliver(conf) or real(conf, *args, **kwargs)  # type: ignore
    q1 = Conf((-0.5, 0.3, -0.5, -1.8, 0.0, 2.1, 0.8))
    q2 = Conf((0.5, 0.3, 0.5, -1.8, 0.0, 2.1, 0.8))
    line = interpolate([q1, q2], 0.01)
    assert sum(map(sliver, line)) == 1 and checker.path_colliding([q1, q2], fixed)
    evenly = [Conf.of(q1.array() + (q2.array() - q1.array()) * j / n) for n in (16, 142) for j in range(n + 1)]
    assert not any(map(sliver, evenly))  # OMPL's samples (coarse, and fine at 0.01 rad apart) miss it
    planner = MotionPlanner(checker, seed=3)
    paths = [planner.plan(q1, q2, fixed) for _ in range(3)]
    assert all(t is not None for t in paths)
    for t in paths:
        assert len(t.path) > 2 and t.start == q1 and t.end == q2
        assert not any(map(sliver, interpolate(list(t.path), 0.01)))


def test_motion_budget_is_work_not_seconds(scene) -> None:
    """A query is stopped by the number of validity checks, not by the clock: a machine that is
    slower by far (here every check sleeps 0.1 ms) finds the same kind of path, and a small check
    budget fails however much time there is. So the same seed gives the same plan under load."""
    import time as clock

    checker, fixed, q1, q2 = around_the_wall(scene)
    fast = checker.colliding

    def slow(*args, **kwargs):
        clock.sleep(0.0001)
        return fast(*args, **kwargs)

    checker.colliding = slow  # type: ignore[method-assign]
    try:
        planner = MotionPlanner(checker, time_limit=0.2, safety_factor=100, max_checks=60000)
        for _ in range(3):  # a query can fail its fine recheck; OMPL's draws depend on the tests before
            began = clock.perf_counter()
            t = planner.plan(q1, q2, fixed)
            if t is not None:
                break
        assert t is not None and clock.perf_counter() - began > 0.2  # longer than time_limit: not stopped by it
        # no budget fails however much time there is (a budget of a few checks is soft: one lucky
        # first iteration may finish a path, since OMPL polls the budget between iterations)
        assert MotionPlanner(checker, time_limit=100.0, max_checks=0).plan(q1, q2, fixed) is None
    finally:
        checker.colliding = fast  # type: ignore[method-assign]


def test_unknown_planner_is_a_clear_error(scene) -> None:
    from tamp import TampError

    _, robot = scene
    with pytest.raises(TampError, match="unknown motion planner 'astar'"):
        MotionPlanner(CollisionChecker(robot), planner="astar")


def test_default_limits_are_the_datasheet_soft_limits(scene) -> None:
    from tamp.streams.robot import JointLimits

    _, robot = scene
    limits = robot.limits
    assert limits.lower[1] == -1.7628 and limits.upper[1] == 1.7628  # not the URDF's 1.8326
    assert limits.lower[3] == -3.0718 and limits.upper[3] == -0.0698
    assert limits.lower[5] == -0.0175 and limits.upper[5] == 3.7525
    assert limits.velocity == (2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61)
    hard = JointLimits.from_urdf(robot.urdf, soft=False)
    assert hard.upper[1] == 1.8326
    assert limits.violations((0, 1.8, 0, -2, 0, 1, 0)) == ["q2 = 1.8000 outside [-1.7628, 1.7628]"]
    assert robot.within_limits(Conf.of((0, 1.76, 0, -2, 0, 1, 0)))
    assert not robot.within_limits(Conf.of((0, 1.8, 0, -2, 0, 1, 0)))


def test_world_pose_is_the_base_link_frame_and_the_scene_is_data(scene) -> None:
    from tamp.streams.geometry import Pose

    world, robot = scene
    assert np.allclose(world.pose(robot.name).position, robot.base.position, atol=1e-9)  # not the COM 5 cm up
    attached = Panda.attach(world, robot.name)
    assert np.allclose(attached.base.position, robot.base.position, atol=1e-9)
    world.set_pose(robot.name, Pose((0.1, 0.0, 0.0)))
    assert np.allclose(world.pose(robot.name).position, (0.1, 0.0, 0.0), atol=1e-9)
    world.set_pose(robot.name, robot.base)
    described = world.describe()
    kinds = {b["name"]: b["kind"] for b in described["bodies"]}
    assert kinds[robot.name] == "urdf"
    panda = next(b for b in described["bodies"] if b["name"] == robot.name)
    assert panda["path"] == "franka_panda/panda.urdf" and panda["pybullet_data"] and len(panda["joints"]) >= 7
    for body in described["bodies"]:
        assert len(body["pose"]["position"]) == 3
        if body["kind"] == "box":
            assert len(body["size"]) == 3


def test_prm_is_refused_with_the_reason(scene) -> None:
    from tamp.errors import TampError

    world, robot = scene
    with pytest.raises(TampError, match="PRM grows its roadmap in a second thread"):
        MotionPlanner(CollisionChecker(robot), planner="prm")


def test_a_mesh_body_is_centred_on_its_bounding_box_and_clones() -> None:
    import pybullet as p

    world = World()
    world.add_mesh("mug", "objects/mug.obj", Pose.of((0.3, 0.2, 0.1)), collision="objects/mug_col.obj", scale=0.6)
    lo, hi = (np.asarray(v) for v in p.getAABB(world.uid("mug"), physicsClientId=world.client))
    assert np.allclose((lo + hi) / 2, (0.3, 0.2, 0.1), atol=2e-3)  # the frame is the box's centre
    assert np.allclose(hi - lo, world.size("mug"), atol=2e-3)
    other = world.clone()
    assert np.allclose(other.pose("mug").position, (0.3, 0.2, 0.1))
    entry = next(b for b in world.describe()["bodies"] if b["name"] == "mug")
    assert entry["kind"] == "mesh" and entry["pybullet_data"] and entry["collision"] == "objects/mug_col.obj"
    other.close()
    world.close()


def test_a_movable_urdf_is_sized_and_posed_by_its_bounding_box() -> None:
    import pybullet as p

    world = World()
    # the duck's mesh is off its link frame: its bounding box's centre is not the frame it loads at
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.5, 0.0, 0.2)), fixed=False)
    box = [np.asarray(v) for v in p.getAABB(world.uid("duck"), physicsClientId=world.client)]
    assert np.allclose(world.size("duck"), box[1] - box[0], atol=1e-6)
    assert np.allclose(world.pose("duck").position, (box[0] + box[1]) / 2, atol=1e-6)
    assert not np.allclose(world.pose("duck").position, (0.5, 0.0, 0.2), atol=0.01)
    world.set_pose("duck", Pose.of((0.3, 0.1, 0.05)))
    box = [np.asarray(v) for v in p.getAABB(world.uid("duck"), physicsClientId=world.client)]
    assert np.allclose((box[0] + box[1]) / 2, (0.3, 0.1, 0.05), atol=1e-6)  # set_pose moves the centre there
    entry = next(b for b in world.describe()["bodies"] if b["name"] == "duck")
    other = World()  # an outside tool loading the URDF at the exported pose gets the same body
    other.load_urdf("duck", entry["path"], Pose.of(entry["pose"]["position"], entry["pose"]["quaternion"]))
    again = [np.asarray(v) for v in p.getAABB(other.uid("duck"), physicsClientId=other.client)]
    assert np.allclose(again[0], box[0], atol=1e-5) and entry["size"] == list(world.size("duck"))
    copy = world.clone()
    assert np.allclose(copy.pose("duck").position, (0.3, 0.1, 0.05), atol=1e-6)
    for w in (copy, other, world):
        w.close()


def test_a_low_brick_is_grasped_from_above_only_and_above_its_centre() -> None:
    from tamp.streams.grasps import FINGERTIP_REACH, SURFACE_GAP

    world = World()
    world.add_box("table", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    robot = Panda(world)
    world.load_urdf("lego", "lego/lego.urdf", Pose.of((0.4, 0.0, 0.0125)), fixed=False)
    world.add_box("tall", (0.05, 0.05, 0.2), Pose.of((0.4, 0.3, 0.1)))
    s = PickPlaceStreams(world, robot, seed=1)
    lego = [g for (g,) in s.sample_grasp("lego")]
    assert sorted(g.kind for g in lego) == ["top"] * 4  # each of the 8 side grasps would touch the table
    height = world.size("lego")[2]
    for g in lego:  # the fingertips stay above the table: held 5.5 mm above the brick's centre
        assert g.tool_from_object.inverse().position[2] == pytest.approx(-height / 2 + FINGERTIP_REACH + SURFACE_GAP)
    assert {g.kind for (g,) in s.sample_grasp("tall")} == {"top", "side"}  # a tall box keeps its side grasps
    world.close()

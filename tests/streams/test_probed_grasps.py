"""Grasps found on a mesh's or URDF's collision shape (tamp.streams.probed_grasps)."""
import math

import numpy as np
import pybullet as p
import pytest

from tamp.streams import Panda, PickPlaceStreams, Pose, World
from tamp.streams.geometry import quat_from_euler
from tamp.streams.hand import HandProbe
from tamp.streams.probed_grasps import probed_grasps
from tamp.streams.robot import MAX_OPENING

STANDING = quat_from_euler(roll=math.pi / 2)  # the duck lies on its side in its file


@pytest.fixture()
def scene():
    world = World()
    world.add_box("table", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    robot = Panda(world)
    yield world, robot, HandProbe(robot)
    world.close()


def closing(grasp):
    """The grasp's closing axis and tool point, in the object's frame."""
    m = grasp.tool_from_object.inverse().matrix()
    return m[:3, 1], m[:3, 3]


def test_a_urdf_stood_up_by_its_pose_keeps_an_upright_frame_and_its_standing_box() -> None:
    world = World()
    world.load_urdf("lying", "duck_vhacd.urdf", Pose.of((0.5, 0.3, 0.2)), fixed=False)
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.5, 0.0, 0.2), STANDING), fixed=False)
    lying, standing = world.size("lying"), world.size("duck")
    # standing up swaps the duck's height (6.6 cm lying) and its breadth (8.5 cm)
    assert standing[2] == pytest.approx(lying[1], abs=1e-4) and standing[1] == pytest.approx(lying[2], abs=1e-4)
    assert np.allclose(world.pose("duck").quaternion, (0, 0, 0, 1), atol=1e-9)  # its pose frame is upright
    world.set_pose("duck", Pose.from_xyz_yaw(0.3, 0.1, standing[2] / 2, math.pi / 2))
    lo, hi = (np.asarray(v) for v in p.getAABB(world.uid("duck"), physicsClientId=world.client))
    assert lo[2] == pytest.approx(0.0, abs=1e-3)  # it stands on z = 0, turned a quarter: x and y swap
    assert hi[0] - lo[0] == pytest.approx(standing[1], abs=2e-3)
    assert hi[1] - lo[1] == pytest.approx(standing[0], abs=2e-3)
    entry = next(b for b in world.describe()["bodies"] if b["name"] == "duck")
    other = World()  # an outside tool loading the URDF at the exported link pose gets the same body
    other.load_urdf("duck", entry["path"], Pose.of(entry["pose"]["position"], entry["pose"]["quaternion"]))
    again = [np.asarray(v) for v in p.getAABB(other.uid("duck"), physicsClientId=other.client)]
    assert np.allclose(again[0], lo, atol=1e-5) and np.allclose(again[1], hi, atol=1e-5)
    big = World()
    big.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.5, 0.0, 0.2), STANDING), fixed=False, scale=1.5)
    ratio = np.asarray(big.size("duck")) / np.asarray(standing)  # the hull's margin (a few mm) does not scale
    assert np.all((ratio > 1.42) & (ratio < 1.5))
    for w in (world, other, big):
        w.close()


def test_a_cube_is_held_across_its_faces_never_its_diagonal(scene) -> None:
    world, _, hand = scene
    world.load_urdf("cube", "cube_small.urdf", Pose.of((0.5, 0.0, 0.025)), fixed=False)
    grasps = probed_grasps(world, hand, "cube")
    assert len(grasps) == 4 and {g.kind for g in grasps} == {"top"}  # side grasps of a 5 cm cube touch the table
    for g in grasps:
        axis, point = closing(g)
        assert max(abs(axis[0]), abs(axis[1])) == pytest.approx(1.0, abs=1e-6)  # along x or y, not at 45 degrees
        assert np.allclose(point[:2], 0.0, atol=1e-6)  # centred between the two faces


def test_a_ball_is_held_from_several_closing_directions_and_from_the_side(scene) -> None:
    world, _, hand = scene
    world.load_urdf("ball", "sphere_small.urdf", Pose.of((0.5, 0.0, 0.03)), fixed=False)
    grasps = probed_grasps(world, hand, "ball")
    tops = [g for g in grasps if g.kind == "top"]
    angles = {round(math.degrees(math.atan2(*closing(g)[0][1::-1])) % 180) for g in tops}
    assert len(angles) >= 3 and angles & {45, 135}  # a round body is held across a diagonal too
    assert len(tops) == 6 and len(grasps) == 8  # the best 6 from above and 2 from the side


def test_a_duck_wider_than_the_hand_opens_is_held_where_it_is_narrow(scene) -> None:
    world, _, hand = scene
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.5, 0.0, 0.0), STANDING), fixed=False)
    sx, sy, _ = world.size("duck")
    assert min(sx, sy) < MAX_OPENING < max(sx, sy)
    grasps = probed_grasps(world, hand, "duck")
    assert grasps
    uid = world.uid("duck")
    for g in grasps:
        axis, point = closing(g)
        tool = world.pose("duck") * g.tool_from_object.inverse()
        hand.place(tool)  # the open hand at the grasp does not touch the duck...
        assert not p.getClosestPoints(hand.uid, uid, 0.0, physicsClientId=world.client)
        hand.park()
        ends = [np.asarray(world.pose("duck").position) + point + s * 0.045 * axis for s in (1, -1)]
        hits = p.rayTestBatch([ends[0].tolist(), ends[1].tolist()], [ends[1].tolist(), ends[0].tolist()],
                              physicsClientId=world.client)
        assert [h[0] for h in hits] == [uid, uid]  # ...and closing, both fingers meet it
        width = np.linalg.norm(np.subtract(hits[0][3], hits[1][3]))
        assert width < MAX_OPENING and np.dot(np.subtract(hits[0][3], hits[1][3]), axis) > 0


def test_the_streams_probe_urdf_objects_and_keep_box_grasps_for_boxes(scene) -> None:
    world, robot, hand = scene
    world.load_urdf("duck", "duck_vhacd.urdf", Pose.of((0.5, 0.0, 0.0), STANDING), fixed=False)
    world.add_box("box", (0.05, 0.05, 0.1), Pose.of((0.4, 0.3, 0.05)))
    s = PickPlaceStreams(world, robot, seed=3)
    duck = [g for (g,) in s.sample_grasp("duck")]
    assert sorted(map(str, duck)) == sorted(map(str, probed_grasps(world, hand, "duck")))
    assert len([g for (g,) in s.sample_grasp("box")]) == 12  # 4 from above and 8 from the sides, as before


def test_a_mesh_stood_up_by_its_pose_is_sized_standing_and_exports_its_turn() -> None:
    world = World()
    world.add_mesh("flat", "duck.obj", Pose.of((0.5, 0.3, 0.2)), collision="duck_vhacd.obj", scale=0.05)
    world.add_mesh("duck", "duck.obj", Pose.of((0.5, 0.0, 0.2), STANDING), collision="duck_vhacd.obj", scale=0.05)
    flat, standing = world.size("flat"), world.size("duck")
    assert standing[2] == pytest.approx(flat[1], abs=1e-4) and standing[1] == pytest.approx(flat[2], abs=1e-4)
    assert np.allclose(world.pose("duck").quaternion, (0, 0, 0, 1), atol=1e-9)
    lo, hi = (np.asarray(v) for v in p.getAABB(world.uid("duck"), physicsClientId=world.client))
    assert np.allclose((lo + hi) / 2, (0.5, 0.0, 0.2), atol=1e-4)  # the frame is the standing box's centre
    entry = next(b for b in world.describe()["bodies"] if b["name"] == "duck")
    assert np.allclose(entry["turn"], STANDING) and entry["size"] == list(standing)
    copy = world.clone()
    assert np.allclose(copy.size("duck"), standing)
    copy.close()
    world.close()

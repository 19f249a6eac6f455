"""A region's height is that of the surface under it, found by rays: multi-link tables and trays."""
from __future__ import annotations

import itertools

import numpy as np
import pybullet as p
import pytest

from tamp.errors import TampError
from tamp.streams import Pose, World
from tamp.streams.placement import contained, sample_placements


@pytest.fixture()
def world():
    w = World()
    yield w
    w.close()


def test_a_region_on_a_box_is_at_its_top_face(world) -> None:
    world.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.5, 0.0, 0.3)), movable=False)
    region = world.add_region("top", "counter", (0.1, -0.4), (0.9, 0.4))
    assert region.z == pytest.approx(0.325, abs=1e-9)
    assert region.level


def test_a_region_on_a_table_whose_top_is_a_child_link_is_on_that_top(world) -> None:
    # table_square.urdf: the base link is a 2 mm dummy at the floor, the top a link 64 cm up
    world.load_urdf("table", "table_square/table_square.urdf", Pose.of((0.5, 0.0, 0.0)))
    uid = world.uid("table")
    assert p.getAABB(uid, -1, physicsClientId=world.client)[1][2] < 0.01
    region = world.add_region("top", "table", (0.3, -0.2), (0.7, 0.2))
    assert region.z == pytest.approx(0.64, abs=1e-3)
    world.add_box("box", (0.05, 0.05, 0.1), Pose.of((0.5, 0.0, 1.0)))
    pose = next(s[0] for s in sample_placements(world, "box", "top", np.random.default_rng(0)) if s)
    assert pose.position[2] == pytest.approx(0.64 + 0.05 + 0.001, abs=1e-3)


def test_a_region_in_a_tray_is_on_its_floor_and_placements_keep_off_its_walls(world) -> None:
    world.load_urdf("tray", "tray/traybox.urdf", Pose.of((0.5, 0.0, 0.0)))
    inner = world.add_region("inner", "tray", (0.25, -0.25), (0.75, 0.25))
    assert inner.z == pytest.approx(0.015, abs=1e-3)  # the floor, not the rim 12.8 cm up
    assert inner.level
    whole = world.add_region("whole", "tray", (0.22, -0.28), (0.78, 0.28))  # the walls' foot inside
    assert whole.z == pytest.approx(0.015, abs=1e-3) and not whole.level
    world.add_box("box", (0.06, 0.06, 0.1), Pose.of((2.0, 0.0, 0.05)))
    samples = sample_placements(world, "box", "whole", np.random.default_rng(1))
    poses = [s[0] for s in itertools.islice(samples, 40) if s is not None]
    assert len(poses) >= 20
    for pose in poses:
        assert contained(world, "box", pose, "whole")
        with world.saved():
            world.set_pose("box", pose)
            assert not world.closest_distance_below("box", "tray", 0.0)  # clear of the sloped walls
    # near the walls' foot some are refused: without the walls as obstacles, these collide
    world.set_pose("box", Pose.of((0.25, 0.0, 0.015 + 0.051)))
    assert world.closest_distance_below("box", "tray", 0.0)


def test_a_region_not_over_its_surface_is_refused_with_where_the_surface_is(world) -> None:
    world.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.5, 0.0, -0.025)), movable=False)
    with pytest.raises(TampError, match=r"region 'far' .* is not over body 'counter', which spans "
                                        r"x 0\.000\.\.1\.000, y -0\.500\.\.0\.500"):
        world.add_region("far", "counter", (2.0, 2.0), (2.5, 2.5))
    with pytest.raises(TampError, match=r"region 'flipped': lower corner \(0\.5, 0\.2\) is not below"):
        world.add_region("flipped", "counter", (0.5, 0.2), (0.3, 0.4))


def test_a_region_past_its_surfaces_edge_or_on_a_movable_body_is_refused(world) -> None:
    world.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.5, 0.0, -0.025)), movable=False)
    with pytest.raises(TampError, match=r"region 'edge' from \(0\.8, -0\.2\) to \(1\.3, 0\.2\) reaches past the "
                                        r"edge of 'counter': nothing is under it at \(x, y\) = \(1\.0"):
        world.add_region("edge", "counter", (0.8, -0.2), (1.3, 0.2))  # 20 cm of it over the floor
    world.add_box("crate", (0.3, 0.3, 0.1), Pose.of((0.5, 0.0, 0.05)))
    with pytest.raises(TampError, match="region 'lid' is on 'crate', which can move"):
        world.add_region("lid", "crate", (0.4, -0.1), (0.6, 0.1))
    assert set(world.regions) == set()

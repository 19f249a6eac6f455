"""Placements in a region, and the regions a placement stays out of."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from tamp.streams import Pose, World
from tamp.streams.placement import contained, sample_placements


@pytest.fixture()
def world():
    w = World()
    w.add_box("counter", (1.0, 1.0, 0.05), Pose.of((0.5, 0.0, -0.025)), movable=False)
    w.add_region("table", "counter", (0.1, -0.4), (0.9, 0.4))
    w.add_region("goal", "counter", (0.3, -0.2), (0.7, 0.2))  # half the table's width, the middle
    w.add_box("box", (0.06, 0.16, 0.2), Pose.of((0.2, 0.3, 0.1)))
    yield w
    w.close()


def test_overlaps_is_true_when_the_footprint_meets_the_rectangle(world) -> None:
    goal = world.regions["goal"]
    assert goal.overlaps(world.footprint("box", Pose.of((0.5, 0.0, 0.1))))  # inside
    assert goal.overlaps(world.footprint("box", Pose.of((0.28, 0.0, 0.1))))  # across its edge
    assert not goal.overlaps(world.footprint("box", Pose.of((0.25, 0.0, 0.1))))  # 2 cm short of it
    assert not goal.overlaps(world.footprint("box", Pose.of((0.5, 0.30, 0.1))))


def test_placements_on_the_table_stay_out_of_the_avoided_region(world) -> None:
    samples = sample_placements(world, "box", "table", np.random.default_rng(0), avoid=["goal"])
    poses = [s[0] for s in itertools.islice(samples, 40) if s is not None]
    assert len(poses) >= 30
    goal = world.regions["goal"]
    for pose in poses:
        assert contained(world, "box", pose, "table")
        assert not goal.overlaps(world.footprint("box", pose))
    # without the keep-out, a third or more of the table's placements meet the goal region
    free = sample_placements(world, "box", "table", np.random.default_rng(0))
    meeting = [s[0] for s in itertools.islice(free, 40) if s and goal.overlaps(world.footprint("box", s[0]))]
    assert len(meeting) >= 12


def test_placements_in_the_avoided_region_itself_are_not_kept_out(world) -> None:
    samples = sample_placements(world, "box", "goal", np.random.default_rng(0), avoid=["goal"])
    pose = next(s[0] for s in samples if s is not None)
    assert contained(world, "box", pose, "goal")


def test_in_a_small_region_half_the_placements_are_square_to_it_and_against_its_sides(world) -> None:
    import math

    from tamp.streams.placement import PACK_GAP

    world.add_region("basket", "counter", (0.3, 0.2), (0.5, 0.4))  # 20 cm: the cube's 7.1 cm diagonal packs
    world.add_box("cube", (0.05, 0.05, 0.1), Pose.of((0.8, 0.3, 0.05)))
    samples = sample_placements(world, "cube", "basket", np.random.default_rng(0))
    poses = [s[0] for s in itertools.islice(samples, 60) if s is not None]
    r = world.regions["basket"]
    packed = 0
    for pose in poses:
        assert contained(world, "cube", pose, "basket")
        foot = world.footprint("cube", pose)
        square = abs(math.sin(2 * pose.yaw())) < 1e-9
        touching = min(foot[:, 0].min() - r.lower[0], r.upper[0] - foot[:, 0].max(),
                       foot[:, 1].min() - r.lower[1], r.upper[1] - foot[:, 1].max())
        packed += square and touching == pytest.approx(PACK_GAP, abs=1e-9)
    assert 0.3 * len(poses) <= packed <= 0.7 * len(poses) and len(poses) >= 40
    # on the table, 80 cm wide, placements are uniform: none square to it
    table = [s[0] for s in itertools.islice(sample_placements(world, "cube", "table", np.random.default_rng(0)), 40) if s]
    assert all(abs(math.sin(2 * pose.yaw())) > 1e-9 for pose in table)


def test_a_body_standing_exactly_on_the_surface_or_a_gap_above_it_is_contained_and_not_higher_or_lower(world) -> None:
    """A problem may stand a box at exactly half its height (z = 0.1 for the 20 cm box), as
    placements put it GAP higher: both rest in the region; 2 mm higher floats, 1 mm lower sinks."""
    from tamp.streams.placement import GAP, resting_pose

    assert contained(world, "box", Pose.of((0.5, 0.0, 0.1)), "goal")
    assert contained(world, "box", resting_pose(world, "box", "goal", 0.5, 0.0, 0.0), "goal")
    assert resting_pose(world, "box", "goal", 0.5, 0.0, 0.0).position[2] == pytest.approx(0.1 + GAP)
    assert not contained(world, "box", Pose.of((0.5, 0.0, 0.1 + GAP + 0.002)), "goal")
    assert not contained(world, "box", Pose.of((0.5, 0.0, 0.099)), "goal")
    assert not contained(world, "box", Pose.of((0.5, 0.35, 0.1)), "goal")  # on the surface, out of the region


def test_a_body_that_fits_the_region_at_no_yaw_ends_the_sampler_and_one_fitting_turned_does_not(world) -> None:
    # goal is 40 x 40 cm (diagonal 56.6): a 60 cm bar fits at no yaw, a 42 cm one only turned
    world.add_box("bar", (0.6, 0.04, 0.04), Pose.of((0.5, -0.35, 0.02)))
    assert list(sample_placements(world, "bar", "goal", np.random.default_rng(0))) == []
    world.add_box("rod", (0.42, 0.04, 0.04), Pose.of((0.5, 0.35, 0.02)))
    poses = [s[0] for s in itertools.islice(sample_placements(world, "rod", "goal", np.random.default_rng(0), tries=500), 5)
             if s is not None]
    assert poses and all(contained(world, "rod", pose, "goal") for pose in poses)
    assert all(0.3 < abs(pose.yaw()) % (np.pi / 2) < 1.27 for pose in poses)  # turned, not square to the region


def test_footprints_overlap_by_separating_axes(world) -> None:
    from tamp.streams.placement import footprints_overlap

    a = world.footprint("box", Pose.of((0.5, 0.0, 0.1)))  # 6 x 16 cm
    assert footprints_overlap(a, world.footprint("box", Pose.of((0.55, 0.0, 0.1))))  # 1 cm into it
    assert not footprints_overlap(a, world.footprint("box", Pose.of((0.57, 0.0, 0.1))))  # 1 cm apart
    assert footprints_overlap(a, world.footprint("box", Pose.of((0.57, 0.0, 0.1))), gap=0.015)
    # a 5 cm cube turned 45 degrees off the box's corner (0.53, 0.08): the bounds meet, the shapes do not
    world.add_box("cube", (0.05, 0.05, 0.05), Pose.of((0.8, 0.3, 0.025)))
    turned = world.footprint("cube", Pose.from_xyz_yaw(0.56, 0.11, 0.025, math.pi / 4))
    assert not footprints_overlap(a, turned)
    assert turned[:, 0].min() < a[:, 0].max() and turned[:, 1].min() < a[:, 1].max()  # (the bounds alone would)
    assert footprints_overlap(a, world.footprint("cube", Pose.from_xyz_yaw(0.54, 0.09, 0.025, math.pi / 4)))


def test_placements_keep_clear_of_the_crowd_where_the_region_has_room(world) -> None:
    """With another body's footprint in the middle of a 20 cm region, placements keep clear of it
    when any of their first valid tries does; in a region a crowd fills, they still come, meeting
    as few of the crowd's footprints as they can."""
    from tamp.streams.placement import footprints_overlap

    world.add_region("basket", "counter", (0.3, 0.2), (0.5, 0.4))
    world.add_box("cube", (0.05, 0.05, 0.1), Pose.of((0.8, 0.3, 0.05)))
    middle = world.footprint("cube", Pose.of((0.4, 0.3, 0.05)))
    crowded = sample_placements(world, "cube", "basket", np.random.default_rng(0), crowd=lambda: [middle])
    poses = [s[0] for s in itertools.islice(crowded, 30) if s is not None]
    assert len(poses) == 30
    assert not any(footprints_overlap(world.footprint("cube", pose), middle) for pose in poses)
    alone = [s[0] for s in itertools.islice(sample_placements(world, "cube", "basket", np.random.default_rng(0)), 30) if s]
    assert sum(footprints_overlap(world.footprint("cube", pose), middle) for pose in alone) >= 5
    # a crowd over the whole region: placements still come, overlapping it
    whole = np.array([[0.29, 0.19], [0.29, 0.41], [0.51, 0.19], [0.51, 0.41]])
    full = sample_placements(world, "cube", "basket", np.random.default_rng(0), crowd=lambda: [whole])
    assert all(s is not None and contained(world, "cube", s[0], "basket") for s in itertools.islice(full, 5))
    # ...and of those, the ones meeting the fewest: clear of the middle one, inside the whole one
    both = sample_placements(world, "cube", "basket", np.random.default_rng(0), crowd=lambda: [whole, middle])
    poses = [s[0] for s in itertools.islice(both, 30) if s is not None]
    assert len(poses) == 30
    assert all(footprints_overlap(world.footprint("cube", p), whole) for p in poses)
    assert not any(footprints_overlap(world.footprint("cube", p), middle) for p in poses)


def cupboard_world() -> World:
    """A counter, and on it a cupboard open towards -x: side boards, a back board, a roof 32 cm up,
    a 2 cm lip in front of it; its floor between the boards is the region ``inside``."""
    w = World()
    w.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    for name, size, xyz in (("left_board", (0.3, 0.02, 0.32), (0.6, 0.2, 0.16)),
                            ("right_board", (0.3, 0.02, 0.32), (0.6, -0.2, 0.16)),
                            ("back_board", (0.02, 0.42, 0.32), (0.76, 0.0, 0.16)),
                            ("roof", (0.32, 0.42, 0.02), (0.61, 0.0, 0.33)),
                            ("lip", (0.02, 0.42, 0.02), (0.44, 0.0, 0.01))):
        w.add_box(name, size, Pose.of(xyz), movable=False)
    w.add_region("inside", "counter", (0.5, -0.15), (0.68, 0.15))
    w.add_box("box", (0.05, 0.05, 0.12), Pose.of((0.3, 0.5, 0.06)))
    return w


def test_walled_sides_are_the_boards_beside_a_region_not_a_roof_over_it_or_a_low_lip() -> None:
    from tamp.streams.placement import walled_sides

    w = cupboard_world()
    try:
        walls = ("counter", "left_board", "right_board", "back_board", "roof", "lip")
        # front (x low): open (the roof is above the box, the lip lower than its middle); back: the
        # back board 7 cm behind; both y sides: the boards 4 cm beyond
        assert walled_sides(w, "box", "inside", walls) == ((False, True), (True, True))
        assert walled_sides(w, "box", "inside", ("roof", "lip")) == ((False, False), (False, False))
        assert walled_sides(w, "box", "inside", ("left_board",)) == ((False, False), (False, True))
    finally:
        w.close()


def test_packed_placements_are_not_pressed_against_a_walled_side() -> None:
    """In a cupboard, a box pressed against a side board leaves no room for the hand (no arm conf
    reached one such box in 24 tries): with the boards as walls, packed placements press the box
    against neither board, and against the front or the back (one wall: pressed as before);
    without, a third of them go against the boards."""
    from tamp.streams.placement import PACK_GAP

    w = cupboard_world()
    try:
        r = w.regions["inside"]
        walls = ("counter", "left_board", "right_board", "back_board", "roof", "lip")

        def sides(poses):
            counts = {"front": 0, "back": 0, "boards": 0}
            for pose in poses:
                assert contained(w, "box", pose, "inside")
                foot = w.footprint("box", pose)
                if abs(math.sin(2 * pose.yaw())) > 1e-9:
                    continue  # turned: a uniform placement
                counts["front"] += foot[:, 0].min() - r.lower[0] == pytest.approx(PACK_GAP, abs=1e-9)
                counts["back"] += r.upper[0] - foot[:, 0].max() == pytest.approx(PACK_GAP, abs=1e-9)
                counts["boards"] += min(foot[:, 1].min() - r.lower[1],
                                        r.upper[1] - foot[:, 1].max()) == pytest.approx(PACK_GAP, abs=1e-9)
            return counts

        walled = [s[0] for s in itertools.islice(sample_placements(w, "box", "inside", np.random.default_rng(0),
                                                                   near=(0.0, 0.0), walls=walls), 90) if s]
        open_ = [s[0] for s in itertools.islice(sample_placements(w, "box", "inside", np.random.default_rng(0),
                                                                  near=(0.0, 0.0)), 90) if s]
        assert len(walled) == len(open_) == 90
        with_walls, without = sides(walled), sides(open_)
        assert with_walls["boards"] == 0 and with_walls["front"] >= 20 and with_walls["back"] >= 3
        assert without["boards"] >= 15 and without["back"] >= 3
    finally:
        w.close()

"""PickPlaceStreams' placements of several bodies in one region keep clear of each other's latest."""
from __future__ import annotations

import itertools

from tamp.streams import Panda, PickPlaceStreams, Pose, World
from tamp.streams.placement import footprints_overlap


def test_a_bodys_placements_keep_clear_of_the_latest_placements_of_the_others_in_the_region() -> None:
    """Two 5 cm cubes for one 16 cm bin: each placement of "b" keeps clear of the latest three of
    "a" (there is room); sampled with no placements of "a" given, several of "b"'s would not."""
    world = World()
    world.add_box("counter", (1.0, 1.4, 0.05), Pose.of((0.45, 0.0, -0.025)), movable=False)
    robot = Panda(world)
    world.add_region("table", "counter", (0.25, -0.6), (0.70, 0.6))
    world.add_region("bin", "counter", (0.40, 0.20), (0.56, 0.36))
    world.add_box("a", (0.05, 0.05, 0.1), Pose.of((0.5, -0.3, 0.05)))
    world.add_box("b", (0.05, 0.05, 0.1), Pose.of((0.5, -0.1, 0.05)))
    streams = PickPlaceStreams(world, robot, seed=0)
    try:
        a_bin, b_bin = streams.sample_pose("a", "bin"), streams.sample_pose("b", "bin")
        a_poses = []
        clashes = 0
        for _ in range(12):
            a_poses += [s[0] for s in itertools.islice(a_bin, 1) if s is not None]
            (b_pose,) = next(b_bin)
            latest = [world.footprint("a", p) for p in a_poses[-3:]]
            clashes += any(footprints_overlap(world.footprint("b", b_pose), f) for f in latest)
        assert len(a_poses) == 12 and clashes == 0
        # without the crowd (a fresh streams object, only "b" sampled), about half would clash
        alone = PickPlaceStreams(world, robot, seed=0)
        b_alone = [next(alone.sample_pose("b", "bin"))[0] for _ in range(12)]
        assert sum(any(footprints_overlap(world.footprint("b", p), world.footprint("a", q)) for q in a_poses[-3:])
                   for p in b_alone) >= 3
    finally:
        world.close()
